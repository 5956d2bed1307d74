//! What this FMI 3.0 layer provides, declared once: the generator writes these attributes into
//! the interface elements of modelDescription.xml (`codegen`), and the functions of a capability
//! declared absent refuse with the attributes that say so (`export_fmi3!`).

use fmi_core::description::Flag;

pub const NEEDS_EXECUTION_TOOL: Flag = Flag::new("needsExecutionTool", "false");
pub const CAN_BE_INSTANTIATED_ONLY_ONCE_PER_PROCESS: Flag =
    Flag::new("canBeInstantiatedOnlyOncePerProcess", "false");
pub const CAN_GET_AND_SET_FMU_STATE: Flag = Flag::new("canGetAndSetFMUState", "true");
pub const CAN_SERIALIZE_FMU_STATE: Flag = Flag::new("canSerializeFMUState", "true");
pub const PROVIDES_DIRECTIONAL_DERIVATIVES: Flag =
    Flag::new("providesDirectionalDerivatives", "false");
pub const PROVIDES_ADJOINT_DERIVATIVES: Flag = Flag::new("providesAdjointDerivatives", "false");
pub const PROVIDES_PER_ELEMENT_DEPENDENCIES: Flag =
    Flag::new("providesPerElementDependencies", "false");
pub const NEEDS_COMPLETED_INTEGRATOR_STEP: Flag =
    Flag::new("needsCompletedIntegratorStep", "false");
pub const PROVIDES_EVALUATE_DISCRETE_STATES: Flag =
    Flag::new("providesEvaluateDiscreteStates", "false");
pub const CAN_HANDLE_VARIABLE_COMMUNICATION_STEP_SIZE: Flag =
    Flag::new("canHandleVariableCommunicationStepSize", "true");
pub const MAX_OUTPUT_DERIVATIVE_ORDER: Flag = Flag::new("maxOutputDerivativeOrder", "0");
pub const PROVIDES_INTERMEDIATE_UPDATE: Flag = Flag::new("providesIntermediateUpdate", "false");
pub const MIGHT_RETURN_EARLY_FROM_DO_STEP: Flag = Flag::new("mightReturnEarlyFromDoStep", "false");
pub const CAN_RETURN_EARLY_AFTER_INTERMEDIATE_UPDATE: Flag =
    Flag::new("canReturnEarlyAfterIntermediateUpdate", "false");
pub const HAS_EVENT_MODE: Flag = Flag::new("hasEventMode", "false");

/// Every interface element, after `modelIdentifier`.
pub const EVERY_INTERFACE: [Flag; 7] = [
    NEEDS_EXECUTION_TOOL,
    CAN_BE_INSTANTIATED_ONLY_ONCE_PER_PROCESS,
    CAN_GET_AND_SET_FMU_STATE,
    CAN_SERIALIZE_FMU_STATE,
    PROVIDES_DIRECTIONAL_DERIVATIVES,
    PROVIDES_ADJOINT_DERIVATIVES,
    PROVIDES_PER_ELEMENT_DEPENDENCIES,
];
/// What `<ModelExchange>` adds.
pub const MODEL_EXCHANGE: [Flag; 2] = [
    NEEDS_COMPLETED_INTEGRATOR_STEP,
    PROVIDES_EVALUATE_DISCRETE_STATES,
];
/// What `<CoSimulation>` adds.
pub const CO_SIMULATION: [Flag; 7] = [
    CAN_HANDLE_VARIABLE_COMMUNICATION_STEP_SIZE,
    MAX_OUTPUT_DERIVATIVE_ORDER,
    PROVIDES_INTERMEDIATE_UPDATE,
    MIGHT_RETURN_EARLY_FROM_DO_STEP,
    CAN_RETURN_EARLY_AFTER_INTERMEDIATE_UPDATE,
    HAS_EVENT_MODE,
    PROVIDES_EVALUATE_DISCRETE_STATES,
];

/// Why the functions of the capabilities declared absent are refused, from the attributes.
pub mod refusals {
    use super::*;

    pub fn derivatives() -> String {
        format!("{PROVIDES_DIRECTIONAL_DERIVATIVES} and {PROVIDES_ADJOINT_DERIVATIVES}")
    }

    pub fn dependencies() -> String {
        format!(
            "the dependencies are those of ModelStructure ({PROVIDES_PER_ELEMENT_DEPENDENCIES})"
        )
    }

    pub fn event_mode() -> String {
        format!("{HAS_EVENT_MODE}: the FMU never enters Event Mode")
    }

    pub fn output_derivatives() -> String {
        MAX_OUTPUT_DERIVATIVE_ORDER.to_string()
    }
}
