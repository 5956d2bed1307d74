//! The packed archives: the files an FMI master expects, and for each platform a binary that
//! exports exactly the FMI 2.0 CS API (the plant also the FMI 2.0 ME API) and needs nothing beyond the system's own libraries:
//! linux64 only glibc's libraries and libgcc_s, at symbol versions up to 2.17 (manylinux2014);
//! win64 only DLLs every Windows 10 has.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use devtools::paths::PACKED_FMUS as FMUS;
use std::io::Read;
use std::process::Command;

/// fmi2GetTypesPlatform through fmi2GetStringStatus: the Co-Simulation API of FMI 2.0.
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The Model Exchange functions of FMI 2.0 beyond those it shares with Co-Simulation: the
/// plant exports them (its modelDescription.xml declares <ModelExchange>), the controller not.
const FMI2_ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// The archive's file names, and its binary for `platform` ("linux64.so", "win64.dll")
/// written to a temporary file.
fn unpack_binary(name: &str, folder: &str, suffix: &str) -> (Vec<String>, std::path::PathBuf) {
    let file = std::fs::File::open(devtools::paths::portable_fmu(name)).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let names: Vec<String> = archive.file_names().map(String::from).collect();
    let mut binary = Vec::new();
    archive
        .by_name(&format!("binaries/{folder}/{name}.{suffix}"))
        .unwrap()
        .read_to_end(&mut binary)
        .unwrap();
    let path = std::env::temp_dir().join(format!(
        "packaging-test-{}-{name}.{suffix}",
        std::process::id()
    ));
    std::fs::write(&path, binary).unwrap();
    (names, path)
}

/// The FMI 2.0 functions FMU `name` must export: CS for every FMU, ME too for the plant.
fn sorted_fmi2_functions(name: &str) -> Vec<&'static str> {
    let mut wanted = FMI2_CS_FUNCTIONS.to_vec();
    if name == "hydraulic_servo" {
        wanted.extend(FMI2_ME_FUNCTIONS);
    }
    wanted.sort();
    wanted
}

fn tool_output(program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn archives_hold_description_binaries_and_documentation() {
    for name in FMUS {
        let (names, so) = unpack_binary(name, "linux64", "so");
        std::fs::remove_file(so).ok();
        for expected in [
            "modelDescription.xml",
            "documentation/index.html",
            &format!("binaries/linux64/{name}.so"),
            &format!("binaries/win64/{name}.dll"),
        ] {
            assert!(
                names.iter().any(|n| n == expected),
                "{name}: {expected} missing in {names:?}"
            );
        }
        // FMI 2.0 has no folder name masters agree on for ARM: the aarch64 binary is FMI 3.0's.
        assert!(
            !names.iter().any(|n| n.contains("aarch64")),
            "{name}: {names:?}"
        );
    }
}

#[test]
fn linux64_binaries_export_fmi2_and_need_glibc_2_17_at_most() {
    for name in FMUS {
        let (_, so) = unpack_binary(name, "linux64", "so");
        // Exactly the 34 CS functions of the standard (44 with ME), nothing else but the fmi3* entry points of
        // the same binary (checked against the FMI 3.0 header in fmu-test/test_fmi3_cs.py).
        let symbols = tool_output("nm", &["-D", "--defined-only", so.to_str().unwrap()])
            .expect("nm (binutils)");
        let mut exported: Vec<&str> = symbols
            .lines()
            .filter_map(|l| l.split_whitespace().nth(2))
            .filter(|s| !s.starts_with('_') || s.starts_with("fmi2"))
            .filter(|s| !s.starts_with("fmi3"))
            .collect();
        exported.sort();
        assert_eq!(
            exported,
            sorted_fmi2_functions(name),
            "{name}: exported symbols"
        );
        // Needs nothing beyond the C runtime (glibc before 2.34 kept pthread and dl apart).
        let dynamic =
            tool_output("readelf", &["-d", so.to_str().unwrap()]).expect("readelf (binutils)");
        for line in dynamic.lines().filter(|l| l.contains("(NEEDED)")) {
            let ok = [
                "libc.so",
                "libm.so",
                "libgcc_s.so",
                "ld-linux",
                "libpthread.so",
                "libdl.so",
            ]
            .iter()
            .any(|lib| line.contains(lib));
            assert!(ok, "{name} needs {line}");
        }
        // Every glibc symbol version it binds is at most 2.17: it loads on RHEL 7 and later.
        let table = tool_output("objdump", &["-T", so.to_str().unwrap()]).expect("objdump");
        let versions: Vec<(u32, u32)> = table
            .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
            .filter_map(|word| word.strip_prefix("GLIBC_"))
            .filter_map(|v| {
                let mut parts = v.split('.').map(|n| n.parse::<u32>().ok());
                Some((parts.next()??, parts.next().flatten().unwrap_or(0)))
            })
            .collect();
        assert!(
            versions.len() > 10,
            "{name}: no glibc symbols read: {table}"
        );
        let newest = versions.iter().max().unwrap();
        assert!(
            *newest <= (2, 17),
            "{name} binds GLIBC_{}.{}",
            newest.0,
            newest.1
        );
        std::fs::remove_file(so).ok();
    }
}

/// DLLs of every Windows 10 installation that the win64 binaries may import.
const WINDOWS_SYSTEM_DLLS: [&str; 8] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "ws2_32.dll",
    "userenv.dll",
    "advapi32.dll",
];

#[test]
fn win64_binaries_export_fmi2_and_need_only_system_dlls() {
    for name in FMUS {
        let (_, dll) = unpack_binary(name, "win64", "dll");
        let headers = tool_output("x86_64-w64-mingw32-objdump", &["-p", dll.to_str().unwrap()])
            .expect("x86_64-w64-mingw32-objdump (binutils-mingw-w64)");
        // The export name table: lines "[   0] fmi2CancelStep" after its heading.
        let table = headers
            .split("[Ordinal/Name Pointer] Table")
            .nth(1)
            .expect("an export table");
        let mut exported: Vec<&str> = table
            .lines()
            .skip(1)
            .take_while(|l| l.trim_start().starts_with('['))
            .filter_map(|l| l.rsplit(']').next().map(str::trim))
            // The fmi3* entry points of the same binary (checked in fmu-test/test_fmi3_cs.py).
            .filter(|s| !s.starts_with("fmi3"))
            .collect();
        exported.sort();
        assert_eq!(
            exported,
            sorted_fmi2_functions(name),
            "{name}: exported functions"
        );
        let imports: Vec<String> = headers
            .lines()
            .filter_map(|l| l.trim().strip_prefix("DLL Name: "))
            .map(str::to_ascii_lowercase)
            .collect();
        assert!(imports.iter().any(|d| d == "kernel32.dll"), "{imports:?}");
        for dll_name in &imports {
            assert!(
                WINDOWS_SYSTEM_DLLS.contains(&dll_name.as_str()),
                "{name}.dll imports {dll_name}, which is not a Windows system DLL"
            );
        }
        std::fs::remove_file(dll).ok();
    }
}

#[test]
fn documentation_lists_every_variable_with_its_unit() {
    let file = std::fs::File::open(devtools::paths::portable_fmu("tsmcspo")).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let mut html = String::new();
    archive
        .by_name("documentation/index.html")
        .unwrap()
        .read_to_string(&mut html)
        .unwrap();
    for v in tsmcspo::variables::DESCRIPTION.variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} missing",
            v.name
        );
        if let Some(unit) = v.unit {
            assert!(html.contains(unit));
        }
    }
    assert!(html.contains(tsmcspo::GUID));
    // the hand-written fragment, verbatim (a missing one fails the build)
    assert!(html.contains(include_str!("../src/documentation.html")));
}

#[test]
fn interface_document_names_every_variable_of_both_fmus() {
    use fmi::traits::FmiImport;
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/INTERFACE.md")).unwrap();
    for name in ["tsmcspo", "hydraulic_servo"] {
        let import = fmi_test_support::fmi2::import(&devtools::paths::portable_fmu(name));
        for v in &import.model_description().model_variables.variables {
            assert!(
                doc.contains(&format!("`{}`", v.name)),
                "docs/INTERFACE.md does not list {name}.{}",
                v.name
            );
        }
    }
}

/// The FMI 3.0 archives, the Scheduled Execution controller `tsmcspo_clocked` included: exactly
/// the description, the documentation and one binary per FMI 3.0 platform tuple, named by the
/// description's modelIdentifier, each the very binary of the model's FMI 2.0 archive (one
/// shared library serves every FMU of a model).
#[test]
fn fmi3_archives_carry_the_fmi2_binaries_under_their_own_model_identifier() {
    let read = |path: &std::path::Path, entry: &str| {
        let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
        let mut bytes = Vec::new();
        archive
            .by_name(entry)
            .unwrap_or_else(|e| panic!("{}: {entry}: {e}", path.display()))
            .read_to_end(&mut bytes)
            .unwrap();
        bytes
    };
    let fmi3_dir = devtools::paths::portable_fmu("tsmcspo")
        .parent()
        .unwrap()
        .join("fmi3");
    for (name, package, interface) in [
        ("tsmcspo", "tsmcspo", "CoSimulation"),
        ("tsmcspo_clocked", "tsmcspo", "ScheduledExecution"),
        ("hydraulic_servo", "hydraulic_servo", "CoSimulation"),
        ("valve_amplifier", "valve_amplifier", "CoSimulation"),
        (
            "hydraulic_servo_valve",
            "hydraulic_servo_valve",
            "CoSimulation",
        ),
        (
            "hydraulic_servo_cylinder",
            "hydraulic_servo_cylinder",
            "CoSimulation",
        ),
    ] {
        let path = fmi3_dir.join(format!("{name}.fmu"));
        let archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut names: Vec<String> = archive.file_names().map(String::from).collect();
        names.sort();
        let mut expected = vec![
            format!("binaries/aarch64-linux/{name}.so"),
            format!("binaries/x86_64-linux/{name}.so"),
            format!("binaries/x86_64-windows/{name}.dll"),
            "documentation/index.html".to_string(),
            "modelDescription.xml".to_string(),
        ];
        expected.sort();
        assert_eq!(names, expected, "{name}");
        let xml = String::from_utf8(read(&path, "modelDescription.xml")).unwrap();
        assert!(
            xml.contains(&format!("<{interface} modelIdentifier=\"{name}\"")),
            "{name}: <{interface}> names the archive's binaries"
        );
        let fmi2 = devtools::paths::portable_fmu(package);
        for (tuple, folder, suffix) in [
            ("x86_64-linux", "linux64", "so"),
            ("x86_64-windows", "win64", "dll"),
        ] {
            assert!(
                read(&path, &format!("binaries/{tuple}/{name}.{suffix}"))
                    == read(&fmi2, &format!("binaries/{folder}/{package}.{suffix}")),
                "{name}: the {tuple} binary is that of {package}.fmu"
            );
        }
    }
}
