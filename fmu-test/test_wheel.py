"""The Python wheel (`cargo xtask wheel`, docs/python.md), installed by pip into a venv made for
these tests, with no cargo on its PATH: `python -m tsmcspo_fmu demo` prints the dev master's
Table 2; the API's identify, loop and study give the command line's files byte for byte; its
errors carry the command line's messages; the FMUs of fmu_path run in fmpy; the wheel's binaries
bind glibc symbols up to 2.17; the notebook docs/python.ipynb runs top to bottom.

The wheel is built once (`cargo xtask wheel`, nothing to do when nothing changed) and the venv
once per session; pip takes the dependencies from its cache.
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile

import pytest

from loop_helpers import ROOT

REQUIREMENTS = os.path.join(ROOT, "fmu-test", "requirements.txt")
# What the notebook's test needs in the venv beside the wheel: its kernel and runner, and
# pythonfmu, which the vendor plant's embedded interpreter imports.
NOTEBOOK_PACKAGES = ("nbclient", "ipykernel", "pythonfmu")


def pinned(names):
    """requirements.txt's lines for `names` (the pins stay there alone)."""
    with open(REQUIREMENTS) as f:
        lines = [line.strip() for line in f if line.strip() and not line.startswith("#")]
    return [line for line in lines if re.split(r"[=<>\[ ]", line)[0].lower() in names]


def without_cargo_path():
    """PATH without the folders that hold cargo (~/.cargo/bin): what a Python user has."""
    keep = [d for d in os.environ.get("PATH", "").split(os.pathsep)
            if d and not os.path.exists(os.path.join(d, "cargo"))]
    return os.pathsep.join(keep)


@pytest.fixture(scope="session")
def wheel():
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "run", "--quiet", "-p", "xtask", "--", "wheel"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    wheels = glob.glob(os.path.join(ROOT, "target", "wheels", "tsmcspo_fmu-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.fixture(scope="session")
def venv(wheel, tmp_path_factory):
    """A fresh venv with the wheel installed by pip, PATH without cargo; its python's path."""
    folder = tmp_path_factory.mktemp("wheel-venv")
    subprocess.run([sys.executable, "-m", "venv", str(folder)], check=True)
    python = str(folder / "bin" / "python")
    env = {**os.environ, "PATH": without_cargo_path()}
    env.pop("CARGO", None)
    assert shutil.which("cargo", path=env["PATH"]) is None
    subprocess.run([python, "-m", "pip", "install", "--quiet", wheel + "[studies]",
                    *pinned(NOTEBOOK_PACKAGES)], check=True, env=env)
    return python


def user_env(venv):
    """What a user of the venv has: its bin/ first on a PATH without cargo."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("CARGO", "CARGO_TARGET_DIR", "PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = os.path.dirname(venv) + os.pathsep + without_cargo_path()
    return env


def py(venv, code, cwd=None):
    """Runs `code` in the venv's Python; returns its standard output."""
    done = subprocess.run([venv, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          env=user_env(venv), cwd=cwd)
    assert done.returncode == 0, done.stderr
    return done.stdout


def cli(venv, *args, cwd=None, check=True):
    """The wheel's command line (`closed-loop ...` from the venv's bin/)."""
    done = subprocess.run([os.path.join(os.path.dirname(venv), args[0]), *args[1:]],
                          capture_output=True, text=True, env=user_env(venv), cwd=cwd)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def installed_fmu_dir(venv):
    return py(venv, "import tsmcspo_fmu._commands as c; print(c.FMU_DIR)").strip()


def test_pip_installs_it_without_cargo_and_with_only_its_dependencies(venv, wheel):
    out = py(venv, """
        import importlib.metadata, shutil, tsmcspo_fmu
        print(shutil.which("cargo"))
        print(tsmcspo_fmu.executable("closed-loop"))
        print(sorted(importlib.metadata.distribution("tsmcspo_fmu").requires))
    """)
    lines = out.splitlines()
    assert lines[0] == "None"
    assert lines[1] == os.path.join(os.path.dirname(venv), "closed-loop")
    requires = eval(lines[2])

    def names(rs):
        return {re.split(r"[=<>\[ ;]", r)[0].lower() for r in rs}

    # The demo, identify and loop need these alone; study() and tune() the `studies` extra.
    assert names(r for r in requires if "extra ==" not in r) == {"pandas", "numpy", "matplotlib"}
    assert names(r for r in requires if re.search(r"extra == [\'\"]studies[\'\"]", r)) == \
        {"scipy", "fmpy", "dask", "cma"}


def test_study_and_tune_without_the_extra_name_it(venv):
    """A base install (no [studies]) has no cma: tune() and `python -m tsmcspo_fmu study` refuse,
    naming what is missing and the extra that brings it."""
    hide = "import sys; sys.modules['cma'] = None; sys.modules['distributed'] = None"
    out = py(venv, f"""
        {hide}
        from tsmcspo_fmu import tune, TsmcspoError
        try:
            tune(plant="p.fmu", model=2)
        except TsmcspoError as e:
            print(e)
    """)
    assert out.strip() == ("studies and tunes need dask[distributed], cma: pip install "
                           "--find-links FOLDER_OF_THE_WHEEL 'tsmcspo_fmu[studies]'")
    code = hide + "; from tsmcspo_fmu.__main__ import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run([venv, "-c", code, "study", "x.toml", "--out", "o"],
                          capture_output=True, text=True, env=user_env(venv))
    assert done.returncode == 2 and "'tsmcspo_fmu[studies]'" in done.stderr, done


def test_the_wheel_carries_the_portable_fmus_of_cargo_xtask_fmu(wheel):
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for archive in glob.glob(os.path.join(ROOT, "target", "fmu", "*.fmu")) + \
                glob.glob(os.path.join(ROOT, "target", "fmu", "fmi3", "*.fmu")):
            inside = "tsmcspo_fmu/fmu/" + os.path.relpath(archive, os.path.join(ROOT, "target", "fmu"))
            assert inside in names
            with open(archive, "rb") as f:
                assert z.read(inside) == f.read(), inside
            with zipfile.ZipFile(z.open(inside)) as fmu:
                folders = {n.split("/")[1] for n in fmu.namelist() if n.startswith("binaries/")}
            expected = {"x86_64-linux", "x86_64-windows", "aarch64-linux"} if "/fmi3/" in inside \
                else {"linux64", "win64"}
            assert folders == expected, (inside, folders)
        assert "tsmcspo_fmu/runner/execute.py" in names and "tsmcspo_fmu/plot.py" in names


def test_the_wheels_binaries_need_glibc_2_17_at_most(wheel, tmp_path):
    with zipfile.ZipFile(wheel) as z:
        scripts = [n for n in z.namelist() if ".data/scripts/" in n]
        assert sorted(os.path.basename(n) for n in scripts) == ["closed-loop", "closed-loop-batch"]
        for name in scripts:
            path = tmp_path / os.path.basename(name)
            path.write_bytes(z.read(name))
            table = subprocess.run(["objdump", "-T", str(path)], capture_output=True, text=True,
                                   check=True).stdout
            versions = [tuple(int(x) for x in v.split("."))
                        for v in re.findall(r"GLIBC_(\d+\.\d+(?:\.\d+)?)", table)]
            assert len(versions) > 10, table
            assert max(versions) <= (2, 17), f"{name} binds GLIBC_{max(versions)}"
            dynamic = subprocess.run(["readelf", "-d", str(path)], capture_output=True,
                                     text=True, check=True).stdout
            for line in dynamic.splitlines():
                if "(NEEDED)" in line:
                    assert re.search(r"lib(c|m|gcc_s|pthread|dl|rt)\.so|ld-linux", line), line


def test_fmu_path_gives_fmus_that_run_in_fmpy(venv):
    out = py(venv, """
        import fmpy
        from tsmcspo_fmu import fmu_path
        for name, standard in [("hydraulic_servo", "2.0"), ("hydraulic_servo", "3.0"),
                               ("tsmcspo", "2.0"), ("tsmcspo", "3.0")]:
            path = fmu_path(name, standard=standard)
            r = fmpy.simulate_fmu(path, stop_time=0.2, output_interval=0.002)
            print(name, standard, fmpy.read_model_description(path).fmiVersion, len(r))
        try:
            fmu_path("no_such_plant")
        except ValueError as e:
            print(e)
    """)
    lines = out.splitlines()
    assert lines[:4] == ["hydraulic_servo 2.0 2.0 101", "hydraulic_servo 3.0 3.0 101",
                         "tsmcspo 2.0 2.0 101", "tsmcspo 3.0 3.0 101"]
    assert "no_such_plant" in lines[4] and "hydraulic_servo" in lines[4]


def test_the_demo_prints_table_2_of_the_dev_master(venv, tmp_path):
    wheel_out, dev_out = tmp_path / "wheel", tmp_path / "dev"
    done = subprocess.run([venv, "-m", "tsmcspo_fmu", "demo", "--no-plots", "--out",
                           str(wheel_out)], capture_output=True, text=True, env=user_env(venv))
    assert done.returncode == 0, done.stderr
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "run", "--quiet", "--release", "-p", "closed-loop", "--", "demo",
                    "--no-plots", "--out", str(dev_out)], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    table2 = (dev_out / "table2.txt").read_text()
    assert "TSMCSPO" in table2 and table2 in done.stdout
    for name in ["table2.txt", "section5.txt", "identified.txt", "bode.csv",
                 "section4_TSMCSPO.csv", "section5_TSMCSPO_ld20.csv"]:
        assert (wheel_out / name).read_bytes() == (dev_out / name).read_bytes(), name


IDENTIFY = ["--plant", "{fmu}/hydraulic_servo.fmu", "--model", "2", "--duration", "5"]


def test_identify_returns_the_command_lines_recommendation(venv, tmp_path):
    fmus = installed_fmu_dir(venv)
    args = [a.format(fmu=fmus) for a in IDENTIFY]
    done = cli(venv, "closed-loop", "identify", *args, "--out", str(tmp_path / "cli"))
    out = py(venv, f"""
        import json
        from tsmcspo_fmu import identify, fmu_path
        rec = identify(fmu_path("hydraulic_servo"), model=2, duration=5.0)
        print(rec.write_ssv({str(tmp_path)!r}))
        print(json.dumps(rec.parameters))
        print(json.dumps(rec.stdout))
        rec.figure()
    """)
    written, parameters, stdout = out.splitlines()
    cli_ssv = (tmp_path / "cli" / "controller.ssv").read_bytes()
    assert open(written, "rb").read() == cli_ssv
    params = json.loads(parameters)
    shown = re.search(r"controller parameters: J1 = (\S+), D1 = (\S+)", done.stdout)
    # Rust's {:.6e} writes e-2 where Python's writes e-02: compare the numbers printed.
    assert float(f"{params['J1']:.6e}") == float(shown.group(1))
    assert f"{params['D1']:.6f}" == shown.group(2)
    # The command's output but the line naming the folder it wrote to.
    assert [line for line in json.loads(stdout).splitlines() if not line.startswith("wrote ")] \
        == [line for line in done.stdout.splitlines() if not line.startswith("wrote ")]


def test_loop_returns_the_command_lines_time_series_and_metrics(venv, tmp_path):
    fmus = installed_fmu_dir(venv)
    ssv = tmp_path / "controller.ssv"
    cli(venv, "closed-loop", "identify", *[a.format(fmu=fmus) for a in IDENTIFY],
        "--out", str(tmp_path))
    cli(venv, "closed-loop", "loop", "--plant", f"{fmus}/hydraulic_servo.fmu", "--model", "2",
        "--controller-params", str(ssv), "--t-end", "6", "--fmu-dir", fmus,
        "--out", str(tmp_path / "cli"), "--no-plots")
    out = py(venv, f"""
        import json
        from tsmcspo_fmu import loop, fmu_path
        run = loop(fmu_path("hydraulic_servo"), model=2, controller_params={str(ssv)!r},
                   t_end=6.0, out={str(tmp_path / "api")!r})
        print(json.dumps(run.metrics))
        print(run.data.shape[0], list(run.data.columns) == run.data.columns.tolist())
        run.data.to_csv({str(tmp_path / "frame.csv")!r}, index=False)
        run.figure()
    """)
    for name in ("loop.csv", "metrics.txt"):
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    metrics = json.loads(out.splitlines()[0])
    text = (tmp_path / "cli" / "metrics.txt").read_text()
    assert f"max error 1-6.0 s {metrics['max_error']:.5f} deg" in text or \
        f"max error 1-6 s {metrics['max_error']:.5f} deg" in text
    assert set(metrics) == {"window_end", "max_error", "t_max_error", "startup", "steady_state",
                            "undershoot", "settling_time", "max_u", "u_max"}
    cli_rows = (tmp_path / "cli" / "loop.csv").read_text().splitlines()
    assert int(out.splitlines()[1].split()[0]) == len(cli_rows) - 1
    import numpy as np
    frame = np.genfromtxt(tmp_path / "frame.csv", delimiter=",", names=True)
    table = np.genfromtxt(tmp_path / "cli" / "loop.csv", delimiter=",", names=True)
    assert frame.dtype.names == table.dtype.names
    for column in table.dtype.names:
        assert np.array_equal(frame[column], table[column], equal_nan=True), column


def test_errors_are_exceptions_with_the_command_lines_message(venv):
    fmus = installed_fmu_dir(venv)
    done = cli(venv, "closed-loop", "identify", "--plant", f"{fmus}/hydraulic_servo.fmu",
               "--amplitude=-1", check=False)
    assert done.returncode != 0
    out = py(venv, """
        from tsmcspo_fmu import identify, fmu_path, TsmcspoError
        try:
            identify(fmu_path("hydraulic_servo"), amplitude=-1.0)
        except TsmcspoError as e:
            print(e)
    """)
    assert out.strip() == done.stderr.strip()
    assert "--amplitude" in out


def test_study_gives_the_command_lines_results_serially_and_on_dask(venv, tmp_path):
    smoke = os.path.join(ROOT, "studies", "smoke.toml")
    done = subprocess.run([venv, "-m", "tsmcspo_fmu", "study", smoke, "--out",
                           str(tmp_path / "cli"), "--workers", "0", "--no-plots"],
                          capture_output=True, text=True, env=user_env(venv))
    assert done.returncode == 0, done.stderr
    out = py(venv, f"""
        from tsmcspo_fmu import study
        serial = study({smoke!r}, workers=0, out={str(tmp_path / "api")!r})
        dask = study({smoke!r}, workers=2)
        print(len(serial.results), serial.results.equals(dask.results), dask.out)
        print(serial.summary == open({str(tmp_path / "cli" / "summary.txt")!r}).read())
        serial.figure()
    """)
    first, second = out.splitlines()
    assert first == "16 True None" and second == "True"
    assert (tmp_path / "api" / "results.csv").read_bytes() == \
        (tmp_path / "cli" / "results.csv").read_bytes()


def test_tune_gives_the_command_lines_trials_and_controller(venv, tmp_path):
    """A short tune of the shipped nonlinear plant from its flags (identify runs first), by the
    wheel's command line and by the API: the same trials.csv and controller.ssv."""
    flags = ["--model", "2", "--tune", "lambda_d,gamma", "--budget", "5", "--t-end", "3",
             "--workers", "0", "--no-plots"]
    plant = py(venv, "from tsmcspo_fmu import fmu_path; print(fmu_path('hydraulic_servo'))").strip()
    done = subprocess.run([venv, "-m", "tsmcspo_fmu", "tune", "--plant", plant, *flags, "--out",
                           str(tmp_path / "cli")], capture_output=True, text=True,
                          env=user_env(venv))
    assert done.returncode == 0, done.stderr
    out = py(venv, f"""
        from tsmcspo_fmu import tune
        r = tune(plant={plant!r}, model=2, tune="lambda_d,gamma", budget=5, t_end=3, workers=0,
                 out={str(tmp_path / "api")!r})
        print(len(r.trials), sorted(r.trials["status"].unique()))
    """)
    assert out.splitlines()[-1].split()[0] == "5", out
    for name in ("trials.csv", "controller.ssv"):
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


@pytest.fixture(scope="session")
def vendor_cylinder(tmp_path_factory):
    """VendorCylinder.fmu, exported by pythonfmu (fmu-test/vendor_plants)."""
    sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
    from build import build_fmu
    return str(build_fmu("VendorCylinder.py", tmp_path_factory.mktemp("vendor")))


def test_the_notebook_runs_top_to_bottom(venv, vendor_cylinder, tmp_path):
    notebook = os.path.join(ROOT, "docs", "python.ipynb")
    with open(notebook) as f:
        cells = json.load(f)["cells"]
    assert all(not c.get("outputs") and c.get("execution_count") is None
               for c in cells if c["cell_type"] == "code"), "outputs are stripped"
    env = {**user_env(venv), "VENDOR_CYLINDER": vendor_cylinder, "MPLBACKEND": "Agg"}
    done = subprocess.run([venv, "-c", textwrap.dedent(f"""
        import nbformat
        from nbclient import NotebookClient
        nb = nbformat.read({notebook!r}, as_version=4)
        NotebookClient(nb, timeout=600, kernel_name="python3",
                       resources={{"metadata": {{"path": {str(tmp_path)!r}}}}}).execute()
        for cell in nb.cells:
            for output in cell.get("outputs", []):
                if output.get("name") == "stdout":
                    print(output["text"], end="")
    """)], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "J1 =" in done.stdout and "max_error" in done.stdout
