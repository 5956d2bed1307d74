//! `cargo xtask wheel`: `target/wheels/tsmcspo_fmu-<version>-py3-none-manylinux2014_x86_64...whl`,
//! the Python package for users without Rust (docs/python.md).
//!
//! maturin builds it (`bindings = "bin"`, python/pyproject.toml): it builds the master's two
//! binaries, `closed-loop` and `closed-loop-batch`, linked by zig against glibc 2.17 (through
//! cargo-zigbuild's `zig cc` and the venv's ziglang, as the FMUs' linux64 binaries), audits their
//! symbol versions against manylinux2014 and installs them as the wheel's scripts. The Python API
//! runs those binaries, so its results are the command line's byte for byte; an extension module
//! would be a second front end of the master to keep equal to the first.
//!
//! maturin packs the Python package from a staging folder `target/wheel/stage/`: the package
//! (python/tsmcspo_fmu), the study runner (studies/runner, as `tsmcspo_fmu.runner`), the plots
//! (master/plot.py) and the portable FMUs and SSPs of `cargo xtask fmu` (every platform, both
//! standards), none of which is copied into the source tree.

use crate::Result;
use crate::pack::{FMUS, Scope, fmu_dir, target_dir, workspace_root};
use crate::setup::{VenvUse, ensure_libclang, ensure_venv, run};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The platforms a portable FMU carries, by archive: FMI 2.0 folders and FMI 3.0 tuples.
const FMI2_FOLDERS: [&str; 2] = ["linux64", "win64"];
const FMI3_FOLDERS: [&str; 3] = ["x86_64-linux", "x86_64-windows", "aarch64-linux"];

/// The Rust target the wheel's binaries are for; maturin's `--compatibility` checks glibc 2.17.
const TARGET: &str = "x86_64-unknown-linux-gnu";
const COMPATIBILITY: &str = "manylinux2014";
/// zig's name for that target at manylinux2014's glibc.
const ZIG_TARGET: &str = "x86_64-linux-gnu.2.17";

pub fn wheels_dir() -> PathBuf {
    target_dir().join("wheels")
}

pub fn wheel() -> Result {
    ensure_libclang()?;
    let python = ensure_venv(VenvUse::Everything)?;
    crate::ssp::pack_with_systems(Scope::AllPlatforms)?;
    let fmus = fmu_dir();
    check_portable(&fmus)?;
    let stage = target_dir().join("wheel").join("stage");
    stage_package(&stage, &fmus)?;
    let bin = python
        .parent()
        .ok_or("the venv's python has no folder")?
        .to_path_buf();
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut dirs = vec![bin.clone()];
    dirs.extend(std::env::split_paths(&path));
    let out = wheels_dir();
    // An older version's wheel beside the new one would be installed by `pip install *.whl`.
    if out.is_dir() {
        for entry in std::fs::read_dir(&out)? {
            let entry = entry?.path();
            if entry.extension().is_some_and(|e| e == "whl") {
                std::fs::remove_file(entry)?;
            }
        }
    }
    let zig_cc = write_zig_cc(&bin, &target_dir().join("wheel"))?;
    // Not `--zig`: maturin runs cargo once per binary and appends its zig flags to
    // BINDGEN_EXTRA_CLANG_ARGS_<target> each time, so the second run sees another value than the
    // first and both rebuild bindgen, fmi-sys and the master on every call (40 s for nothing).
    // Linking through zig ourselves gives the same glibc 2.17 binaries with a stable
    // environment: a wheel with nothing changed builds in about a second.
    run(Command::new(bin.join("maturin"))
        .current_dir(&stage)
        .args(["build", "--release", "--target", TARGET])
        .args(["--compatibility", COMPATIBILITY, "--out"])
        .arg(&out)
        // Its own target folder: the target is this host's triple, so the linker setting
        // applies to build scripts and proc macros too, and sharing target/ would rebuild the
        // host's build of the workspace after every wheel and the wheel after every host build.
        .env("CARGO_TARGET_DIR", target_dir().join("wheel").join("cargo"))
        .env(linker_variable(), &zig_cc)
        .env(format!("CC_{}", TARGET.replace('-', "_")), &zig_cc)
        .env("PATH", std::env::join_paths(dirs)?))?;
    for entry in std::fs::read_dir(&out)? {
        let entry = entry?.path();
        if entry.extension().is_some_and(|e| e == "whl") {
            println!("wheel: {}", entry.display());
        }
    }
    Ok(())
}

/// `CARGO_TARGET_<TRIPLE>_LINKER` of the wheel's target.
fn linker_variable() -> String {
    format!(
        "CARGO_TARGET_{}_LINKER",
        TARGET.replace('-', "_").to_uppercase()
    )
}

/// Writes `dir/zigcc-<glibc target>`, a C compiler and linker for glibc 2.17: cargo-zigbuild's
/// `zig cc` (which drops the flags zig does not take) with the venv's zig, as cargo-zigbuild's
/// own wrappers call it for the FMUs' linux64 binaries. Returns its path.
fn write_zig_cc(venv_bin: &Path, dir: &Path) -> Result<PathBuf> {
    let quoted = |p: &Path| -> Result<String> {
        p.to_str()
            .filter(|s| !s.contains('\''))
            .map(|s| format!("'{s}'"))
            .ok_or_else(|| {
                format!(
                    "{}: not a path a shell script takes as written",
                    p.display()
                )
                .into()
            })
    };
    let script = format!(
        "#!/bin/sh\n\
         export CARGO_ZIGBUILD_ZIG_COMMAND={python}\n\
         export CARGO_ZIGBUILD_ZIG_COMMAND_ARGS='-m ziglang'\n\
         exec {zigbuild} zig cc -- -g -fno-sanitize=all -target {ZIG_TARGET} \"$@\"\n",
        python = quoted(&venv_bin.join("python"))?,
        zigbuild = quoted(&venv_bin.join("cargo-zigbuild"))?,
    );
    std::fs::create_dir_all(dir)?;
    let path = dir.join(format!("zigcc-{ZIG_TARGET}"));
    // Rewritten only when it changes: cargo tracks the linker's path, not its time stamp, but
    // an unchanged file is one less thing to wonder about.
    if std::fs::read_to_string(&path).ok().as_deref() != Some(script.as_str()) {
        std::fs::write(&path, script)?;
    }
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
    Ok(path)
}

/// Refuses FMUs that lack a platform (a `--host` pack left in target/fmu): the wheel ships the
/// portable archives only.
fn check_portable(fmus: &Path) -> Result {
    for fmu in FMUS {
        let path = fmus.join(format!("{}.fmu", fmu.model_identifier));
        require_binaries(&path, &FMI2_FOLDERS)?;
        let path3 = fmus
            .join("fmi3")
            .join(format!("{}.fmu", fmu.model_identifier));
        require_binaries(&path3, &FMI3_FOLDERS)?;
    }
    Ok(())
}

fn require_binaries(path: &Path, folders: &[&str]) -> Result {
    let archive = zip::ZipArchive::new(
        std::fs::File::open(path)
            .map_err(|e| format!("{}: {e} (cargo xtask fmu packs it)", path.display()))?,
    )?;
    for folder in folders {
        let prefix = format!("binaries/{folder}/");
        if !archive.file_names().any(|n| n.starts_with(&prefix)) {
            return Err(format!(
                "{} has no {prefix}: not the portable pack of `cargo xtask fmu`",
                path.display()
            )
            .into());
        }
    }
    Ok(())
}

/// The folder maturin packs: python/pyproject.toml pointed at the master's manifest, and the
/// package with everything it carries.
fn stage_package(stage: &Path, fmus: &Path) -> Result {
    let root = workspace_root();
    if stage.exists() {
        std::fs::remove_dir_all(stage)?;
    }
    let package = stage.join("tsmcspo_fmu");
    copy_tree(&root.join("python").join("tsmcspo_fmu"), &package)?;
    copy_tree(
        &root.join("studies").join("runner"),
        &package.join("runner"),
    )?;
    std::fs::copy(root.join("master").join("plot.py"), package.join("plot.py"))?;
    let bundled = package.join("fmu");
    std::fs::create_dir_all(bundled.join("fmi3"))?;
    for entry in std::fs::read_dir(fmus)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "fmu" || e == "ssp") {
            std::fs::copy(&path, bundled.join(path.file_name().ok_or("no file name")?))?;
        }
    }
    for entry in std::fs::read_dir(fmus.join("fmi3"))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "fmu") {
            std::fs::copy(
                &path,
                bundled
                    .join("fmi3")
                    .join(path.file_name().ok_or("no file name")?),
            )?;
        }
    }
    let pyproject = std::fs::read_to_string(root.join("python").join("pyproject.toml"))?;
    std::fs::write(
        stage.join("pyproject.toml"),
        with_manifest_path(&pyproject, &root.join("master").join("Cargo.toml"))?,
    )?;
    Ok(())
}

/// pyproject.toml with `manifest-path` set in its `[tool.maturin]` table, the one line the
/// staged copy adds (maturin reads the manifest from there when the project is elsewhere).
fn with_manifest_path(pyproject: &str, manifest: &Path) -> Result<String> {
    let table = "[tool.maturin]\n";
    if pyproject.matches(table).count() != 1 {
        return Err("python/pyproject.toml: needs exactly one [tool.maturin] table".into());
    }
    let manifest = manifest
        .to_str()
        .filter(|m| !m.contains(['"', '\\']))
        .ok_or_else(|| format!("{}: not a path TOML takes as written", manifest.display()))?;
    Ok(pyproject.replacen(
        table,
        &format!("{table}manifest-path = \"{manifest}\"\n"),
        1,
    ))
}

/// Copies the files of `from` into `to`, leaving Python's caches behind.
fn copy_tree(from: &Path, to: &Path) -> Result {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let name = entry.file_name();
        if name == "__pycache__" {
            continue;
        }
        let path = entry.path();
        if entry.file_type()?.is_dir() {
            copy_tree(&path, &to.join(&name))?;
        } else {
            std::fs::copy(&path, to.join(&name))?;
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_staged_pyproject_names_the_masters_manifest() {
        let text = "[project]\nname = \"x\"\n\n[tool.maturin]\nbindings = \"bin\"\n";
        let staged = with_manifest_path(text, Path::new("/w/master/Cargo.toml")).unwrap();
        assert_eq!(
            staged,
            "[project]\nname = \"x\"\n\n[tool.maturin]\nmanifest-path = \"/w/master/Cargo.toml\"\nbindings = \"bin\"\n"
        );
        assert!(with_manifest_path("[project]\n", Path::new("/m")).is_err());
        assert!(with_manifest_path(text, Path::new("/a\"b")).is_err());
    }

    #[test]
    fn the_repositorys_pyproject_is_staged() {
        let text = std::fs::read_to_string(workspace_root().join("python/pyproject.toml")).unwrap();
        let staged = with_manifest_path(&text, Path::new("/m/Cargo.toml")).unwrap();
        assert!(staged.contains("bindings = \"bin\""), "{staged}");
    }
}
