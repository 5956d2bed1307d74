//! The FMI 3.0 modelDescription schema (fmi3ModelDescription.xsd and the files it includes, 3.0
//! to 3.0.2) as [`schema`](super::schema) rules.

use super::schema::{
    ANY_NUMBER, AT_LEAST_ONCE, Attribute, Content, Element, INT, LONG, NON_NEGATIVE, ONCE,
    OPTIONAL, Particle, Type, UINT, ULONG, optional, required,
};
use super::shared_schema::{
    self as shared, BOOL, DEPENDENCY_KIND, DOUBLE, TEXT, VARIABILITY, element, sequence,
};

/// Annotations?: what most FMI 3.0 elements may hold.
static ANNOTATED_ITEMS: [Particle; 1] = [Particle::Element(&ANNOTATIONS, OPTIONAL)];
const ANNOTATED: Content = Content::Elements(Particle::Sequence(&ANNOTATED_ITEMS, ONCE));

// ---- fmi3Annotation.xsd
static ANNOTATION: Element = element(
    "Annotation",
    &[&[required("type", TEXT)]],
    Content::Any {
        max: u32::MAX,
        mixed: true,
    },
);
pub static ANNOTATIONS: Element = element(
    "Annotations",
    &[],
    Content::Elements(Particle::Element(&ANNOTATION, AT_LEAST_ONCE)),
);

// ---- fmi3AttributeGroups.xsd
const REAL_BASE: &[Attribute] = &[
    optional("quantity", TEXT),
    optional("unit", TEXT),
    optional("displayUnit", TEXT),
    optional("relativeQuantity", BOOL),
    optional("unbounded", BOOL),
];
const FLOAT_RANGE: &[Attribute] = &[
    optional("min", DOUBLE),
    optional("max", DOUBLE),
    optional("nominal", DOUBLE),
];
const REAL_VARIABLE: &[Attribute] = &[optional("derivative", UINT), optional("reinit", BOOL)];
const INTEGER_BASE: &[Attribute] = &[optional("quantity", TEXT)];
const INT8: Type = Type::Integer(i8::MIN as i128, i8::MAX as i128);
const UINT8: Type = Type::Integer(0, u8::MAX as i128);
const INT16: Type = Type::Integer(i16::MIN as i128, i16::MAX as i128);
const UINT16: Type = Type::Integer(0, u16::MAX as i128);
const CLOCK: &[Attribute] = &[
    optional("canBeDeactivated", BOOL),
    optional("priority", UINT),
    required(
        "intervalVariability",
        Type::Enumeration(&[
            "constant",
            "fixed",
            "tunable",
            "changing",
            "countdown",
            "triggered",
        ]),
    ),
    optional("intervalDecimal", DOUBLE),
    optional("shiftDecimal", DOUBLE),
    optional("supportsFraction", BOOL),
    optional("resolution", ULONG),
    optional("intervalCounter", ULONG),
    optional("shiftCounter", ULONG),
];

// ---- fmi3Variable.xsd
const ABSTRACT_VARIABLE: &[Attribute] = &[
    required("name", TEXT),
    required("valueReference", UINT),
    optional("description", TEXT),
    optional(
        "causality",
        Type::Enumeration(&[
            "parameter",
            "calculatedParameter",
            "input",
            "output",
            "local",
            "independent",
            "structuralParameter",
        ]),
    ),
    optional("variability", VARIABILITY),
    optional("canHandleMultipleSetPerTimeInstant", BOOL),
    optional("clocks", Type::List(&UINT)),
];
const ARRAYABLE: &[Attribute] = &[
    optional("intermediateUpdate", BOOL),
    optional("previous", UINT),
];
const TYPED: &[Attribute] = &[optional("declaredType", TEXT)];
const INITIAL: &[Attribute] = &[optional("initial", shared::INITIAL)];

static DIMENSION: Element = element(
    "Dimension",
    &[&[optional("start", ULONG), optional("valueReference", UINT)]],
    Content::Empty,
);
static ALIAS: Element = element(
    "Alias",
    &[&[required("name", TEXT), optional("description", TEXT)]],
    Content::Empty,
);
static FLOAT_ALIAS: Element = element(
    "Alias",
    &[&[
        required("name", TEXT),
        optional("description", TEXT),
        optional("displayUnit", TEXT),
    ]],
    Content::Empty,
);
static STRING_START: Element = element("Start", &[&[optional("value", TEXT)]], Content::Empty);
static BINARY_START: Element = element(
    "Start",
    &[&[optional("value", Type::HexBinary)]],
    Content::Empty,
);

/// Annotations?, Dimension*, Alias*: the content of every arrayable variable but String/Binary.
static ARRAY_ITEMS: [Particle; 3] = [
    Particle::Element(&ANNOTATIONS, OPTIONAL),
    Particle::Element(&DIMENSION, ANY_NUMBER),
    Particle::Element(&ALIAS, ANY_NUMBER),
];
const ARRAY_CONTENT: Content = Content::Elements(Particle::Sequence(&ARRAY_ITEMS, ONCE));
static FLOAT_ITEMS: [Particle; 3] = [
    Particle::Element(&ANNOTATIONS, OPTIONAL),
    Particle::Element(&DIMENSION, ANY_NUMBER),
    Particle::Element(&FLOAT_ALIAS, ANY_NUMBER),
];
const FLOAT_CONTENT: Content = Content::Elements(Particle::Sequence(&FLOAT_ITEMS, ONCE));

macro_rules! float_variable {
    ($id:ident, $name:literal) => {
        static $id: Element = element(
            $name,
            &[
                ABSTRACT_VARIABLE,
                ARRAYABLE,
                TYPED,
                INITIAL,
                REAL_BASE,
                FLOAT_RANGE,
                &[optional("start", Type::List(&DOUBLE))],
                REAL_VARIABLE,
            ],
            FLOAT_CONTENT,
        );
    };
}
float_variable!(FLOAT32, "Float32");
float_variable!(FLOAT64, "Float64");

macro_rules! integer_variable {
    ($id:ident, $name:literal, $ty:expr) => {
        static $id: Element = element(
            $name,
            &[
                ABSTRACT_VARIABLE,
                ARRAYABLE,
                TYPED,
                INITIAL,
                INTEGER_BASE,
                &[
                    optional("min", $ty),
                    optional("max", $ty),
                    optional("start", Type::List(&$ty)),
                ],
            ],
            ARRAY_CONTENT,
        );
    };
}
integer_variable!(INT8_VARIABLE, "Int8", INT8);
integer_variable!(UINT8_VARIABLE, "UInt8", UINT8);
integer_variable!(INT16_VARIABLE, "Int16", INT16);
integer_variable!(UINT16_VARIABLE, "UInt16", UINT16);
integer_variable!(INT32_VARIABLE, "Int32", INT);
integer_variable!(UINT32_VARIABLE, "UInt32", UINT);
integer_variable!(INT64_VARIABLE, "Int64", LONG);
integer_variable!(UINT64_VARIABLE, "UInt64", ULONG);

static BOOLEAN: Element = element(
    "Boolean",
    &[
        ABSTRACT_VARIABLE,
        ARRAYABLE,
        TYPED,
        INITIAL,
        &[optional("start", Type::List(&BOOL))],
    ],
    ARRAY_CONTENT,
);
static STRING: Element = element(
    "String",
    &[ABSTRACT_VARIABLE, ARRAYABLE, TYPED, INITIAL],
    sequence(&[
        Particle::Element(&ANNOTATIONS, OPTIONAL),
        Particle::Element(&DIMENSION, ANY_NUMBER),
        Particle::Element(&STRING_START, ANY_NUMBER),
        Particle::Element(&ALIAS, ANY_NUMBER),
    ]),
);
static BINARY: Element = element(
    "Binary",
    &[
        ABSTRACT_VARIABLE,
        ARRAYABLE,
        TYPED,
        INITIAL,
        &[
            optional("mimeType", TEXT),
            optional("maxSize", NON_NEGATIVE),
        ],
    ],
    sequence(&[
        Particle::Element(&ANNOTATIONS, OPTIONAL),
        Particle::Element(&DIMENSION, ANY_NUMBER),
        Particle::Element(&BINARY_START, ANY_NUMBER),
        Particle::Element(&ALIAS, ANY_NUMBER),
    ]),
);
static ENUMERATION: Element = element(
    "Enumeration",
    &[
        ABSTRACT_VARIABLE,
        ARRAYABLE,
        &[required("declaredType", TEXT)],
        INITIAL,
        INTEGER_BASE,
        &[
            optional("min", LONG),
            optional("max", LONG),
            optional("start", Type::List(&LONG)),
        ],
    ],
    ARRAY_CONTENT,
);
static CLOCK_VARIABLE: Element = element(
    "Clock",
    &[ABSTRACT_VARIABLE, TYPED, CLOCK],
    sequence(&[
        Particle::Element(&ANNOTATIONS, OPTIONAL),
        Particle::Element(&ALIAS, ANY_NUMBER),
    ]),
);

// ---- fmi3Type.xsd
const TYPE_BASE: &[Attribute] = &[required("name", TEXT), optional("description", TEXT)];

macro_rules! type_definition {
    ($id:ident, $name:literal, $($group:expr),*) => {
        static $id: Element = element($name, &[TYPE_BASE, $($group),*], ANNOTATED);
    };
}
type_definition!(FLOAT32_TYPE, "Float32Type", REAL_BASE, FLOAT_RANGE);
type_definition!(FLOAT64_TYPE, "Float64Type", REAL_BASE, FLOAT_RANGE);
macro_rules! integer_type {
    ($id:ident, $name:literal, $ty:expr) => {
        type_definition!(
            $id,
            $name,
            INTEGER_BASE,
            &[optional("min", $ty), optional("max", $ty)]
        );
    };
}
integer_type!(INT8_TYPE, "Int8Type", INT8);
integer_type!(UINT8_TYPE, "UInt8Type", UINT8);
integer_type!(INT16_TYPE, "Int16Type", INT16);
integer_type!(UINT16_TYPE, "UInt16Type", UINT16);
integer_type!(INT32_TYPE, "Int32Type", INT);
integer_type!(UINT32_TYPE, "UInt32Type", UINT);
integer_type!(INT64_TYPE, "Int64Type", LONG);
integer_type!(UINT64_TYPE, "UInt64Type", ULONG);
type_definition!(BOOLEAN_TYPE, "BooleanType",);
type_definition!(STRING_TYPE, "StringType",);
type_definition!(
    BINARY_TYPE,
    "BinaryType",
    &[
        optional("mimeType", TEXT),
        optional("maxSize", NON_NEGATIVE)
    ]
);
type_definition!(CLOCK_TYPE, "ClockType", CLOCK);
static ITEM: Element = element(
    "Item",
    &[&[
        required("name", TEXT),
        required("value", LONG),
        optional("description", TEXT),
    ]],
    ANNOTATED,
);
static ENUMERATION_TYPE: Element = element(
    "EnumerationType",
    &[
        TYPE_BASE,
        INTEGER_BASE,
        &[optional("min", LONG), optional("max", LONG)],
    ],
    sequence(&[
        Particle::Element(&ANNOTATIONS, OPTIONAL),
        Particle::Element(&ITEM, AT_LEAST_ONCE),
    ]),
);

// ---- fmi3Unit.xsd
static BASE_UNIT: Element = element("BaseUnit", &[shared::BASE_UNIT], Content::Empty);
static DISPLAY_UNIT: Element = element(
    "DisplayUnit",
    &[&[
        required("name", TEXT),
        optional("factor", DOUBLE),
        optional("offset", DOUBLE),
        optional("inverse", BOOL),
    ]],
    ANNOTATED,
);
static UNIT: Element = element(
    "Unit",
    &[&[required("name", TEXT)]],
    sequence(&[
        Particle::Element(&BASE_UNIT, OPTIONAL),
        Particle::Element(&DISPLAY_UNIT, ANY_NUMBER),
        Particle::Element(&ANNOTATIONS, OPTIONAL),
    ]),
);

// ---- fmi3VariableDependency.xsd
const UNKNOWN: &[Attribute] = &[
    required("valueReference", UINT),
    optional("dependencies", Type::List(&UINT)),
    optional("dependenciesKind", Type::List(&DEPENDENCY_KIND)),
];
static OUTPUT: Element = element("Output", &[UNKNOWN], ANNOTATED);
static CONTINUOUS_STATE_DERIVATIVE: Element =
    element("ContinuousStateDerivative", &[UNKNOWN], ANNOTATED);
static CLOCKED_STATE: Element = element("ClockedState", &[UNKNOWN], ANNOTATED);
static INITIAL_UNKNOWN: Element = element("InitialUnknown", &[UNKNOWN], ANNOTATED);
static EVENT_INDICATOR: Element = element("EventIndicator", &[UNKNOWN], ANNOTATED);

// ---- fmi3InterfaceType.xsd: every interface takes attributes beyond its list.
const INTERFACE: &[Attribute] = &[
    required("modelIdentifier", TEXT),
    optional("needsExecutionTool", BOOL),
    optional("canBeInstantiatedOnlyOncePerProcess", BOOL),
    optional("canGetAndSetFMUState", BOOL),
    optional("canSerializeFMUState", BOOL),
    optional("providesDirectionalDerivatives", BOOL),
    optional("providesAdjointDerivatives", BOOL),
    optional("providesPerElementDependencies", BOOL),
];
pub static MODEL_EXCHANGE: Element = Element {
    name: "ModelExchange",
    attributes: &[
        INTERFACE,
        &[
            optional("needsCompletedIntegratorStep", BOOL),
            optional("providesEvaluateDiscreteStates", BOOL),
        ],
    ],
    any_attribute: true,
    content: ANNOTATED,
};
pub static CO_SIMULATION: Element = Element {
    name: "CoSimulation",
    attributes: &[
        INTERFACE,
        &[
            optional("canHandleVariableCommunicationStepSize", BOOL),
            optional("fixedInternalStepSize", DOUBLE),
            optional("maxOutputDerivativeOrder", UINT),
            optional("recommendedIntermediateInputSmoothness", INT),
            optional("providesIntermediateUpdate", BOOL),
            optional("mightReturnEarlyFromDoStep", BOOL),
            optional("canReturnEarlyAfterIntermediateUpdate", BOOL),
            optional("hasEventMode", BOOL),
            optional("providesEvaluateDiscreteStates", BOOL),
        ],
    ],
    any_attribute: true,
    content: ANNOTATED,
};
pub static SCHEDULED_EXECUTION: Element = Element {
    name: "ScheduledExecution",
    attributes: &[INTERFACE],
    any_attribute: true,
    content: ANNOTATED,
};

// ---- fmi3ModelDescription.xsd
static UNIT_DEFINITIONS: Element = element(
    "UnitDefinitions",
    &[],
    Content::Elements(Particle::Element(&UNIT, AT_LEAST_ONCE)),
);
static TYPE_DEFINITIONS: Element = element(
    "TypeDefinitions",
    &[],
    Content::Elements(Particle::Choice(
        &[
            Particle::Element(&FLOAT32_TYPE, ONCE),
            Particle::Element(&FLOAT64_TYPE, ONCE),
            Particle::Element(&INT8_TYPE, ONCE),
            Particle::Element(&UINT8_TYPE, ONCE),
            Particle::Element(&INT16_TYPE, ONCE),
            Particle::Element(&UINT16_TYPE, ONCE),
            Particle::Element(&INT32_TYPE, ONCE),
            Particle::Element(&UINT32_TYPE, ONCE),
            Particle::Element(&INT64_TYPE, ONCE),
            Particle::Element(&UINT64_TYPE, ONCE),
            Particle::Element(&BOOLEAN_TYPE, ONCE),
            Particle::Element(&STRING_TYPE, ONCE),
            Particle::Element(&BINARY_TYPE, ONCE),
            Particle::Element(&ENUMERATION_TYPE, ONCE),
            Particle::Element(&CLOCK_TYPE, ONCE),
        ],
        AT_LEAST_ONCE,
    )),
);
static CATEGORY: Element = element(
    "Category",
    &[&[required("name", TEXT), optional("description", TEXT)]],
    ANNOTATED,
);
static LOG_CATEGORIES: Element = element(
    "LogCategories",
    &[],
    Content::Elements(Particle::Element(&CATEGORY, AT_LEAST_ONCE)),
);
static DEFAULT_EXPERIMENT: Element = element(
    "DefaultExperiment",
    &[shared::DEFAULT_EXPERIMENT],
    ANNOTATED,
);
static MODEL_VARIABLES: Element = element(
    "ModelVariables",
    &[],
    Content::Elements(Particle::Choice(
        &[
            Particle::Element(&FLOAT32, ONCE),
            Particle::Element(&FLOAT64, ONCE),
            Particle::Element(&INT8_VARIABLE, ONCE),
            Particle::Element(&UINT8_VARIABLE, ONCE),
            Particle::Element(&INT16_VARIABLE, ONCE),
            Particle::Element(&UINT16_VARIABLE, ONCE),
            Particle::Element(&INT32_VARIABLE, ONCE),
            Particle::Element(&UINT32_VARIABLE, ONCE),
            Particle::Element(&INT64_VARIABLE, ONCE),
            Particle::Element(&UINT64_VARIABLE, ONCE),
            Particle::Element(&BOOLEAN, ONCE),
            Particle::Element(&STRING, ONCE),
            Particle::Element(&BINARY, ONCE),
            Particle::Element(&ENUMERATION, ONCE),
            Particle::Element(&CLOCK_VARIABLE, ONCE),
        ],
        AT_LEAST_ONCE,
    )),
);
static MODEL_STRUCTURE: Element = element(
    "ModelStructure",
    &[],
    sequence(&[
        Particle::Element(&OUTPUT, ANY_NUMBER),
        Particle::Element(&CONTINUOUS_STATE_DERIVATIVE, ANY_NUMBER),
        Particle::Element(&CLOCKED_STATE, ANY_NUMBER),
        Particle::Element(&INITIAL_UNKNOWN, ANY_NUMBER),
        Particle::Element(&EVENT_INDICATOR, ANY_NUMBER),
    ]),
);

pub static FMI_MODEL_DESCRIPTION: Element = element(
    "fmiModelDescription",
    &[
        &[
            required("fmiVersion", Type::Fmi3Version),
            required("instantiationToken", TEXT),
        ],
        shared::DOCUMENT,
    ],
    sequence(&[
        Particle::Element(&MODEL_EXCHANGE, OPTIONAL),
        Particle::Element(&CO_SIMULATION, OPTIONAL),
        Particle::Element(&SCHEDULED_EXECUTION, OPTIONAL),
        Particle::Element(&UNIT_DEFINITIONS, OPTIONAL),
        Particle::Element(&TYPE_DEFINITIONS, OPTIONAL),
        Particle::Element(&LOG_CATEGORIES, OPTIONAL),
        Particle::Element(&DEFAULT_EXPERIMENT, OPTIONAL),
        Particle::Element(&MODEL_VARIABLES, ONCE),
        Particle::Element(&MODEL_STRUCTURE, ONCE),
        Particle::Element(&ANNOTATIONS, OPTIONAL),
    ]),
);
