//! The reviewed copies of the generated modelDescription.xml (FMI 2.0 and FMI 3.0) must be
//! current, and the GUID / instantiation token must be the hash of each. When the variable
//! table changes this test fails; refresh the copies with
//! `UPDATE_GOLDEN=1 cargo test -p valve_amplifier --test model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).

fn golden(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

devtools::reviewed_descriptions_are_current!(valve_amplifier);

/// amplifier/README.md is the amplifier's interface document: it names every variable of the
/// table, with its unit.
#[test]
fn readme_names_every_variable_with_its_unit() {
    let readme = std::fs::read_to_string(golden("README.md")).unwrap_or_default();
    for v in valve_amplifier::variables::DESCRIPTION.variables {
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", v.name)));
        assert!(row.is_some(), "README.md has no row for `{}`", v.name);
        if let (Some(row), Some(unit)) = (row, v.unit) {
            assert!(row.contains(unit), "README.md: `{}` without {unit}", v.name);
        }
    }
}
