"""Every command the README shows in a shell block, and every command of the docs/ pages the
README links, is run: here, as written (placeholders filled in), or by the test named beside it,
which must still contain what shows it runs that command. A command added to a page without a
runner fails this test; so does a runner that went away. The benchmarks' commands are run by `cargo xtask bench` (xtask/src/bench.rs)."""
import os
import re
import subprocess
import sys
import sysconfig

import pytest

from loop_helpers import ROOT, fmu_path

README = os.path.join(ROOT, "README.md")


def linked_pages(readme_text):
    """The docs/ pages the README links, in the order it first links them."""
    pages = []
    for target in re.findall(r"\]\((docs/[^)#]+\.md)", readme_text):
        if target not in pages:
            pages.append(target)
    return pages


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


def run(command, tmp_path, env=None, cwd=ROOT):
    r = subprocess.run(command, shell=True, cwd=cwd, capture_output=True, text=True, timeout=900,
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


def shown_output(text, command):
    """The lines the README shows under the prompt `$ command` (continuations joined), up to
    the next prompt or the block's end."""
    lines, block, i = text.splitlines(), None, 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if line.startswith("```"):
            block = line[3:].strip() if block is None else None
            continue
        if block not in ("text", "") or not line.startswith("$ "):
            continue
        joined = line[2:]
        while joined.endswith("\\") and i < len(lines):
            joined = joined[:-1].rstrip() + " " + lines[i].strip()
            i += 1
        if joined != command:
            continue
        out = []
        while i < len(lines) and not lines[i].startswith(("```", "$ ")):
            out.append(lines[i])
            i += 1
        return out
    return []


def libpython():
    return os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME"))


def as_shown(prepare):
    """Runs the command as written (after `prepare`, which builds what it names; the prompt's
    `.../libpython3.11.so.1.0` is this Python's), and checks that it prints every line the
    README shows under it, in that order: a line `...` stands for lines left out, `...` in a
    line for any text (a folder of this machine), and the wall time of a run is not compared."""
    def check(command, tmp_path):
        cwd = prepare()
        page, text = next(((p, t) for p, t in PAGES.items() if shown_output(t, command)),
                          ("README.md", ""))
        shown = [l for l in shown_output(text, command)
                 if l.strip() != "..." and "simulated in" not in l]
        assert len(shown) >= 5, f"{command}: no page shows output under it"
        out = run(command.replace(".../libpython3.11.so.1.0", libpython()), tmp_path, cwd=cwd)
        printed = iter(out.splitlines())
        for line in shown:
            pattern = re.compile(".*".join(re.escape(part) for part in line.split("...")))
            assert any(pattern.fullmatch(p) for p in printed), \
                f"{command}: {page} shows\n{line}\nand the run printed (in order) no such line:\n{out}"
    return check


def run_own_plant(command, tmp_path):
    """identify and loop on the shipped plant, in the order the README shows them (loop reads
    identify's controller.ssv)."""
    for c in COMMANDS:
        if c.startswith(("cargo xtask identify --plant target/fmu-host/", "cargo xtask loop --plant target/fmu-host/")):
            run(c, tmp_path)
        if c == command:
            break


def vendor_build():
    return os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")),
                        "vendor-plants", "build")


def build_vendor_cylinder():
    """VendorCylinder.fmu as build.py writes it (the README: in target/vendor-plants/build/fmus),
    where the command runs."""
    sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
    import build
    folder = os.path.join(vendor_build(), "fmus")
    build.build_fmu("VendorCylinder.py", folder)
    return folder


def build_valve_cylinder():
    """target/vendor-plants/build/valve_cylinder.ssp, as build.py writes it by default."""
    sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
    import build
    build.build_system("valve_cylinder", vendor_build())
    return ROOT


def build_valve_cylinder_loop():
    """target/vendor-plants/build/valve_cylinder_loop/, the wrapper, as build.py writes it."""
    sys.path.insert(0, os.path.join(ROOT, "fmu-test", "vendor_plants"))
    import build
    build.build_wrapper("valve_cylinder_loop", vendor_build(),
                        fmu_dir=os.path.dirname(fmu_path("valve_amplifier.fmu")))
    return ROOT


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
    (r"^cargo xtask (identify|loop) --plant target/fmu-host/", run_own_plant),
    # The shipped robust tune file, at a smaller size (fmu-test/test_tune.py reads it).
    (r"^cargo xtask tune studies/tune_robust\.toml ", evidence("fmu-test/test_tune.py", "tune_robust.toml")),
    # The fixture's tune, at a smaller budget, with the grid it is checked against.
    (r"^LD_PRELOAD=\S+ cargo xtask tune --plant target/vendor-plants/build/resonant_axis ",
     evidence("fmu-test/test_tune.py", '"resonant_axis"', "tune_cli import main")),
    (r"^LD_PRELOAD=\S+ cargo xtask tune --plant target/vendor-plants/build/loaded_motor ",
     evidence("fmu-test/test_tune.py", '"loaded_motor"', "tune_cli import main")),
    (r"^UPDATE_GOLDEN=1 cargo test ", evidence("devtools/src/golden.rs", "UPDATE_GOLDEN")),
    (r"^LD_PRELOAD=\S+ cargo xtask loop --plant VendorCylinder\.fmu ", as_shown(build_vendor_cylinder)),
    (r"^LD_PRELOAD=\S+ cargo xtask loop --plant target/vendor-plants/build/valve_cylinder\.ssp ",
     as_shown(build_valve_cylinder)),
    (r"^LD_PRELOAD=\S+ cargo xtask loop --plant target/vendor-plants/build/valve_cylinder_loop ",
     as_shown(build_valve_cylinder_loop)),
]


def runner(command):
    for pattern, how in RUNNERS:
        if re.search(pattern, command):
            return how
    return None


README_TEXT = open(README, encoding="utf-8").read()
PAGES = {"README.md": README_TEXT}
for _page in linked_pages(README_TEXT):
    with open(os.path.join(ROOT, _page), encoding="utf-8") as _f:
        PAGES[_page] = _f.read()
COMMANDS = list(dict.fromkeys(c for text in PAGES.values() for c in shell_commands(text)))


def test_the_readme_links_every_docs_page():
    """A page in docs/ that the landing page does not link is a page no reader finds."""
    pages = sorted(f"docs/{f}" for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    assert [p for p in pages if p not in PAGES] == []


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
    assert shown_output(text, "cargo b --c") == ["out"]
    assert shown_output("```\n$ a\n1\n2\n$ b\n3\n```\n", "a") == ["1", "2"]
    assert shown_output("```\n$ a\n1\n2\n$ b\n3\n```\n", "b") == ["3"]
