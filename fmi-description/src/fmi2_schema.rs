//! The FMI 2.0 modelDescription schema (fmi2ModelDescription.xsd and the files it includes, the
//! same for every 2.0.x release) as [`schema`](super::schema) rules.

use super::schema::{
    ANY_NUMBER, AT_LEAST_ONCE, Attribute, Content, Element, INT, ONCE, OPTIONAL, Occurs, Particle,
    Type, UINT, optional, required,
};
use super::shared_schema::{
    self as shared, BOOL, DEPENDENCY_KIND, DOUBLE, INITIAL, TEXT, VARIABILITY, element, sequence,
};

const fn repeated(e: &'static Element) -> Content {
    Content::Elements(Particle::Element(e, AT_LEAST_ONCE))
}

// ---- fmi2Annotation.xsd: a Tool holds at most one element of any content.
static TOOL: Element = element(
    "Tool",
    &[&[required("name", TEXT)]],
    Content::Any {
        max: 1,
        mixed: false,
    },
);
pub static VENDOR_ANNOTATIONS: Element = element("VendorAnnotations", &[], repeated(&TOOL));
pub static ANNOTATIONS: Element = element("Annotations", &[], repeated(&TOOL));

// ---- fmi2AttributeGroups.xsd
const REAL_ATTRIBUTES: &[Attribute] = &[
    optional("quantity", TEXT),
    optional("unit", TEXT),
    optional("displayUnit", TEXT),
    optional("relativeQuantity", BOOL),
    optional("min", DOUBLE),
    optional("max", DOUBLE),
    optional("nominal", DOUBLE),
    optional("unbounded", BOOL),
];
const INTEGER_ATTRIBUTES: &[Attribute] = &[
    optional("quantity", TEXT),
    optional("min", INT),
    optional("max", INT),
];

// ---- fmi2ScalarVariable.xsd
static REAL: Element = element(
    "Real",
    &[
        &[optional("declaredType", TEXT)],
        REAL_ATTRIBUTES,
        &[
            optional("start", DOUBLE),
            optional("derivative", UINT),
            optional("reinit", BOOL),
        ],
    ],
    Content::Empty,
);
static INTEGER: Element = element(
    "Integer",
    &[
        &[optional("declaredType", TEXT)],
        INTEGER_ATTRIBUTES,
        &[optional("start", INT)],
    ],
    Content::Empty,
);
static BOOLEAN: Element = element(
    "Boolean",
    &[&[optional("declaredType", TEXT), optional("start", BOOL)]],
    Content::Empty,
);
static STRING: Element = element(
    "String",
    &[&[optional("declaredType", TEXT), optional("start", TEXT)]],
    Content::Empty,
);
static ENUMERATION: Element = element(
    "Enumeration",
    &[&[
        required("declaredType", TEXT),
        optional("quantity", TEXT),
        optional("min", INT),
        optional("max", INT),
        optional("start", INT),
    ]],
    Content::Empty,
);
const CAUSALITY: Type = Type::Enumeration(&[
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
    "independent",
]);
static SCALAR_VARIABLE: Element = element(
    "ScalarVariable",
    &[&[
        required("name", TEXT),
        required("valueReference", UINT),
        optional("description", TEXT),
        optional("causality", CAUSALITY),
        optional("variability", VARIABILITY),
        optional("initial", INITIAL),
        optional("canHandleMultipleSetPerTimeInstant", BOOL),
    ]],
    sequence(&[
        Particle::Choice(
            &[
                Particle::Element(&REAL, ONCE),
                Particle::Element(&INTEGER, ONCE),
                Particle::Element(&BOOLEAN, ONCE),
                Particle::Element(&STRING, ONCE),
                Particle::Element(&ENUMERATION, ONCE),
            ],
            ONCE,
        ),
        Particle::Element(&ANNOTATIONS, OPTIONAL),
    ]),
);

// ---- fmi2Type.xsd
static TYPE_REAL: Element = element("Real", &[REAL_ATTRIBUTES], Content::Empty);
static TYPE_INTEGER: Element = element("Integer", &[INTEGER_ATTRIBUTES], Content::Empty);
static TYPE_BOOLEAN: Element = element("Boolean", &[], Content::Empty);
static TYPE_STRING: Element = element("String", &[], Content::Empty);
static ITEM: Element = element(
    "Item",
    &[&[
        required("name", TEXT),
        required("value", INT),
        optional("description", TEXT),
    ]],
    Content::Empty,
);
static TYPE_ENUMERATION: Element = element(
    "Enumeration",
    &[&[optional("quantity", TEXT)]],
    repeated(&ITEM),
);
static SIMPLE_TYPE: Element = element(
    "SimpleType",
    &[&[required("name", TEXT), optional("description", TEXT)]],
    Content::Elements(Particle::Choice(
        &[
            Particle::Element(&TYPE_REAL, ONCE),
            Particle::Element(&TYPE_INTEGER, ONCE),
            Particle::Element(&TYPE_BOOLEAN, ONCE),
            Particle::Element(&TYPE_STRING, ONCE),
            Particle::Element(&TYPE_ENUMERATION, ONCE),
        ],
        ONCE,
    )),
);

// ---- fmi2Unit.xsd
static BASE_UNIT: Element = element("BaseUnit", &[shared::BASE_UNIT], Content::Empty);
static DISPLAY_UNIT: Element = element(
    "DisplayUnit",
    &[&[
        required("name", TEXT),
        optional("factor", DOUBLE),
        optional("offset", DOUBLE),
    ]],
    Content::Empty,
);
static UNIT: Element = element(
    "Unit",
    &[&[required("name", TEXT)]],
    sequence(&[
        Particle::Element(&BASE_UNIT, OPTIONAL),
        Particle::Element(&DISPLAY_UNIT, ANY_NUMBER),
    ]),
);

// ---- fmi2VariableDependency.xsd
static UNKNOWN: Element = element(
    "Unknown",
    &[&[
        required("index", UINT),
        optional("dependencies", Type::List(&UINT)),
        optional("dependenciesKind", Type::List(&DEPENDENCY_KIND)),
    ]],
    Content::Empty,
);
static OUTPUTS: Element = element("Outputs", &[], repeated(&UNKNOWN));
static DERIVATIVES: Element = element("Derivatives", &[], repeated(&UNKNOWN));
static INITIAL_UNKNOWNS: Element = element("InitialUnknowns", &[], repeated(&UNKNOWN));

// ---- fmi2ModelDescription.xsd
static FILE: Element = element("File", &[&[required("name", TEXT)]], Content::Empty);
static SOURCE_FILES: Element = element("SourceFiles", &[], repeated(&FILE));
const INTERFACE_ATTRIBUTES: &[Attribute] = &[
    required("modelIdentifier", TEXT),
    optional("needsExecutionTool", BOOL),
    optional("canBeInstantiatedOnlyOncePerProcess", BOOL),
    optional("canNotUseMemoryManagementFunctions", BOOL),
    optional("canGetAndSetFMUstate", BOOL),
    optional("canSerializeFMUstate", BOOL),
    optional("providesDirectionalDerivative", BOOL),
];
pub static MODEL_EXCHANGE: Element = element(
    "ModelExchange",
    &[
        INTERFACE_ATTRIBUTES,
        &[optional("completedIntegratorStepNotNeeded", BOOL)],
    ],
    sequence(&[Particle::Element(&SOURCE_FILES, OPTIONAL)]),
);
pub static CO_SIMULATION: Element = element(
    "CoSimulation",
    &[
        INTERFACE_ATTRIBUTES,
        &[
            optional("canHandleVariableCommunicationStepSize", BOOL),
            optional("canInterpolateInputs", BOOL),
            optional("maxOutputDerivativeOrder", UINT),
            optional("canRunAsynchronuously", BOOL),
        ],
    ],
    sequence(&[Particle::Element(&SOURCE_FILES, OPTIONAL)]),
);
pub static UNIT_DEFINITIONS: Element = element("UnitDefinitions", &[], repeated(&UNIT));
pub static TYPE_DEFINITIONS: Element = element("TypeDefinitions", &[], repeated(&SIMPLE_TYPE));
static CATEGORY: Element = element(
    "Category",
    &[&[required("name", TEXT), optional("description", TEXT)]],
    Content::Empty,
);
pub static LOG_CATEGORIES: Element = element("LogCategories", &[], repeated(&CATEGORY));
pub static DEFAULT_EXPERIMENT: Element = element(
    "DefaultExperiment",
    &[shared::DEFAULT_EXPERIMENT],
    Content::Empty,
);
static MODEL_VARIABLES: Element = element("ModelVariables", &[], repeated(&SCALAR_VARIABLE));
static MODEL_STRUCTURE: Element = element(
    "ModelStructure",
    &[],
    sequence(&[
        Particle::Element(&OUTPUTS, OPTIONAL),
        Particle::Element(&DERIVATIVES, OPTIONAL),
        Particle::Element(&INITIAL_UNKNOWNS, OPTIONAL),
    ]),
);

pub static FMI_MODEL_DESCRIPTION: Element = element(
    "fmiModelDescription",
    &[
        &[
            required("fmiVersion", Type::Fixed("2.0")),
            required("guid", TEXT),
            optional("numberOfEventIndicators", UINT),
        ],
        shared::DOCUMENT,
    ],
    sequence(&[
        // The XSD's <xs:sequence maxOccurs="2"> of the two optional interfaces.
        Particle::Sequence(
            &[
                Particle::Element(&MODEL_EXCHANGE, OPTIONAL),
                Particle::Element(&CO_SIMULATION, OPTIONAL),
            ],
            Occurs { min: 1, max: 2 },
        ),
        Particle::Element(&UNIT_DEFINITIONS, OPTIONAL),
        Particle::Element(&TYPE_DEFINITIONS, OPTIONAL),
        Particle::Element(&LOG_CATEGORIES, OPTIONAL),
        Particle::Element(&DEFAULT_EXPERIMENT, OPTIONAL),
        Particle::Element(&VENDOR_ANNOTATIONS, OPTIONAL),
        Particle::Element(&MODEL_VARIABLES, ONCE),
        Particle::Element(&MODEL_STRUCTURE, ONCE),
    ]),
);
