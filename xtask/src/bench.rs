//! `cargo xtask bench`: every benchmark as `benches/README.md` shows it. The table's "run"
//! column is the list: each row's first command is run as written (a `cargo ...` command with
//! this cargo, `.venv/bin/python ...` with the venv), after what the benchmarks need is built:
//! the packed FMUs, the release native master, the Cortex-M firmware. A command that ends in
//! `[--quick]` takes that flag: `bench --quick` passes it, `bench` does not. `cargo xtask test`
//! ends with `bench --quick`, so a command the README shows cannot rot; the numbers are printed,
//! not judged (speed targets are read on an idle machine, never asserted in a test).

use crate::Result;
use crate::pack::workspace_root;
use crate::setup::{cargo, run, venv_python};
use std::process::Command;

/// A benchmark command of the README's table, split into words.
#[derive(Debug, PartialEq, Eq)]
pub struct BenchCommand {
    pub file: String,
    pub words: Vec<String>,
    /// The command ends in `[--quick]`: it takes `--quick` to leave out its longest parts.
    pub takes_quick: bool,
}

/// How the table writes the optional flag.
const OPTIONAL_QUICK: &str = "[--quick]";

/// The table rows of `benches/README.md`: `| `file` | `command` ... | what |`.
pub fn commands(readme: &str) -> std::result::Result<Vec<BenchCommand>, String> {
    let mut found = Vec::new();
    for line in readme.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // "", file, run, what, "" for a table row; skip the header and its rule.
        if cells.len() < 4 || !cells[1].starts_with('`') {
            continue;
        }
        let code = |cell: &str| cell.split('`').nth(1).map(str::to_string);
        let file = code(cells[1]).ok_or_else(|| format!("no file in row {line:?}"))?;
        let command = code(cells[2]).ok_or_else(|| format!("no command for {file}"))?;
        let mut words: Vec<String> = command.split_whitespace().map(str::to_string).collect();
        let takes_quick = words.last().is_some_and(|w| w == OPTIONAL_QUICK);
        if takes_quick {
            words.pop();
        }
        if words.iter().any(|w| w == OPTIONAL_QUICK) {
            return Err(format!(
                "{file}: {OPTIONAL_QUICK} goes at the command's end"
            ));
        }
        if takes_quick && words.first().is_some_and(|w| w == "cargo") {
            // cargo would read the flag as its own; a bench binary's flags follow `--`.
            return Err(format!(
                "{file}: {OPTIONAL_QUICK} is for the Python benchmarks"
            ));
        }
        match words.first().map(String::as_str) {
            Some("cargo" | ".venv/bin/python") => found.push(BenchCommand {
                file,
                words,
                takes_quick,
            }),
            _ => {
                return Err(format!(
                    "{file}: cannot run {command:?} (cargo or .venv/bin/python)"
                ));
            }
        }
    }
    if found.is_empty() {
        return Err("benches/README.md lists no benchmark".into());
    }
    Ok(found)
}

/// The flag a benchmark marked `[--quick]` takes to leave out its longest measurements.
pub const QUICK: &str = "--quick";

/// `quick`: the rows that take it run with `--quick` (`cargo xtask test`'s check that every
/// command still runs); without it, every measurement.
pub fn bench(quick: bool) -> Result {
    let root = workspace_root();
    let readme = std::fs::read_to_string(root.join("benches").join("README.md"))?;
    let commands = commands(&readme)?;
    crate::ssp::pack_with_systems(crate::pack::Scope::AllPlatforms)?;
    crate::embedded::build_firmware()?;
    run(cargo().args(["build", "--release", "-p", "closed-loop"]))?;
    for c in &commands {
        let mut command = if c.words[0] == "cargo" {
            let mut command = cargo();
            command.args(&c.words[1..]);
            command
        } else {
            let mut command = Command::new(venv_python());
            command.current_dir(&root).args(&c.words[1..]);
            command
        };
        if quick && c.takes_quick {
            command.arg(QUICK);
        }
        println!("xtask: benchmark {}", c.file);
        run(&mut command)?;
    }
    println!("xtask: {} benchmarks ran", commands.len());
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn every_row_of_the_benchmark_table_is_a_command_xtask_runs() {
        let readme =
            std::fs::read_to_string(workspace_root().join("benches").join("README.md")).unwrap();
        let commands = commands(&readme).unwrap();
        // Every benchmark source file has its row.
        let mut sources: Vec<String> = Vec::new();
        for (dir, prefix) in [("benches", ""), ("benches/plant", "plant/")] {
            for entry in std::fs::read_dir(workspace_root().join(dir)).unwrap() {
                let name = entry.unwrap().file_name().to_string_lossy().into_owned();
                if name.ends_with(".rs") || name.ends_with(".py") {
                    sources.push(format!("{prefix}{name}"));
                }
            }
        }
        sources.sort();
        let mut listed: Vec<String> = commands.iter().map(|c| c.file.clone()).collect();
        listed.sort();
        assert_eq!(listed, sources);
        assert!(commands.iter().all(|c| c.words.len() >= 2));
        // The ones that take --quick say what it leaves out.
        for c in commands.iter().filter(|c| c.takes_quick) {
            let source = std::fs::read_to_string(workspace_root().join("benches").join(&c.file));
            assert!(
                source.unwrap().contains(QUICK),
                "{} takes no {QUICK}",
                c.file
            );
        }
        assert!(commands.iter().any(|c| c.takes_quick));
    }

    #[test]
    fn a_row_with_another_program_is_refused() {
        let table = "| file | run | what |\n|---|---|---|\n| `x.rs` | `make x` | x |\n";
        assert!(commands(table).unwrap_err().contains("x.rs"));
        assert!(commands("no table").is_err());
        let ok = "| `a.rs` | `cargo bench --bench a -- loop 10` under valgrind | a |\n";
        assert_eq!(
            commands(ok).unwrap(),
            [BenchCommand {
                file: "a.rs".into(),
                words: ["cargo", "bench", "--bench", "a", "--", "loop", "10"]
                    .map(String::from)
                    .to_vec(),
                takes_quick: false,
            }]
        );
        let quick = "| `t.py` | `.venv/bin/python benches/t.py [--quick]` | t |\n";
        let parsed = commands(quick).unwrap();
        assert_eq!(parsed[0].words, [".venv/bin/python", "benches/t.py"]);
        assert!(parsed[0].takes_quick);
        let misplaced = "| `t.py` | `.venv/bin/python [--quick] benches/t.py` | t |\n";
        assert!(commands(misplaced).unwrap_err().contains("end"));
        let cargo = "| `c.rs` | `cargo bench --bench c [--quick]` | c |\n";
        assert!(commands(cargo).unwrap_err().contains("Python"));
    }
}
