//! Builds the FMU cdylibs and packs them as `.fmu` archives.
//!
//! The modelDescription.xml and documentation/index.html packed are the ones the FMU's build
//! script generated into its OUT_DIR in the same cargo build that produced the binary, so the
//! three cannot disagree.

use crate::Result;
use crate::fresh::Inputs;
use crate::setup;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One FMU of the workspace: cargo package and modelIdentifier.
pub struct FmuPackage {
    pub package: &'static str,
    pub model_identifier: &'static str,
}

pub const FMUS: &[FmuPackage] = &[
    FmuPackage {
        package: "tsmcspo",
        model_identifier: "tsmcspo",
    },
    FmuPackage {
        package: "hydraulic_servo",
        model_identifier: "hydraulic_servo",
    },
    FmuPackage {
        package: "valve_amplifier",
        model_identifier: "valve_amplifier",
    },
    // The plant split at the valve/cylinder seam (plant/valve, plant/cylinder).
    FmuPackage {
        package: "hydraulic_servo_valve",
        model_identifier: "hydraulic_servo_valve",
    },
    FmuPackage {
        package: "hydraulic_servo_cylinder",
        model_identifier: "hydraulic_servo_cylinder",
    },
];

pub use devtools::paths::{fmu_dir, host_fmu_dir, target_dir, workspace_root};

/// An FMI 2.0 platform the FMUs carry a binary for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    /// x86_64 Linux, linked against glibc 2.17 (manylinux2014's baseline).
    Linux64,
    /// x86_64 Windows (x86_64-pc-windows-gnu), depending on system DLLs only.
    Win64,
    /// 64-bit ARM Linux (ARM industrial PCs, real-time targets), glibc 2.17: FMI 3.0 only.
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux];

    /// The folder under `binaries/`: FMI 2.0's name (section 2.1) where it has one, else the
    /// FMI 3.0 platform tuple.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// Whether the FMI 2.0 archive carries this binary. FMI 2.0 names folders for x86 only;
    /// 2.0.4 points other platforms to FMI 3.0's tuples, which FMPy's FMI 2.0 loader does not
    /// read, while FMPy and OpenModelica put aarch64 Linux into `linux64`, where our x86_64
    /// binary is: no convention a master follows, so the ARM binary ships in FMI 3.0 only.
    pub fn in_fmi2(self) -> bool {
        self != Platform::Aarch64Linux
    }

    fn library_suffix(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
        }
    }
}

/// The platform of this machine, for `cargo xtask fmu --host`. Hosts the FMUs have no
/// binary folder for are refused rather than packed under a wrong name.
pub fn host_platform() -> Result<Platform> {
    platform_of(std::env::consts::OS, std::env::consts::ARCH)
}

fn platform_of(os: &str, arch: &str) -> Result<Platform> {
    match (os, arch) {
        ("linux", "x86_64") => Ok(Platform::Linux64),
        ("windows", "x86_64") => Ok(Platform::Win64),
        (os, arch) => Err(format!(
            "this host is {os} {arch}: the FMUs are built for x86_64 Linux (binaries/linux64) and \
x86_64 Windows (binaries/win64) only; build them on an x86_64 Linux machine"
        )
        .into()),
    }
}

/// Which binaries `build_and_pack_with` makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// linux64 (glibc 2.17) and win64: what the FMUs ship with (`cargo xtask fmu`).
    AllPlatforms,
    /// The host's platform only, a plain `cargo build --release` (`cargo xtask fmu --host`).
    HostOnly,
}

impl Scope {
    /// Where the archives go: `target/fmu/` holds the portable ones only, so that what a user
    /// finds there always ships; a host-only pack goes to `target/fmu-host/`.
    pub fn dir(self) -> PathBuf {
        match self {
            Scope::AllPlatforms => fmu_dir(),
            Scope::HostOnly => host_fmu_dir(),
        }
    }
}

struct Built {
    out_dir: PathBuf,
    cdylib: PathBuf,
}

/// The cargo command that builds the FMUs' release cdylibs for `platform`.
fn build_command(platform: Platform, scope: Scope) -> Result<Command> {
    let mut command = setup::cargo();
    if scope == Scope::HostOnly {
        command.args(["build", "--release"]);
        return Ok(command);
    }
    match platform {
        Platform::Linux64 => {
            // zig links against the glibc 2.17 symbol versions; zig and cargo-zigbuild come
            // from the venv.
            command = setup::cargo_zigbuild();
            command
                .args(["--release", "--target", "x86_64-unknown-linux-gnu.2.17"])
                .env("CARGO_ZIGBUILD_PYTHON_PATH", setup::venv_python());
        }
        Platform::Aarch64Linux => {
            // zig links against glibc 2.17 as for linux64; std for aarch64 from Debian's
            // rustc-web sources (rustup cannot add targets here), in its own target folder.
            command = setup::cargo_zigbuild();
            command
                .args(["--release", "--target", "aarch64-unknown-linux-gnu.2.17"])
                .env("CARGO_ZIGBUILD_PYTHON_PATH", setup::venv_python())
                .env("RUSTC_BOOTSTRAP", "1")
                .env("RUSTC", setup::DEBIAN_RUSTC)
                .args(["-Z", "build-std=std,panic_abort", "--target-dir"])
                .arg(target_dir().join("aarch64-build-std"));
        }
        Platform::Win64 => {
            // The DLL's COFF symbol table is a third of its size and no use to a master.
            command
                .args(["build", "--release", "--target", setup::WINDOWS_TARGET])
                .env("CARGO_PROFILE_RELEASE_STRIP", "symbols");
            if std::env::consts::OS != "windows" {
                command.env(
                    "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER",
                    setup::MINGW_GCC,
                );
            }
            match setup::windows_std() {
                Some(setup::WindowsStd::Rustup) => {}
                Some(setup::WindowsStd::DebianBuildStd) => {
                    // Another rustc: its own target folder, so that the host's builds stay fresh.
                    command
                        .env("RUSTC_BOOTSTRAP", "1")
                        .env("RUSTC", setup::DEBIAN_RUSTC)
                        .args(["-Z", "build-std=std,panic_abort", "--target-dir"])
                        .arg(target_dir().join("win64-build-std"));
                }
                None => {
                    return Err(format!(
                        "no standard library for {}: `rustup target add {0}`, or Debian's rustc-web \
and rust-web-src (`cargo xtask setup` installs them when root)",
                        setup::WINDOWS_TARGET
                    )
                    .into());
                }
            }
        }
    }
    Ok(command)
}

/// Builds the FMU packages for `platform`, reading cargo's JSON messages for each package's
/// OUT_DIR and cdylib path.
fn cargo_build_release(platform: Platform, scope: Scope) -> Result<BTreeMap<String, Built>> {
    let metadata = cargo_metadata::MetadataCommand::new()
        .manifest_path(workspace_root().join("Cargo.toml"))
        .no_deps()
        .exec()?;
    let package_of = |id: &cargo_metadata::PackageId| {
        metadata
            .packages
            .iter()
            .find(|p| &p.id == id)
            .and_then(|p| FMUS.iter().find(|f| p.name.as_str() == f.package))
    };
    let mut command = build_command(platform, scope)?;
    command.arg("--message-format=json-render-diagnostics");
    for fmu in FMUS {
        command.args(["-p", fmu.package]);
    }
    let output = command.stderr(Stdio::inherit()).output()?;
    if !output.status.success() {
        return Err(format!("building the FMUs for {} failed", platform.folder()).into());
    }
    let mut out_dirs = BTreeMap::new();
    let mut cdylibs = BTreeMap::new();
    for message in cargo_metadata::Message::parse_stream(output.stdout.as_slice()) {
        match message? {
            cargo_metadata::Message::BuildScriptExecuted(script) => {
                if let Some(fmu) = package_of(&script.package_id) {
                    out_dirs.insert(fmu.package, script.out_dir.into_std_path_buf());
                }
            }
            cargo_metadata::Message::CompilerArtifact(artifact) => {
                let Some(fmu) = package_of(&artifact.package_id) else {
                    continue;
                };
                if !artifact.target.is_kind(cargo_metadata::TargetKind::CDyLib) {
                    continue;
                }
                let suffix = format!(".{}", platform.library_suffix());
                if let Some(file) = artifact
                    .filenames
                    .iter()
                    .find(|f| f.as_str().ends_with(&suffix))
                {
                    cdylibs.insert(fmu.package, file.clone().into_std_path_buf());
                }
            }
            _ => {}
        }
    }
    let mut built = BTreeMap::new();
    for fmu in FMUS {
        let out_dir = out_dirs
            .remove(fmu.package)
            .ok_or_else(|| format!("cargo reported no build-script output for {}", fmu.package))?;
        let cdylib = cdylibs.remove(fmu.package).ok_or_else(|| {
            format!(
                "cargo reported no {} cdylib for {}",
                platform.folder(),
                fmu.package
            )
        })?;
        built.insert(fmu.package.to_string(), Built { out_dir, cdylib });
    }
    Ok(built)
}

/// Builds every FMU of `FMUS` for the platforms of `scope` and writes
/// `<scope's folder>/<modelIdentifier>.fmu` (and the FMI 3.0 archives below its `fmi3/`).
/// Returns the FMI 2.0 paths.
pub fn build_and_pack_with(scope: Scope) -> Result<Vec<PathBuf>> {
    let platforms = match scope {
        Scope::AllPlatforms => {
            // Cross builds from x86_64 Linux (zig for glibc 2.17, mingw-w64 for Windows).
            if host_platform()? != Platform::Linux64 {
                return Err(
                    "cargo xtask fmu builds every platform on x86_64 Linux hosts only; \
use `cargo xtask fmu --host` for this host's binary"
                        .into(),
                );
            }
            setup::ensure_cross_toolchains()?;
            Platform::ALL.to_vec()
        }
        Scope::HostOnly => vec![host_platform()?],
    };
    // The platforms' builds at once: each has its own target folder (linux64 target/, the
    // build-std ones their own), and each spends long stretches on one core (the FMU crates
    // build in one codegen unit, then link), which the others fill.
    let built: Vec<std::result::Result<BTreeMap<String, Built>, String>> =
        std::thread::scope(|s| {
            let handles: Vec<_> = platforms
                .iter()
                .map(|&platform| {
                    s.spawn(move || cargo_build_release(platform, scope).map_err(|e| e.to_string()))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err("a build thread panicked".to_string()))
                })
                .collect()
        });
    let mut builds = Vec::new();
    for (&platform, result) in platforms.iter().zip(built) {
        builds.push((platform, result?));
    }
    let dir = scope.dir();
    std::fs::create_dir_all(&dir)?;
    let mut written = Vec::new();
    for fmu in FMUS {
        let fmi2_path = dir.join(format!("{}.fmu", fmu.model_identifier));
        let inputs = fmu_inputs(fmu, &dir, &builds)?;
        if inputs.fresh() {
            println!(
                "up to date: {} and its FMI 3.0 archive(s)",
                fmi2_path.display()
            );
            written.push(fmi2_path);
            continue;
        }
        let mut xml: Option<String> = None;
        let mut html: Option<String> = None;
        let mut binaries = Vec::new();
        let mut fmi3_out_dir = None;
        for (platform, built) in &builds {
            let b = built
                .get(fmu.package)
                .ok_or_else(|| format!("no build of {}", fmu.package))?;
            fmi3_out_dir.get_or_insert_with(|| b.out_dir.clone());
            let this_xml = std::fs::read_to_string(b.out_dir.join("modelDescription.xml"))?;
            // One modelDescription.xml for all binaries: every build must have generated it alike.
            if xml.as_ref().is_some_and(|x| *x != this_xml) {
                return Err(format!(
                    "{}: the {} build generated a different modelDescription.xml",
                    fmu.package,
                    platform.folder()
                )
                .into());
            }
            xml = Some(this_xml);
            html.get_or_insert(generated_documentation(&b.out_dir)?);
            binaries.push((*platform, std::fs::read(&b.cdylib)?));
        }
        let (Some(xml), Some(html)) = (xml, html) else {
            return Err("no platform to build".into());
        };
        let path = fmi2_path;
        write_fmu(&path, fmu.model_identifier, &xml, &binaries, &html)?;
        let folders: Vec<&str> = binaries
            .iter()
            .filter(|(p, _)| p.in_fmi2())
            .map(|(p, _)| p.folder())
            .collect();
        println!("packed {} ({})", path.display(), folders.join(", "));
        let mut archives = vec![path.clone()];
        if let Some(out_dir) = &fmi3_out_dir {
            archives.extend(crate::pack3::write_fmi3_fmu_for_platforms(
                fmu, out_dir, &dir, &binaries,
            )?);
        }
        inputs.record(&archives)?;
        written.push(path);
    }
    Ok(written)
}

/// What the archives of `fmu` in `dir` are packed from: its binary of every platform built and
/// what its build scripts generated (descriptions, documentation pages).
fn fmu_inputs(
    fmu: &FmuPackage,
    dir: &Path,
    builds: &[(Platform, BTreeMap<String, Built>)],
) -> Result<Inputs> {
    let mut binaries = Vec::new();
    let mut generated = Vec::new();
    for (_, built) in builds {
        let b = built
            .get(fmu.package)
            .ok_or_else(|| format!("no build of {}", fmu.package))?;
        binaries.push(b.cdylib.as_path());
        generated.push(b.out_dir.as_path());
    }
    Inputs::new(&pack_key(dir, fmu.model_identifier), &binaries, &generated)
}

/// The record's key of the archives `name` in `dir`: one per folder, so that a host-only pack
/// and a portable one do not write each other's archives again.
pub fn pack_key(dir: &Path, name: &str) -> String {
    match dir.file_name() {
        Some(folder) => format!("{}-{name}", folder.to_string_lossy()),
        None => name.to_string(),
    }
}

fn write_fmu(
    path: &Path,
    model_identifier: &str,
    xml: &str,
    binaries: &[(Platform, Vec<u8>)],
    html: &str,
) -> Result {
    let file = std::fs::File::create(path)?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        // A fixed timestamp keeps the archive the same from build to build.
        .last_modified_time(zip::DateTime::default());
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    for (platform, binary) in binaries.iter().filter(|(p, _)| p.in_fmi2()) {
        let binary_name = format!(
            "binaries/{}/{model_identifier}.{}",
            platform.folder(),
            platform.library_suffix()
        );
        zip.start_file(binary_name, options.unix_permissions(0o755))?;
        zip.write_all(binary)?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(html.as_bytes())?;
    zip.finish()?;
    Ok(())
}

/// documentation/index.html as the FMU's build script generated it from the variable table
/// and the FMU's hand-written fragment (`fmi_core::codegen::html`), beside modelDescription.xml.
fn generated_documentation(out_dir: &Path) -> Result<String> {
    let path = out_dir.join("documentation.html");
    std::fs::read_to_string(&path).map_err(|e| {
        format!(
            "{}: {e} (written by the FMU's build script)",
            path.display()
        )
        .into()
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_host_only_pack_and_a_portable_one_go_to_their_own_folders_and_records() {
        assert_eq!(Scope::AllPlatforms.dir(), fmu_dir());
        assert_eq!(Scope::HostOnly.dir(), host_fmu_dir());
        assert_ne!(fmu_dir(), host_fmu_dir());
        let key = |scope: Scope| pack_key(&scope.dir(), "tsmcspo");
        assert_eq!(key(Scope::AllPlatforms), "fmu-tsmcspo");
        assert_eq!(key(Scope::HostOnly), "fmu-host-tsmcspo");
    }

    #[test]
    fn only_x86_64_linux_and_windows_hosts_have_a_binary_folder() {
        assert_eq!(platform_of("linux", "x86_64").unwrap(), Platform::Linux64);
        assert_eq!(platform_of("windows", "x86_64").unwrap(), Platform::Win64);
        for (os, arch) in [("linux", "aarch64"), ("linux", "x86"), ("macos", "aarch64")] {
            let message = platform_of(os, arch).unwrap_err().to_string();
            assert!(message.contains(&format!("{os} {arch}")), "{message}");
            assert!(
                message.contains("linux64") && message.contains("win64"),
                "{message}"
            );
        }
    }
}
