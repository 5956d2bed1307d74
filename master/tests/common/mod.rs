//! What the tests that run the `closed-loop` command line share.
#![allow(dead_code, clippy::unwrap_used, clippy::panic)]

use std::process::Command;

/// Runs `closed-loop ARGS` with the variables `env` set; returns whether it succeeded and its
/// stdout and stderr.
pub fn closed_loop_status(args: &[&str], env: &[(&str, String)]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_closed-loop"))
        .envs(env.iter().map(|(k, v)| (k, v)))
        .args(args)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

/// Runs `closed-loop ARGS`, which must succeed; returns its stdout and stderr.
pub fn closed_loop(args: &[&str]) -> String {
    let (ok, text) = closed_loop_status(args, &[]);
    assert!(ok, "closed-loop {args:?} failed:\n{text}");
    text
}

/// The number after `key` in the first line that has it.
pub fn number_after(text: &str, key: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.contains(key))
        .unwrap_or_else(|| panic!("no `{key}` in:\n{text}"));
    let rest = &line[line.find(key).unwrap() + key.len()..];
    rest.split_whitespace()
        .next()
        .unwrap()
        .trim_end_matches(',')
        .parse()
        .unwrap_or_else(|e| panic!("`{key}` in `{line}`: {e}"))
}
