"""The shipped SSP (target/fmu/hydraulic_servo_tsmcspo.ssp) in two independent SSP masters from
PyPI, OSP libcosim (libcosimpy 0.0.6) and Ecos (ecospy 0.7.2), and the FMI 3.0 FMUs in Ecos.

Each master runs in a child process (`ssp_masters.py`): libcosim aborts its process when an FMU
returns an error. Both step every component and then exchange values (Jacobi), so each is
compared with the native master in the same order (`closed-loop run --coupling jacobi`): the
controller's tracking error e, step for step. The SSP's own ParameterBindings choose TSMCSPO
with the built-in Figure 6 reference and the reduced plant; a law chosen through each master's
own API (libcosim `integer_initial_value`, Ecos `set_integer` before `init`) gives SMC.

Ecos applies the parameter set named in `init(parameter_set=...)` at initialization, over values
set with `set_integer` before: a law chosen through its API therefore sets the three selectors
itself and names no set. Without either, Ecos applies no binding and the loop does not move."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest

from loop_helpers import LAWS, SSP_CONTROLLER as CONTROLLER, SSP_PLANT as PLANT, fmu_path, metrics, native_run, \
    target_dir

SSP = "hydraulic_servo_tsmcspo.ssp"
PARAMETER_SET = "section4_tsmcspo"
HERE = os.path.dirname(os.path.abspath(__file__))
H = 0.002


def in_child(*args):
    """One run of `ssp_masters.py`: its observations, or a failure with what it printed."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run.npz")
        r = subprocess.run([sys.executable, os.path.join(HERE, "ssp_masters.py"), *args, "--out", out],
                           capture_output=True, text=True, timeout=900)
        assert r.returncode == 0 and os.path.exists(out), \
            f"{args[0]} could not run it (exit {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
        with np.load(out) as data:
            return {k: data[k] for k in data.files}


def t_axis(n):
    return np.arange(n) * H


LAWS_RUN = ("SMC", "TSMCSPO")
# Table 2 of the paper: max error and steady-state error [deg].
PAPER = {"SMC": (0.134, 0.0432), "TSMCSPO": (0.0042, 0.0)}


@pytest.fixture(scope="module")
def jacobi():
    """The native master in the masters' order, per law (Section 4, reduced plant)."""
    fmu_path(SSP)
    return {law: native_run("--section", "4", "--law", law, "--coupling", "jacobi") for law in LAWS_RUN}


@pytest.fixture(scope="module")
def gauss_seidel():
    """Table 2's metrics of the native master in its own order (no delay), per law."""
    fmu_path(SSP)
    return {law: metrics(r["t"], r["e"]) for law in LAWS_RUN
            for r in [native_run("--section", "4", "--law", law)]}


def compare(master, run, native, law):
    e = run[f"{CONTROLLER}.e"]
    assert len(e) == len(native["e"]) == 20000
    # The same calls in the same order: the same error, step for step.
    d = np.max(np.abs(e - native["e"]))
    m = metrics(t_axis(len(e)), e)
    print(f"{master}, {law}: max |e - e_native_jacobi| = {d:.3g} rad; max error {m['max_error']:.4f} deg, "
          f"steady state {m['steady_state']:.6f} deg")
    assert d <= 1e-9, (master, law, d)
    # The plant moves: the bindings (or the master's own setter) took effect.
    assert np.max(np.abs(run[f"{PLANT}.theta"])) > 0.1, "the loop did not move: parameters not applied"
    return m


def check_table2(m, law, gauss_seidel):
    """What Table 2 says, as test_loop.py checks the native master: the max error within a
    factor 2 of the paper's, SMC's steady-state error within 10 % of its 0.0432 deg, none for
    TSMCSPO; and the Jacobi coupling's one step of delay moves the max error by less than a quarter from the
    native Gauss-Seidel run (SMC 0.1261 against 0.1278 deg, TSMCSPO 0.0034 against 0.0030 deg)."""
    paper_max, paper_ss = PAPER[law]
    gs = gauss_seidel[law]
    print(f"  {law}: max error {m['max_error']:.4f} deg (native Gauss-Seidel {gs['max_error']:.4f}, "
          f"paper {paper_max}), steady state {m['steady_state']:.6f} deg (paper {paper_ss})")
    assert paper_max / 2 <= m["max_error"] <= paper_max * 2, m
    if law == "SMC":
        assert abs(m["steady_state"] / paper_ss - 1.0) <= 0.10, m
    else:
        assert m["steady_state"] < 1e-4, m
    assert abs(m["max_error"] - gs["max_error"]) <= 0.25 * gs["max_error"], (m, gs)


def section4(law):
    """The Section 4 selectors, through a master's own Integer setter."""
    return ["--integer", f"{CONTROLLER}.controller={LAWS[law]}", "--integer", f"{CONTROLLER}.reference=1",
            "--integer", f"{PLANT}.model=1"]


def test_libcosim_runs_the_shipped_ssp_with_its_bindings(jacobi, gauss_seidel):
    run = in_child("libcosim", fmu_path(SSP))
    check_table2(compare("libcosim", run, jacobi["TSMCSPO"], "TSMCSPO"), "TSMCSPO", gauss_seidel)


def test_libcosim_sets_the_law_through_integer_initial_value(jacobi, gauss_seidel):
    # Over the SSP's bindings: the law alone.
    run = in_child("libcosim", fmu_path(SSP), "--integer", f"{CONTROLLER}.controller={LAWS['SMC']}")
    check_table2(compare("libcosim", run, jacobi["SMC"], "SMC"), "SMC", gauss_seidel)


def test_ecos_runs_the_shipped_ssp_with_its_bindings(jacobi, gauss_seidel):
    run = in_child("ecos", fmu_path(SSP), "--parameter-set", PARAMETER_SET)
    check_table2(compare("ecos", run, jacobi["TSMCSPO"], "TSMCSPO"), "TSMCSPO", gauss_seidel)


def test_ecos_applies_no_binding_unless_init_names_the_set():
    run = in_child("ecos", fmu_path(SSP), "--t-end", "2")
    assert np.max(np.abs(run[f"{PLANT}.theta"])) == 0.0, "Ecos applied a binding init did not name"


def test_ecos_sets_the_law_through_set_integer(jacobi, gauss_seidel):
    run = in_child("ecos", fmu_path(SSP), *section4("SMC"))
    check_table2(compare("ecos", run, jacobi["SMC"], "SMC"), "SMC", gauss_seidel)


@pytest.mark.parametrize("law", LAWS_RUN)
def test_ecos_runs_the_fmi3_fmus(jacobi, gauss_seidel, law):
    fmi3 = os.path.join(target_dir(), "fmu", "fmi3")
    run = in_child("ecos-fmus", os.path.join(fmi3, "tsmcspo.fmu"), os.path.join(fmi3, "hydraulic_servo.fmu"),
                   *section4(law))
    check_table2(compare("ecos (FMI 3.0)", run, jacobi[law], law), law, gauss_seidel)


SPLIT_LOOP = "hydraulic_servo_split_tsmcspo.ssp"


@pytest.mark.parametrize("master", ["libcosim", "ecos"])
def test_the_loop_on_the_split_plant_tracks_as_on_the_one_fmu_plant(master):
    """The shipped loop on the plant as its valve and cylinder FMUs (hydraulic_servo_split_tsmcspo.ssp,
    its bindings: TSMCSPO, the Figure 6 reference) against the shipped loop on the nonlinear
    one-FMU plant (`servo.model` = 2), in the same master: both masters step every component
    in parallel (Jacobi), so the split adds a step of delay at the seam, in both directions; the
    max error 1-25 s stays within 1.25x (observed: libcosim 1.13x, Ecos 1.17x; the controller's
    defaults, not tuned to the nonlinear plant, chatter)."""
    nonlinear = ["--integer", f"{PLANT}.model=2"]
    if master == "libcosim":
        one = in_child("libcosim", fmu_path(SSP), *nonlinear)
        split = in_child("libcosim", fmu_path(SPLIT_LOOP), "--plant", "cylinder")
    else:
        # Ecos applies a set only when init names it, and then after set_integer: the selectors
        # of the one-FMU loop through set_integer alone.
        one = in_child("ecos", fmu_path(SSP), "--integer", f"{CONTROLLER}.controller={LAWS['TSMCSPO']}",
                       "--integer", f"{CONTROLLER}.reference=1", *nonlinear)
        split = in_child("ecos", fmu_path(SPLIT_LOOP), "--parameter-set", PARAMETER_SET,
                         "--plant", "cylinder")
    m_one = metrics(t_axis(len(one[f"{CONTROLLER}.e"])), one[f"{CONTROLLER}.e"])
    m_split = metrics(t_axis(len(split[f"{CONTROLLER}.e"])), split[f"{CONTROLLER}.e"])
    print(f"{master}: max error 1-25 s {m_split['max_error']:.4f} deg on the split plant, "
          f"{m_one['max_error']:.4f} deg on the one FMU")
    assert np.ptp(split["cylinder.theta"]) > 0.5 and np.ptp(one[f"{PLANT}.theta"]) > 0.5
    assert m_split["max_error"] <= 1.25 * m_one["max_error"], (m_split, m_one)
    assert np.max(np.abs(split["cylinder.theta"] - one[f"{PLANT}.theta"])) < 0.05
