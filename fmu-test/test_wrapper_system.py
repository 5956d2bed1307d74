"""The wrapper of fmu-test/vendor_plants/valve_cylinder_loop: the user's valve + cylinder bench
(the .ssp as build.py packs it, unchanged) as one component of type application/x-ssp-package,
the controller and the valve amplifier beside it, and connections that say where the controller
plugs in. `identify`, `loop` and a study take the wrapper as the plant and give, byte for byte,
what the command-line flags give on the bench itself; what the wrapper already says cannot be
said again by flags."""
import os
import subprocess
import sys
import sysconfig
import tomllib

import pytest

from loop_helpers import ROOT, fmu_path, target_dir

sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
sys.path.insert(0, os.path.join(ROOT, "studies"))
import build  # noqa: E402
from runner import Study, run_study  # noqa: E402

# The bench through the flags (README, "A plant that is an SSP system"): what the wrapper says.
FLAGS = ["--amplifier", None, "--coils", "axis.coil_a,axis.coil_b",
         "--position", "position:0.002", "--velocity", "velocity:2"]
# Shorter than the README's run: the same code path, a test's time.
IDENTIFY = ["--substeps", "2", "--duration", "5"]
LOOP = ["--substeps", "2", "--t-end", "8", "--no-plots"]
# pythonfmu's FMUs need libpython in the native master (README, "Your own plant").
LIBPYTHON = os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME"))


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The wrapper folder and archive, the bench's .ssp, and the release binaries."""
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "closed-loop"], cwd=ROOT,
                   check=True)
    fmu_dir = os.path.dirname(fmu_path("valve_amplifier.fmu"))
    out = tmp_path_factory.mktemp("wrapper")
    folder, archive = build.build_wrapper("valve_cylinder_loop", out, fmu_dir=fmu_dir)
    flags = list(FLAGS)
    flags[1] = os.path.join(fmu_dir, "valve_amplifier.fmu")
    return {"wrapper": str(folder), "wrapper_ssp": str(archive),
            "bench": str(out / "valve_cylinder.ssp"), "flags": flags}


def closed_loop(*args, ok=True):
    """closed-loop ARGS; asserts that it succeeds (`ok`), fails (not `ok`), or neither (None)."""
    r = subprocess.run([os.path.join(target_dir(), "release", "closed-loop"), *args], cwd=ROOT,
                       capture_output=True, text=True, env={**os.environ, "LD_PRELOAD": LIBPYTHON})
    assert ok is None or (r.returncode == 0) == ok, f"{args}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout + r.stderr


def read(path):
    with open(path, "rb") as f:
        return f.read()


def results(text, plant):
    """identify's lines from the identification on, the plant's path left out (the lines before
    them describe the system, which the wrapper names from its own top), without the FMUs'
    messages (they name the folders the archives were unpacked into)."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("J1 = "))
    return [line.replace(plant, "PLANT") for line in lines[start:]
            if "wrote " not in line and not line.startswith("closed-loop: ")]


def test_the_wrapper_identifies_and_loops_byte_for_byte_as_the_flags(built, tmp_path):
    flags, wrapper = tmp_path / "flags", tmp_path / "wrapper"
    by_flags = closed_loop("identify", "--plant", built["bench"], *built["flags"], *IDENTIFY,
                           "--out", str(flags))
    by_wrapper = closed_loop("identify", "--plant", built["wrapper"], *IDENTIFY,
                             "--out", str(wrapper))
    for said in ("component bench is the system bench of resources/valve_cylinder.ssp",
                 "the controller plugs in at amplifier.u (= 1 * u + 0), theta = 0.002 * bench.position, "
                 "omega = 2 * bench.velocity",
                 "bench.stimulus.i_a -> bench.axis.coil_a in system bench is replaced by the connection "
                 "amplifier.i_a -> bench.axis.coil_a in system loop",
                 "amplifier.i_a -> bench.axis.coil_a in system loop: unit conversion A -> mA (mA = 1000 * A + 0)"):
        assert said in by_wrapper, f"`{said}` not in:\n{by_wrapper}"
    assert "accepted" in by_wrapper, by_wrapper
    for name in ("controller.ssv", "identified.txt"):
        assert read(flags / name) == read(wrapper / name), name
    assert results(by_wrapper, built["wrapper"]) == results(by_flags, built["bench"])
    # The loop with identify's recommendation: the same trace, to the last byte.
    ssv = str(flags / "controller.ssv")
    closed_loop("loop", "--plant", built["bench"], *built["flags"], *LOOP,
                "--controller-params", ssv, "--out", str(flags))
    run = closed_loop("loop", "--plant", built["wrapper"], *LOOP, "--controller-params", ssv,
                      "--out", str(wrapper))
    assert "max error 1-8 s" in run and "WARNING" not in run, run
    assert read(flags / "loop.csv") == read(wrapper / "loop.csv")
    assert len(read(wrapper / "loop.csv").splitlines()) > 4000  # 8 s at 2 ms
    # The wrapper packed as an .ssp (the bench's .ssp inside it): the same identification.
    packed = tmp_path / "packed"
    closed_loop("identify", "--plant", built["wrapper_ssp"], *IDENTIFY, "--out", str(packed))
    assert read(packed / "controller.ssv") == read(flags / "controller.ssv")


def test_flags_that_say_what_the_wrapper_says_are_refused(built):
    e = closed_loop("identify", "--plant", built["wrapper"], "--position", "bench.position:0.002",
                    "--amplifier", built["flags"][1], "--coils", "bench.axis.coil_a,bench.axis.coil_b",
                    ok=False)
    assert "is a wrapper: its connections say where the controller plugs in, so --position, " \
           "--amplifier, --coils cannot" in e, e


def test_the_cards_parameters_bound_in_the_wrapper_set_u_max(built, tmp_path):
    """u_max through the amplifier comes from the card's gain as the wrapper binds it (0.16 A/V,
    twice the card's default), not from the FMU's start value."""
    ssd = os.path.join(built["wrapper"], "SystemStructure.ssd")
    text = open(ssd, encoding="utf-8").read()
    card = '<ssd:Component name="amplifier" source="resources/valve_amplifier.fmu">'
    assert card in text
    bound = text.replace(card, card + """
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
              version="1.0" name="card"><ssv:Parameters>
            <ssv:Parameter name="gain"><ssv:Real value="0.16"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>""")
    wrapper = os.path.join(built["wrapper"], "bound_gain.ssd")
    with open(wrapper, "w", encoding="utf-8") as f:
        f.write(bound)
    out = closed_loop("identify", "--plant", wrapper, *IDENTIFY, "--out", str(tmp_path), ok=None)
    assert "reached at |u| = (i_max - i_jump) / gain = (0.8 - 0) / 0.16 = 5 V" in out, out


def study(plant, mapping, parameter):
    with open(os.path.join(ROOT, "studies", "smoke.toml"), "rb") as f:
        data = tomllib.load(f)
    data["study"]["laws"] = ["TSMCSPO"]
    data["controller"]["parameters"].update(J1=0.798376, D1=15.54248, lambda_d=20.0, theta_d0=0.1)
    data["scenario"].update(t_end=2.0, window=[0.5, 2.0], encoder=False)
    data["plant"] = {"fmu": plant, "parameters": {}, "mapping": mapping}
    data["vary"] = {"sample": {"method": "monte_carlo", "n": 2, "seed": 5,
                               "parameters": {parameter: {"relative": 0.3}}}}
    return Study(os.path.join(ROOT, "studies", "smoke.toml"), data)


def test_a_study_on_the_wrapper_gives_the_rows_of_the_flags(built, tmp_path, monkeypatch):
    """closed-loop-batch takes the wrapper's connections (substeps alone in [plant.mapping]);
    the load mass two levels inside the bench is varied under the wrapper's name for it."""
    monkeypatch.setenv("LD_PRELOAD", LIBPYTHON)
    flags = dict(zip(built["flags"][::2], built["flags"][1::2]))
    mapping = {key.lstrip("-"): value for key, value in flags.items()}
    by_flags = run_study(study(built["bench"], {**mapping, "substeps": 2}, "plant.axis.cylinder.mass"),
                         str(tmp_path / "flags"), workers=0, progress=False)
    by_wrapper = run_study(study(built["wrapper"], {"substeps": 2}, "plant.bench.axis.cylinder.mass"),
                           str(tmp_path / "wrapper"), workers=0, progress=False)
    keys = ("max_error", "t_max_error", "steady_state", "max_u", "settling_time", "status")
    assert [r["status"] for r in by_wrapper] == ["ok", "ok"], by_wrapper
    assert [r["plant.bench.axis.cylinder.mass"] for r in by_wrapper] == \
        [r["plant.axis.cylinder.mass"] for r in by_flags]
    assert [tuple(r[k] for k in keys) for r in by_wrapper] == [tuple(r[k] for k in keys) for r in by_flags]
