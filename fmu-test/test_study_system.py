"""Robustness studies on a plant that is an SSP system: a Monte Carlo over a parameter inside the
nested system (named by its path, its nominal value from the system's own .ssv binding) gives, run
for run, the rows of the same study on the plant FMU alone, serially and on a LocalCluster that
gets the system folder and the .ssp archive through Dask.
"""
import os
import shutil
import sys
import tomllib
import zipfile

import pytest

from loop_helpers import ROOT, fmu_path

sys.path.insert(0, os.path.join(ROOT, "studies"))
from runner import Study, StudyError, run_study  # noqa: E402
from runner.spec import _start_values  # noqa: E402

SMOKE = os.path.join(ROOT, "studies", "smoke.toml")
WRAPPED = os.path.join(ROOT, "fmu-test", "systems", "wrapped_servo")
MAPPING = {"input": "command", "position": "angle", "velocity": "rate"}


@pytest.fixture(scope="module")
def batch():
    """The batch command the runner calls, built."""
    import subprocess
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "closed-loop",
                    "--bin", "closed-loop-batch"], cwd=ROOT, check=True)


@pytest.fixture(scope="module")
def system(batch, tmp_path_factory):
    """The wrapped plant as a folder and as an .ssp archive."""
    root = tmp_path_factory.mktemp("system")
    folder = root / "wrapped"
    shutil.copytree(WRAPPED, folder)
    os.makedirs(folder / "resources")
    shutil.copy(fmu_path("hydraulic_servo.fmu"), folder / "resources" / "hydraulic_servo.fmu")
    ssp = root / "wrapped.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        for name in ("SystemStructure.ssd", "servo.ssv", "resources/hydraulic_servo.fmu"):
            z.write(folder / name, name)
    return str(folder), str(ssp)


def study_data(plant):
    """The smoke study's controller and scenario; a Monte Carlo over the oil's bulk modulus."""
    with open(SMOKE, "rb") as f:
        data = tomllib.load(f)
    data["study"]["laws"] = ["TSMCSPO"]
    data["scenario"].update(t_end=2.0, window=[0.5, 2.0], encoder=False)
    data["vary"] = {"sample": {"method": "monte_carlo", "n": 4, "seed": 7,
                               "parameters": {plant: {"relative": 0.3}}}}
    return data


def metrics(rows):
    keys = ("max_error", "t_max_error", "steady_state", "max_u", "settling_time", "status")
    return [tuple(r[k] for k in keys) for r in rows]


def test_a_monte_carlo_inside_a_nested_system_matches_the_fmu_alone(system, tmp_path):
    folder, ssp = system
    alone = study_data("plant.beta_e")
    alone["plant"]["parameters"] = {"model": 2, "beta_e": 5e8}
    reference = run_study(Study(SMOKE, alone), str(tmp_path / "alone"), workers=0, progress=False)
    assert all(r["status"] == "ok" for r in reference), reference
    inside = study_data("plant.servo.hydraulic.beta_e")
    inside["plant"] = {"fmu": folder, "parameters": {}, "mapping": MAPPING}
    study = Study(SMOKE, inside)
    # The nominal value comes from the system's own binding (servo.ssv, prefix servo.hydraulic.).
    assert _start_values(folder)["servo.hydraulic.beta_e"] == 5e8
    rows = run_study(study, str(tmp_path / "folder"), workers=0, progress=False)
    assert [r["plant.servo.hydraulic.beta_e"] for r in rows] == \
        [r["plant.beta_e"] for r in reference]
    assert len({r["plant.beta_e"] for r in reference}) == 4
    assert metrics(rows) == metrics(reference)
    # The same study on a LocalCluster: the folder travels through Dask, and so does an .ssp.
    for plant, name in ((folder, "dask_folder"), (ssp, "dask_ssp")):
        inside["plant"]["fmu"] = plant
        shipped = run_study(Study(SMOKE, inside), str(tmp_path / name), workers=1,
                            progress=False)
        assert metrics(shipped) == metrics(reference), name


def test_a_mapping_with_an_unknown_key_is_refused(system):
    folder, _ = system
    data = study_data("plant.servo.hydraulic.beta_e")
    data["plant"] = {"fmu": folder, "mapping": {**MAPPING, "truth": "angle"}}
    with pytest.raises(StudyError, match=r"plant.mapping: unknown key\(s\) \['truth'\]"):
        Study(SMOKE, data)


def build_bench(tmp_path, monkeypatch):
    """The valve_cylinder bench's .ssp, built into tmp_path; libpython preloaded for the batch
    process (pythonfmu's FMUs need it: README, "Your own plant")."""
    sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
    import build
    import sysconfig
    libpython = os.path.join(sysconfig.get_config_var("LIBDIR"),
                             sysconfig.get_config_var("INSTSONAME"))
    monkeypatch.setenv("LD_PRELOAD", libpython)
    _, ssp = build.build_system("valve_cylinder", tmp_path / "bench")
    return str(ssp)


def bench_study(ssp):
    """The smoke study on the bench through the valve amplifier, 3 s, nothing varied yet."""
    with open(SMOKE, "rb") as f:
        data = tomllib.load(f)
    data["study"]["laws"] = ["TSMCSPO"]
    # identify's recommendation for the bench (README, "A plant that is an SSP system").
    # theta_d0: where the bench starts (x_start = 0.05 m, 2 rad/m); without it the study takes
    # it from the plant (test_the_reference_starts_where_the_bench_starts_without_theta_d0).
    data["controller"]["parameters"].update(J1=0.798376, D1=15.54248, lambda_d=20.0, theta_d0=0.1)
    data["scenario"].update(t_end=3.0, window=[0.5, 3.0], encoder=False)
    data["plant"] = {"fmu": ssp, "parameters": {}, "mapping": {
        "amplifier": fmu_path("valve_amplifier.fmu"), "coils": "axis.coil_a,axis.coil_b",
        "position": "position:0.002", "velocity": "velocity:2", "substeps": 2}}
    return data


def test_a_monte_carlo_over_the_load_inside_the_valve_cylinder_bench(tmp_path, monkeypatch):
    """The bench of fmu-test/vendor_plants/valve_cylinder (pythonfmu FMUs in a nested system)
    through the valve amplifier: a Monte Carlo over the cylinder's load mass, a parameter two
    levels down bound by the bench's .ssv with prefix="axis.cylinder.", serially and on a
    LocalCluster that gets the .ssp and the amplifier FMU through Dask: the same rows."""
    ssp = build_bench(tmp_path, monkeypatch)
    assert _start_values(ssp)["axis.cylinder.mass"] == 100.0
    data = bench_study(ssp)
    data["vary"] = {"sample": {"method": "monte_carlo", "n": 3, "seed": 5,
                               "parameters": {"plant.axis.cylinder.mass": {"relative": 0.3}}}}
    study = Study(SMOKE, data)
    rows = run_study(study, str(tmp_path / "serial"), workers=0, progress=False)
    masses = [r["plant.axis.cylinder.mass"] for r in rows]
    assert len(set(masses)) == 3 and all(70.0 <= m <= 130.0 for m in masses), masses
    for r in rows:
        assert r["status"] == "ok", r
        assert 0.0 < r["max_error"] < 0.05, r
    shipped = run_study(Study(SMOKE, data), str(tmp_path / "dask"), workers=1, progress=False)
    assert metrics(shipped) == metrics(rows)


def test_the_reference_starts_where_the_bench_starts_without_theta_d0(tmp_path, monkeypatch):
    """As `loop` does, a study starts the built-in reference at the plant's start when the run
    gives no theta_d0: on the bench (x_start = 0.05 m, 2 rad/m, so 0.1 rad) the rows equal
    those with theta_d0 = 0.1 given, and are `ok`, where a reference from 0 would start with a
    0.1 rad jump and saturate."""
    ssp = build_bench(tmp_path, monkeypatch)
    given = bench_study(ssp)
    derived = bench_study(ssp)
    del derived["controller"]["parameters"]["theta_d0"]
    for data in (given, derived):
        data["vary"] = {"grid": {"plant.axis.cylinder.mass": {"values": [80.0, 120.0]}}}
    rows_given = run_study(Study(SMOKE, given), str(tmp_path / "given"), workers=0, progress=False)
    rows_derived = run_study(Study(SMOKE, derived), str(tmp_path / "derived"), workers=0,
                             progress=False)
    assert [r["status"] for r in rows_derived] == ["ok", "ok"], rows_derived
    for a, b in zip(rows_given, rows_derived):
        assert b["max_error"] == pytest.approx(a["max_error"], rel=1e-9, abs=1e-12), (a, b)
        assert b["max_u"] == pytest.approx(a["max_u"], rel=1e-9, abs=1e-12), (a, b)


def test_the_amplifiers_parameters_are_varied_from_their_own_nominal(batch, tmp_path, monkeypatch):
    """The bench through the valve amplifier, a Latin hypercube over the card's gain: its
    nominal 0.08 A/V comes from the card's FMU (`closed-loop-batch --variables ... --amplifier`,
    named `plant.amplifier.gain` as `--param amplifier.gain` names it), each row sets its gain
    on the card: the controller, identified at 0.08 A/V, tracks best with the gain nearest
    to it."""
    ssp = build_bench(tmp_path, monkeypatch)
    card = fmu_path("valve_amplifier.fmu")
    assert _start_values(ssp, card)["amplifier.gain"] == 0.08
    assert "amplifier.gain" not in _start_values(ssp)
    data = bench_study(ssp)
    # One gain in each third of 0.08 * (1 +- 0.4).
    data["vary"] = {"sample": {"method": "latin_hypercube", "n": 3, "seed": 5,
                               "parameters": {"plant.amplifier.gain": {"relative": 0.4}}}}
    rows = run_study(Study(SMOKE, data), str(tmp_path / "gain"), workers=0, progress=False)
    gains = [r["plant.amplifier.gain"] for r in rows]
    assert all(r["status"] == "ok" for r in rows), rows
    assert len(set(gains)) == 3 and all(0.048 <= g <= 0.112 for g in gains), gains
    mismatch = sorted(rows, key=lambda r: abs(r["plant.amplifier.gain"] - 0.08))
    best, *others = [r["max_error"] for r in mismatch]
    assert all(e > 2 * best for e in others), \
        [(r["plant.amplifier.gain"], r["max_error"]) for r in mismatch]


def test_a_grid_inside_the_shipped_split_plant_tracks_as_the_one_fmu_plant(batch, tmp_path):
    """target/fmu/hydraulic_servo_split.ssp (the plant as its valve and cylinder FMUs) as a
    study's plant, without a mapping (its connectors carry the plant's names), the grid over
    parameters inside it named by their path: run for run the max error of the same grid on
    the one-FMU plant within 0.1 % (1e-4 observed), serially and on a LocalCluster that gets the
    archive through Dask. Without the encoder: its quantum (0.018 deg) is the size of these
    errors and turns the coupling's 1e-6 rad into differences of 2 %."""
    with open(SMOKE, "rb") as f:
        data = tomllib.load(f)
    data["study"]["laws"] = ["TSMCSPO"]
    data["scenario"]["encoder"] = False
    data["vary"] = {"grid": {"plant.beta_e": {"values": [3e8, 1.5e9]},
                             "plant.m_load": {"values": [10.0, 50.0]}}}
    reference = run_study(Study(SMOKE, data), str(tmp_path / "one"), workers=0, progress=False)
    split = fmu_path("hydraulic_servo_split.ssp")
    data["plant"] = {"fmu": split, "parameters": {}}
    data["vary"] = {"grid": {"plant.cylinder.beta_e": {"values": [3e8, 1.5e9]},
                             "plant.cylinder.m_load": {"values": [10.0, 50.0]}}}
    rows = run_study(Study(SMOKE, data), str(tmp_path / "split"), workers=0, progress=False)
    assert [(r["plant.cylinder.beta_e"], r["plant.cylinder.m_load"]) for r in rows] == \
        [(r["plant.beta_e"], r["plant.m_load"]) for r in reference]
    for one, two in zip(reference, rows):
        assert one["status"] == two["status"] == "ok", (one, two)
        assert abs(two["max_error"] / one["max_error"] - 1.0) < 1e-3, (one, two)
    assert len({r["max_error"] for r in rows}) == 4, rows
    shipped = run_study(Study(SMOKE, data), str(tmp_path / "dask"), workers=1, progress=False)
    assert metrics(shipped) == metrics(rows)
