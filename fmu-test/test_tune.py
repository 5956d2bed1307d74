"""The tuner (studies/runner/tune.py, `cargo xtask tune`): from the plant flags, identify first and
`loop` reading the tuned controller.ssv to the tune's max error; the same trials.csv and controller.ssv
serially and on 2 workers; an interrupted tune resumes from its journal to the same result; a
point the controller refuses is a refused trial; constraints hold for the chosen trial; a robust
tune of the own nonlinear plant over a ±30 % Monte Carlo lowers the p99 of identify's
controller; on the loaded vendor drive and the resonant vendor axis, the tuned objective is at most
half identify's and within 10 % of the best point of a grid the test computes itself.

The own plant's loops here are 3-4 s long (the window from 1 s), so a tune takes seconds.
"""
import copy
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from loop_helpers import ROOT, fmu_path

sys.path.insert(0, os.path.join(ROOT, "studies"))
from runner import tasks  # noqa: E402
from runner.execute import batch_exe  # noqa: E402
from runner.spec import StudyError  # noqa: E402
from runner.tune import Tune, run_tune, tune  # noqa: E402
from runner.tune_cli import read_ssv  # noqa: E402

# Study 2's controller, identified on the nominal plant (studies/monte_carlo.toml).
IDENTIFIED = {"reference": 1, "u_max": 10.0, "switching": 2, "eps_c": 0.2, "gamma": 1.0,
              "lambda_d": 10.0, "J1": 1.240853e-2, "D1": 8.292013}
UNCERTAIN = ["beta_e", "Ps", "Ct", "Q_nom", "b", "m_piston", "J_link", "m_load", "V01", "V02"]


@pytest.fixture(scope="session", autouse=True)
def binaries():
    fmu_path("tsmcspo.fmu")
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "closed-loop",
                    "--bin", "closed-loop-batch", "--bin", "closed-loop"], cwd=ROOT, check=True)


def own_plant(t_end=3.0, samples=2, **tune_section):
    """A tune of the own nonlinear plant, `samples` plants of Study 2's ±30 % Monte Carlo."""
    data = {"study": {"name": "own", "laws": ["TSMCSPO"]},
            "controller": {"parameters": dict(IDENTIFIED)},
            "plant": {"parameters": {"model": 2}},
            "scenario": {"t_end": t_end, "h": 0.002, "encoder": True, "window": [1.0, t_end]},
            "tune": {"budget": 13, "batch": 4, "seed": 7,
                     "variables": {"lambda_d": {"from": 5.0, "to": 33.0},
                                   "gamma": {"from": 0.3, "to": 30.0, "log": True},
                                   "switching": {}},
                     **tune_section}}
    if samples:
        data["vary"] = {"sample": {"method": "monte_carlo", "n": samples, "seed": 20190601,
                                   "parameters": {f"plant.{p}": {"relative": 0.3}
                                                  for p in UNCERTAIN}}}
    return data


def tune_of(data):
    return Tune(os.path.join(ROOT, "studies", "tune.toml"), copy.deepcopy(data))


def text(out, name):
    with open(os.path.join(out, name)) as f:
        return f.read()


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("serial"))
    trials = tune(own_plant(), out, workers=0, progress=False, report=False)
    return out, trials


def test_a_tune_starts_from_the_given_controller_and_writes_its_files(serial):
    out, trials = serial
    assert len(trials) == 13
    assert [t["generation"] for t in trials] == [0] + [1] * 4 + [2] * 4 + [3] * 4
    assert trials[0]["point"] == {"lambda_d": 10.0, "gamma": 1.0, "switching": 2}
    rows = text(out, "trials.csv").splitlines()
    assert rows[0].startswith("trial,generation,lambda_d,gamma,switching,objective,max_error")
    assert len(rows) == 14
    best = min((t for t in trials if t["status"] == "ok"), key=lambda t: t["objective"])
    assert best["objective"] <= trials[0]["objective"]
    ssv = read_ssv(os.path.join(out, "controller.ssv"))
    # The tuned values, over the rest of the given controller (not the scenario's reference).
    assert ssv == {**{k: v for k, v in IDENTIFIED.items() if k != "reference"}, **best["point"]}
    assert isinstance(ssv["switching"], int)


@pytest.mark.parametrize("workers", [2])
def test_two_workers_give_the_same_trials_and_controller_as_serially(serial, tmp_path, workers):
    out, _ = serial
    run_tune(tune_of(own_plant()), str(tmp_path), workers=workers, progress=False)
    assert text(tmp_path, "trials.csv") == text(out, "trials.csv")
    assert text(tmp_path, "controller.ssv") == text(out, "controller.ssv")


def test_an_interrupted_tune_resumes_from_its_journal(serial, tmp_path):
    out, _ = serial

    def stop_after_the_first_generation(n_trials):
        if n_trials == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_tune(tune_of(own_plant()), str(tmp_path), workers=0, progress=False,
                 on_generation=stop_after_the_first_generation)
    journal = os.path.join(tmp_path, "runs.jsonl")
    assert len(text(tmp_path, "runs.jsonl").splitlines()) == 5 * 2
    assert not os.path.exists(os.path.join(tmp_path, "trials.csv"))
    run_tune(tune_of(own_plant()), str(tmp_path), workers=0, progress=False)
    assert text(tmp_path, "trials.csv") == text(out, "trials.csv")
    assert text(tmp_path, "controller.ssv") == text(out, "controller.ssv")
    ids = [json.loads(line)["id"] for line in text(tmp_path, "runs.jsonl").splitlines()]
    assert len(ids) == len(set(ids)) == 13 * 2, "a run of the journal was run again"
    assert os.path.getsize(journal) > 0


def test_a_point_the_controller_refuses_is_a_refused_trial(tmp_path):
    # lambda_d·Ts <= 1: above 500 1/s the controller refuses; the start point is there.
    data = own_plant(samples=0, budget=9, variables={"lambda_d": {"from": 5.0, "to": 1000.0,
                                                                  "log": True}})
    data["controller"]["parameters"]["lambda_d"] = 600.0
    trials = run_tune(tune_of(data), str(tmp_path), workers=0, progress=False)
    assert trials[0]["status"] == "refused"
    assert "lambda_d = 600 is out of range" in trials[0]["message"]
    refused = [t for t in trials if t["status"] == "refused"]
    assert all(t["point"]["lambda_d"] > 500 for t in refused)
    assert all(t["point"]["lambda_d"] <= 500 for t in trials if t["status"] == "ok")
    best = read_ssv(os.path.join(tmp_path, "controller.ssv"))
    assert best["lambda_d"] <= 500
    assert ",refused," in text(tmp_path, "trials.csv")


def test_the_chosen_trial_keeps_the_constraints(tmp_path):
    # Sign switching with a high gain chatters: at gamma = 20 u changes sign ~500 times a second.
    limits = {"sign_changes_per_s": 5.0, "variation_per_s": 20.0, "time_saturated": 0.0}
    data = own_plant(samples=0, budget=17, variables={
        "switching": {}, "gamma": {"from": 1.0, "to": 30.0, "log": True}}, constraints=limits)
    data["controller"]["parameters"].update(switching=1, gamma=20.0)
    trials = run_tune(tune_of(data), str(tmp_path), workers=0, progress=False)
    assert trials[0]["status"] == "infeasible" and trials[0]["sign_changes_per_s"] > 100
    ok = [t for t in trials if t["status"] == "ok"]
    best = min(ok, key=lambda t: t["objective"])
    for t in ok:
        assert all(t[k] <= limit for k, limit in limits.items()), t
    for t in trials:
        if t["status"] == "infeasible":
            assert any(t[k] > limit for k, limit in limits.items()), t
    tuned = read_ssv(os.path.join(tmp_path, "controller.ssv"))
    assert (tuned["switching"], tuned["gamma"]) == (best["point"]["switching"],
                                                    best["point"]["gamma"])


def test_a_robust_tune_of_the_own_plant_lowers_identifys_p99(tmp_path):
    """Study 2 in small: 6 plants of the ±30 % Monte Carlo, p99 of the max error."""
    data = own_plant(t_end=4.0, samples=6, budget=25, batch=8, seed=1, robust="p99",
                     sigma0=0.2, variables={"lambda_d": {"from": 5.0, "to": 33.0, "log": True},
                                            "gamma": {"from": 0.3, "to": 30.0, "log": True}})
    t = tune_of(data)
    trials = run_tune(t, str(tmp_path), workers=2, progress=False)
    start, best = trials[0], min((x for x in trials if x["status"] == "ok"),
                                 key=lambda x: x["objective"])
    # The p99 recomputed from the journal's runs of the chosen trial, not taken on trust.
    done = {json.loads(line)["id"]: json.loads(line)
            for line in text(tmp_path, "runs.jsonl").splitlines()}
    errors = [done[r["id"]]["max_error"] for r in t.runs_of(best["point"])]
    assert len(errors) == 6
    assert best["p99_max_error"] == pytest.approx(np.percentile(errors, 99), rel=1e-12)
    assert best["p99_max_error"] < 0.8 * start["p99_max_error"], (start, best)


def test_the_shipped_robust_tune_file_runs(tmp_path):
    """studies/tune_robust.toml as docs/tune.md runs it, made small here (2 plants, 3 s loops,
    9 trials): its start point is trial 0 and every trial it chooses from keeps its constraint."""
    import tomllib
    path = os.path.join(ROOT, "studies", "tune_robust.toml")
    with open(path, "rb") as f:
        data = tomllib.load(f)
    data["scenario"].update(t_end=3.0, window=[1.0, 3.0])
    data["vary"]["sample"]["n"] = 2
    data["tune"].update(budget=9)
    trials = run_tune(Tune(path, data), str(tmp_path), workers=0, progress=False)
    assert len(trials) == 9
    start = data["controller"]["parameters"]
    assert {k: trials[0]["point"][k] for k in ("lambda_d", "gamma", "switching")} == \
        {k: start[k] for k in ("lambda_d", "gamma", "switching")}
    assert trials[0]["status"] in ("ok", "infeasible")
    limit = data["tune"]["constraints"]["sign_changes_per_s"]
    for t in trials:
        if t["status"] == "ok":
            assert t["sign_changes_per_s"] <= limit, t
    assert os.path.isfile(tmp_path / "controller.ssv")


@pytest.mark.parametrize("change, message", [
    (lambda d: d.pop("tune"), "no [tune] section"),
    (lambda d: d["tune"].update(budgte=3), "unknown key(s) ['budgte']"),
    (lambda d: d["tune"]["variables"].update(J2={}), "the controller has no such parameter"),
    (lambda d: d["tune"]["variables"].update(Ts={}), "not a design variable"),
    (lambda d: d["tune"].update(robust="p200"), "tune.robust = 'p200'"),
    (lambda d: d["tune"].update(objective="max_err"), "'max_err' is none of"),
    (lambda d: d["tune"].update(constraints={"chatter": 1.0}), "'chatter' is none of"),
    (lambda d: d["study"].update(laws=["TSMCSPO", "SMCSPO"]), "a tune tunes one law"),
    (lambda d: d["tune"]["variables"].update(lambda_d={"from": 3.0}), "from and to go together"),
    (lambda d: d["tune"]["variables"].update(gamma={"from": 1.0, "to": 2000.0}),
     "tune.variables.gamma.to = 2000.0 is above the controller's declared max 1000.0"),
])
def test_bad_tune_sections_are_refused_naming_the_key(change, message):
    data = own_plant()
    change(data)
    with pytest.raises(StudyError) as e:
        tune_of(data)
    assert message in str(e.value)


def test_ranges_come_from_the_variable_table_and_eq17():
    t = tune_of(own_plant(samples=0, variables={"J1": {}, "lambda_d": {}, "switching": {}}))
    j1, lam, sw = t.variables
    # J1's row allows [0.001, 1000]; narrowed to start/100..start*100 within it, geometric.
    assert (j1.lo, j1.hi, j1.log) == (0.001, pytest.approx(1.240853), True)
    # lambda_d: eq. 17's 1/(15 Ts) at Ts = 2 ms caps the table's 1e6.
    assert lam.hi == pytest.approx(1 / (15 * 0.002)) and lam.lo == pytest.approx(0.1)
    assert sw.values == [1, 2]
    for v in t.variables:
        for z in (0.0, 0.3, 1.0):
            assert v.decode(v.encode(v.decode(z))) == pytest.approx(v.decode(z))


# ---- vendor fixtures (fmu-test/vendor_plants/, built by build.py) ------------------------------

VENDOR = os.path.join(ROOT, "fmu-test", "vendor_plants")
FIXTURES = {
    # A drive holding a constant load of half its input's range from t = 0: identify finds the
    # hold (12 V) and gives Γ from it; the tune moves Γ and the observer's λd (up to eq. 17's cap).
    "loaded_motor": {"input": "SuT.U", "position": "SuT.phiB", "velocity": "SuT.wB",
                     "grid": ("gamma", np.geomspace(100, 1000, 4),
                              "lambda_d", np.geomspace(5, 33.33, 4))},
    # A valve and cylinder with a lightly damped mode, through the amplifier card.
    "resonant_axis": {"amplifier": True, "coils": "coil_a,coil_b", "position": "x:2",
                      "velocity": "v:2",
                      "grid": ("J1", np.geomspace(0.01, 1, 4), "D1", np.geomspace(1, 60, 4))},
}


@pytest.fixture(scope="module")
def vendor_build(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("vendor"))
    subprocess.run([sys.executable, os.path.join(VENDOR, "build.py"), out], check=True,
                   capture_output=True)
    return out


@pytest.mark.parametrize("name", list(FIXTURES))
def test_a_tune_on_a_vendor_fixture_halves_identifys_objective_and_finds_the_grids_best(
        name, vendor_build, tmp_path, monkeypatch):
    """pythonfmu's FMUs step slowly (~1 s per simulated second): 4 s loops, a 4 x 4 grid and
    a tune of 17 trials (the start and two generations of 8) on 2 workers."""
    fixture = FIXTURES[name]
    import sysconfig
    monkeypatch.setenv("LD_PRELOAD", os.path.join(sysconfig.get_config_var("LIBDIR"),
                                                   sysconfig.get_config_var("INSTSONAME")))
    plant = os.path.join(vendor_build, name)
    flags = ["--plant", plant, "--position", fixture["position"], "--velocity",
             fixture["velocity"]]
    if fixture.get("amplifier"):
        flags += ["--amplifier", fmu_path("valve_amplifier.fmu"), "--coils", fixture["coils"]]
    else:
        flags += ["--input", fixture["input"]]
    exe = os.path.join(os.path.dirname(batch_exe()), "closed-loop")
    subprocess.run([exe, "identify", *flags, "--out", str(tmp_path / "identify")], check=True,
                   capture_output=True)
    from runner.tune_cli import main
    a, xs, b, ys = fixture["grid"]
    assert main([*flags, "--controller-params", str(tmp_path / "identify" / "controller.ssv"),
                 "--tune", f"{a},{b}", "--range", f"{a}={xs[0]}:{xs[-1]}",
                 "--range", f"{b}={ys[0]}:{ys[-1]}", "--budget", "17", "--batch", "8",
                 "--t-end", "4", "--workers", "2", "--out", str(tmp_path / "tune"),
                 "--no-plots"]) == 0
    tuned = read_ssv(str(tmp_path / "tune" / "controller.ssv"))
    with open(tmp_path / "tune" / "trials.csv") as f:
        header, *rows = [line.split(",") for line in f.read().splitlines()]
    col = {c: i for i, c in enumerate(header)}
    start = float(rows[0][col["objective"]])
    best = min(float(r[col["objective"]]) for r in rows if r[col["status"]] == "ok")
    assert best <= 0.5 * start, (start, best)
    # The grid, run here through the batch command with the tune's own scenario.
    base = read_ssv(str(tmp_path / "identify" / "controller.ssv"))
    runs = []
    for x in xs:
        for y in ys:
            runs.append({"id": f"{x}-{y}", "h": base.get("Ts", 0.002), "t_end": 4.0,
                         "window": [1.0, 4.0], "unstable_deg": 10.0,
                         "controller": {"reference": 1, "switching": 2, "eps_c": 0.2,
                                        "gamma": 1.0, **base, a: float(x), b: float(y)}})
    mapping = {k: fixture[k] for k in ("input", "position", "velocity", "coils") if k in fixture}
    amplifier = fmu_path("valve_amplifier.fmu") if fixture.get("amplifier") else None
    results = tasks.run_chunk(batch_exe(), fmu_path("tsmcspo.fmu"), plant, runs, mapping,
                              amplifier)
    grid_best = min(r["max_error"] for r in results if r["status"] in ("ok", "saturated"))
    assert best <= 1.1 * grid_best, (best, grid_best, tuned)


def test_from_the_plant_flags_identify_runs_first_and_loop_reads_the_tuned_controller(tmp_path):
    from runner.tune_cli import main
    plant = fmu_path("hydraulic_servo.fmu")
    out = tmp_path / "tune"
    assert main(["--plant", plant, "--model", "2", "--tune", "lambda_d,gamma", "--budget", "9",
                 "--t-end", "4", "--workers", "0", "--no-plots", "--out", str(out)]) == 0
    identified = read_ssv(str(out / "identify" / "controller.ssv"))
    with open(out / "trials.csv") as f:
        header, *rows = [line.split(",") for line in f.read().splitlines()]
    col = {c: i for i, c in enumerate(header)}
    # Trial 0 is identify's recommendation as loop applies it.
    assert float(rows[0][col["lambda_d"]]) == identified["lambda_d"]
    assert float(rows[0][col["gamma"]]) == identified["gamma"]
    best = min((r for r in rows if r[col["status"]] == "ok"),
               key=lambda r: float(r[col["objective"]]))
    exe = os.path.join(os.path.dirname(batch_exe()), "closed-loop")
    shown = subprocess.run([exe, "loop", "--plant", plant, "--model", "2", "--controller-params",
                            str(out / "controller.ssv"), "--t-end", "4", "--no-plots", "--out",
                            str(tmp_path / "loop")], check=True, capture_output=True, text=True)
    (loop_max,) = re.findall(r"max error 1-4 s ([\d.]+) deg", shown.stdout)
    assert float(loop_max) == pytest.approx(float(best[col["max_error"]]), abs=6e-6)
    assert float(best[col["max_error"]]) <= float(rows[0][col["max_error"]])


def test_a_reference_csv_ships_to_the_workers_and_drives_the_loop(serial, tmp_path):
    out, _ = serial
    csv = tmp_path / "ref.csv"
    t = np.arange(0.0, 3.5, 0.002)
    w = 2 * np.pi * 0.5
    a = 0.02  # rad
    with open(csv, "w") as f:
        f.write("t,theta_ref,omega_ref,alpha_ref\n")
        for x in map(float, t):
            f.write(f"{x!r},{a * np.sin(w * x):.17g},{a * w * np.cos(w * x):.17g},"
                    f"{-a * w * w * np.sin(w * x):.17g}\n")
    data = own_plant(budget=5, reference_csv=str(csv))
    serially = run_tune(tune_of(data), str(tmp_path / "serial"), workers=0, progress=False)
    run_tune(tune_of(data), str(tmp_path / "dask"), workers=2, progress=False)
    assert text(tmp_path / "dask", "trials.csv") == text(tmp_path / "serial", "trials.csv")
    # Not Figure 6's loop: the same controller tracks the sine with another error.
    figure6 = text(out, "trials.csv").splitlines()[1]
    assert serially[0]["max_error"] != float(figure6.split(",")[6])
    assert serially[0]["status"] == "ok" and serially[0]["max_error"] < 0.1
