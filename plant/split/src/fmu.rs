//! What either half of the split plant (plant/valve, plant/cylinder) declares around its model:
//! the code its build script generated (`build`) and its FMI 2.0 and FMI 3.0 exports. The
//! macros expand in the half's crate, with its `fmi2`, `fmi3` and `fmi_core`.

/// In the half's crate root: `generated` (its value struct, FMI 2.0 identity and XML), their
/// re-exports, `fmi3_description`, and the FMI 2.0 and FMI 3.0 Co-Simulation exports of `$model`.
#[macro_export]
macro_rules! split_plant_fmu {
    ($model:ty) => {
        mod generated {
            include!(concat!(env!("OUT_DIR"), "/values.rs"));
            include!(concat!(env!("OUT_DIR"), "/fmi2.rs"));
        }
        pub use generated::{GUID, MODEL_DESCRIPTION_XML, Values, vr};

        fmi2::export_fmi2!($model);

        /// The FMI 3.0 description generated from the same table.
        pub mod fmi3_description {
            include!(concat!(env!("OUT_DIR"), "/fmi3.rs"));
        }
        fmi3::export_fmi3!($model, fmi3_description::INSTANTIATION_TOKEN);
    };
}

/// Inside `impl Model for $model`: the items both halves have alike. Their values are the
/// generated `Values`, their parameters are checked by the plant's own relations, and any change
/// of the start values or the end of initialization re-runs the half's `initialize`.
#[macro_export]
macro_rules! split_plant_model_items {
    () => {
        type Values = Values;
        const DESCRIPTION: &'static fmi_core::ModelDescription = &variables::DESCRIPTION;
        const GUID: &'static str = GUID;

        fn values(&self) -> &Values {
            &self.values
        }

        fn values_mut(&mut self) -> &mut Values {
            &mut self.values
        }

        fn check_relations(&self) -> Result<(), ModelError> {
            plant::params::check(&plant::values_of(&self.values))
        }

        fn update_initial_values(&mut self, _start_time: f64) {
            self.initialize();
        }

        fn exit_initialization(
            &mut self,
            _start_time: f64,
            _log: &mut dyn Log,
        ) -> Result<(), ModelError> {
            self.initialize();
            Ok(())
        }
    };
}
