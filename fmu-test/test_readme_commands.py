"""Every command the README shows in a shell block is run: here, as written (placeholders filled
in), or by the test named beside it, which must still contain what shows it runs that command.
A command added to the README without a runner fails this test; so does a runner that went
away. The benchmarks' commands are run by `cargo xtask bench` (xtask/src/bench.rs)."""
import os
import re
import subprocess
import sys

import pytest

from loop_helpers import ROOT, fmu_path

README = os.path.join(ROOT, "README.md")


def shell_commands(text):
    """The command lines of the README's ```sh blocks, and of its ```text and untagged blocks
    the lines a `$ ` prompt marks; continuation lines joined; comments dropped."""
    commands, block, joined = [], None, ""
    for line in text.splitlines():
        if line.startswith("```"):
            block = line[3:].strip() if block is None else None
            continue
        if block not in ("sh", "bash", "text", ""):
            continue
        if block in ("text", "") and not joined:
            if not line.startswith("$ "):
                continue
            line = line[2:]
        line = joined + re.sub(r"\s+#.*$", "", line).strip()
        joined = ""
        if line.endswith("\\"):
            joined = line[:-1].rstrip() + " "
            continue
        if line and not line.startswith("#"):
            commands.append(line)
    return commands


def run(command, tmp_path, env=None):
    r = subprocess.run(command, shell=True, cwd=ROOT, capture_output=True, text=True, timeout=900,
                       env={**os.environ, **(env or {})})
    assert r.returncode == 0, f"{command}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout


def run_check(command, tmp_path):
    out = run(command.replace("path/to/model.fmu", fmu_path("tsmcspo.fmu")).replace(
        "path/to/modelDescription.xml", os.path.join(ROOT, "modelDescription", "fmi3", "modelDescription.xml")),
        tmp_path)
    assert out.count("taken") == 2 and "REFUSED" not in out, out


def run_study(command, tmp_path):
    fmu_path("tsmcspo.fmu")
    out_dir = tmp_path / "study"
    command = re.sub(r"--out \S+", f"--out {out_dir}", command.replace("FILE.toml", "studies/smoke.toml"))
    run(command, tmp_path)
    assert (out_dir / "results.csv").is_file()


def evidence(path, *needles):
    """The command is run by the test in `path`, which contains every needle."""
    def check(command, tmp_path):
        text = open(os.path.join(ROOT, path), encoding="utf-8").read()
        for needle in needles:
            assert needle in text, f"{command}: {path} no longer contains {needle!r}"
    return check


# (pattern of the command, how it is run). First match wins.
RUNNERS = [
    (r"^cargo xtask demo$", evidence("xtask/src/setup.rs", "crate::demo::demo(&[])")),
    (r"^cargo xtask test$", evidence(".ci/run", "cargo xtask test")),
    (r"^cargo run -p fmi-description --example check -- ", run_check),
    # 240 runs: the study benchmark runs it (benches/study.py, by cargo xtask bench).
    (r"^cargo xtask study studies/beta_mass\.toml ", evidence("benches/study.py", "beta_mass.toml")),
    (r"^cargo xtask study \S+ --out \S+ --scheduler ", evidence("fmu-test/test_study.py", "--scheduler")),
    (r"^cargo xtask study \S+ --out \S+( --workers \d+)?$", run_study),
    (r"^UPDATE_GOLDEN=1 cargo test ", evidence("devtools/src/golden.rs", "UPDATE_GOLDEN")),
    # `cargo xtask loop` builds the FMUs and runs `closed-loop loop`, as this test does.
    (r"^cargo xtask loop --plant VendorCylinder\.fmu --input i_coil:80 --position rod_position:2 --param x_start=0\.05",
     evidence("master/tests/vendor_plants.rs", '"loop"', "i_coil:80", "rod_position:2", "x_start=0.05")),
    (r"^LD_PRELOAD=\S+ cargo xtask loop --plant target/vendor-plants/build/valve_cylinder\.ssp "
     r"--amplifier target/fmu/valve_amplifier\.fmu --coils axis\.coil_a,axis\.coil_b "
     r"--position position:0\.002 --velocity velocity:2 --substeps 2$",
     evidence("master/tests/vendor_plants.rs", "fn the_valve_and_cylinder_bench_through_the_amplifier_identifies_and_tracks",
              '"axis.coil_a,axis.coil_b"', '"position:0.002"', '"velocity:2"', '"--substeps"')),
]


def runner(command):
    for pattern, how in RUNNERS:
        if re.search(pattern, command):
            return how
    return None


COMMANDS = shell_commands(open(README, encoding="utf-8").read())


def test_the_readme_shows_commands_and_each_has_a_runner():
    assert len(COMMANDS) >= 8, COMMANDS
    assert [c for c in COMMANDS if runner(c) is None] == []


@pytest.mark.parametrize("command", COMMANDS)
def test_readme_command_runs(command, tmp_path):
    how = runner(command)
    assert how is not None, f"no runner for the README's command {command!r}"
    how(command, tmp_path)


def test_the_extraction_reads_prompts_continuations_and_comments():
    text = "```sh\ncargo a  # x\n# only a comment\n```\n```text\n$ cargo b \\\n  --c\nout\n```\n```python\ncargo d\n```\n"
    assert shell_commands(text) == ["cargo a", "cargo b --c"]
    assert shell_commands("```\n$ X=1 cargo e\nout\n```\n") == ["X=1 cargo e"]
