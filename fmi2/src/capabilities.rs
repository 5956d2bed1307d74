//! What this FMI 2.0 layer provides, declared once: the generator writes these attributes into
//! both interface elements of modelDescription.xml (`codegen`), and the functions of a
//! capability declared absent refuse with the attribute that says so (`instance::unsupported`).

use fmi_core::description::Flag;

pub const NEEDS_EXECUTION_TOOL: Flag = Flag::new("needsExecutionTool", "false");
pub const CAN_BE_INSTANTIATED_ONLY_ONCE_PER_PROCESS: Flag =
    Flag::new("canBeInstantiatedOnlyOncePerProcess", "false");
pub const CAN_NOT_USE_MEMORY_MANAGEMENT_FUNCTIONS: Flag =
    Flag::new("canNotUseMemoryManagementFunctions", "true");
pub const CAN_GET_AND_SET_FMU_STATE: Flag = Flag::new("canGetAndSetFMUstate", "true");
pub const CAN_SERIALIZE_FMU_STATE: Flag = Flag::new("canSerializeFMUstate", "true");
pub const PROVIDES_DIRECTIONAL_DERIVATIVE: Flag =
    Flag::new("providesDirectionalDerivative", "false");
pub const COMPLETED_INTEGRATOR_STEP_NOT_NEEDED: Flag =
    Flag::new("completedIntegratorStepNotNeeded", "true");
pub const CAN_HANDLE_VARIABLE_COMMUNICATION_STEP_SIZE: Flag =
    Flag::new("canHandleVariableCommunicationStepSize", "true");
pub const CAN_INTERPOLATE_INPUTS: Flag = Flag::new("canInterpolateInputs", "false");
pub const MAX_OUTPUT_DERIVATIVE_ORDER: Flag = Flag::new("maxOutputDerivativeOrder", "0");
/// The standard's own spelling.
pub const CAN_RUN_ASYNCHRONUOUSLY: Flag = Flag::new("canRunAsynchronuously", "false");

/// Both interface elements, after `modelIdentifier`.
pub const BEFORE: [Flag; 1] = [NEEDS_EXECUTION_TOOL];
/// Both interface elements, after what each adds.
pub const BOTH_INTERFACES: [Flag; 5] = [
    CAN_BE_INSTANTIATED_ONLY_ONCE_PER_PROCESS,
    CAN_NOT_USE_MEMORY_MANAGEMENT_FUNCTIONS,
    CAN_GET_AND_SET_FMU_STATE,
    CAN_SERIALIZE_FMU_STATE,
    PROVIDES_DIRECTIONAL_DERIVATIVE,
];
/// What `<ModelExchange>` adds.
pub const MODEL_EXCHANGE: [Flag; 1] = [COMPLETED_INTEGRATOR_STEP_NOT_NEEDED];
/// What `<CoSimulation>` adds.
pub const CO_SIMULATION: [Flag; 4] = [
    CAN_HANDLE_VARIABLE_COMMUNICATION_STEP_SIZE,
    CAN_INTERPOLATE_INPUTS,
    MAX_OUTPUT_DERIVATIVE_ORDER,
    CAN_RUN_ASYNCHRONUOUSLY,
];
