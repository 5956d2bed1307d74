"""The Python wheel (docs/python.md), printed side by side:

1. from `pip install` of the wheel into a fresh venv to Table 2 on the screen: the install
   (its base dependencies, from pip's cache, as on a user's second machine; the first download
   is the network's), then `python -m tsmcspo_fmu demo` until it has printed Table 2, and until it is
   done (Section 5, Figure 2, the plots); target: Table 2 within 30 s on 2 cores; then the
   install of the `studies` extra into the same venv;
2. the API's `loop` (the binary, loop.csv read, metrics.txt parsed; the DataFrame is made when
   first asked for) against the command line's `closed-loop loop` on the same plant and
   parameters, both without plots, best of 15 each (this VM's timing moves by ±15 ms from one
   run to the next); target: the API within 1.1x of the command line.

Run: .venv/bin/python benches/wheel.py [--quick]   (builds the wheel with `cargo xtask wheel`,
nothing to do when nothing changed). --quick (`cargo xtask test`) leaves out the extra's install
and takes the best of 3 loops. On a machine shared with other work the numbers move; read the
ratios.
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "fmu-test"))
from test_wheel import user_env  # noqa: E402

QUICK = "--quick" in sys.argv[1:]
REPEAT = 3 if QUICK else 15


def build_wheel():
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "run", "--quiet", "-p", "xtask", "--", "wheel"], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL)
    (wheel,) = glob.glob(os.path.join(ROOT, "target", "wheels", "tsmcspo_fmu-*.whl"))
    return wheel


def install_to_table2(wheel, folder):
    """Seconds of `python -m venv` + `pip install`, and of the demo to Table 2 and to its end."""
    start = time.monotonic()
    subprocess.run([sys.executable, "-m", "venv", folder], check=True)
    python = os.path.join(folder, "bin", "python")
    subprocess.run([python, "-m", "pip", "install", "--quiet", wheel], check=True,
                   env=user_env(python))
    installed = time.monotonic()
    demo = subprocess.Popen([python, "-m", "tsmcspo_fmu", "demo", "--out",
                             os.path.join(folder, "demo")], stdout=subprocess.PIPE, text=True,
                            env=user_env(python))
    table2 = None
    for line in demo.stdout:
        if table2 is None and line.startswith("TSMCSPO"):
            table2 = time.monotonic()
    if demo.wait() != 0 or table2 is None:
        raise RuntimeError("the demo failed or printed no Table 2")
    done = time.monotonic()
    return python, installed - start, table2 - start, done - start


def best(seconds):
    return min(seconds)


def loop_api_against_cli(python, folder):
    code = textwrap.dedent(f"""
        import subprocess, time, tsmcspo_fmu
        from tsmcspo_fmu import fmu_path, identify, loop
        fmus = str(fmu_path("tsmcspo").parent)
        ssv = identify(fmu_path("hydraulic_servo"), model=2).write_ssv({folder!r})
        cli = [str(tsmcspo_fmu.executable("closed-loop")), "loop", "--plant",
               str(fmu_path("hydraulic_servo")), "--model", "2", "--controller-params", str(ssv),
               "--fmu-dir", fmus, "--out", {os.path.join(folder, "cli")!r}, "--no-plots"]
        times = {{"cli": [], "api": []}}
        for _ in range({REPEAT}):
            t = time.perf_counter()
            subprocess.run(cli, check=True, stdout=subprocess.DEVNULL)
            times["cli"].append(time.perf_counter() - t)
            t = time.perf_counter()
            loop(fmu_path("hydraulic_servo"), model=2, controller_params=ssv)
            times["api"].append(time.perf_counter() - t)
        print(min(times["cli"]), min(times["api"]))
    """)
    out = subprocess.run([python, "-c", code], capture_output=True, text=True, check=True,
                         env=user_env(python)).stdout
    cli, api = (float(x) for x in out.split())
    return cli, api


def main():
    wheel = build_wheel()
    print(f"wheel {os.path.basename(wheel)}, {os.path.getsize(wheel) / 1e6:.1f} MB")
    folder = tempfile.mkdtemp(prefix="tsmcspo-wheel-bench-")
    try:
        python, install, table2, done = install_to_table2(wheel, os.path.join(folder, "venv"))
        print(f"fresh venv + pip install (base dependencies from pip's cache): {install:.1f} s")
        print(f"pip install to Table 2 printed: {table2:.1f} s (target <= 30 s); "
              f"to the demo's end with its plots: {done:.1f} s")
        cli, api = loop_api_against_cli(python, folder)
        if not QUICK:
            start = time.monotonic()
            subprocess.run([python, "-m", "pip", "install", "--quiet", wheel + "[studies]"],
                           check=True, env=user_env(python))
            print(f"then pip install of the [studies] extra (study(), tune()): "
                  f"{time.monotonic() - start:.1f} s")
        print(f"40 s loop on the nonlinear plant, best of {REPEAT}: command line {cli:.3f} s, "
              f"API loop() {api:.3f} s = {api / cli:.2f}x (target <= 1.1x)")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
