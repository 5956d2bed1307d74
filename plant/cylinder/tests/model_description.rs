//! The reviewed copies of the generated modelDescription.xml (FMI 2.0 and FMI 3.0) must be
//! current, and the GUID / instantiation token must be the hash of each. When the variable
//! table changes this test fails; refresh the copies with
//! `UPDATE_GOLDEN=1 cargo test -p hydraulic_servo_cylinder --test model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).

devtools::reviewed_descriptions_are_current!(hydraulic_servo_cylinder);
