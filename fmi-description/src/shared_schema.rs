//! The pieces of the FMI 2.0 and 3.0 schemas that are the same in both: the unit's base-unit
//! exponents, the default experiment, the dependency kinds, and the helpers the tables use.

use super::schema::{Attribute, Content, Element, INT, ONCE, Particle, Type, optional, required};

pub const BOOL: Type = Type::Boolean;
pub const TEXT: Type = Type::Text;
pub const DOUBLE: Type = Type::Double;

/// An element rule that takes no attributes beyond its list.
pub const fn element(
    name: &'static str,
    attributes: &'static [&'static [Attribute]],
    content: Content,
) -> Element {
    Element {
        name,
        attributes,
        any_attribute: false,
        content,
    }
}

/// The items, in order, once.
pub const fn sequence(items: &'static [Particle]) -> Content {
    Content::Elements(Particle::Sequence(items, ONCE))
}

/// `<BaseUnit>`: the SI exponents, `rad`, factor and offset (fmi2Unit.xsd, fmi3Unit.xsd).
pub const BASE_UNIT: &[Attribute] = &[
    optional("kg", INT),
    optional("m", INT),
    optional("s", INT),
    optional("A", INT),
    optional("K", INT),
    optional("mol", INT),
    optional("cd", INT),
    optional("rad", INT),
    optional("factor", DOUBLE),
    optional("offset", DOUBLE),
];

/// `<DefaultExperiment>`.
pub const DEFAULT_EXPERIMENT: &[Attribute] = &[
    optional("startTime", DOUBLE),
    optional("stopTime", DOUBLE),
    optional("tolerance", DOUBLE),
    optional("stepSize", DOUBLE),
];

/// The words of `dependenciesKind`.
pub const DEPENDENCY_KIND: Type =
    Type::Enumeration(&["dependent", "constant", "fixed", "tunable", "discrete"]);

/// `variability` and `initial` of a variable.
pub const VARIABILITY: Type =
    Type::Enumeration(&["constant", "fixed", "tunable", "discrete", "continuous"]);
pub const INITIAL: Type = Type::Enumeration(&["exact", "approx", "calculated"]);

/// What `<fmiModelDescription>` says of the model in both standards.
pub const DOCUMENT: &[Attribute] = &[
    required("modelName", TEXT),
    optional("description", TEXT),
    optional("author", TEXT),
    optional("version", TEXT),
    optional("copyright", TEXT),
    optional("license", TEXT),
    optional("generationTool", TEXT),
    optional("generationDateAndTime", Type::DateTime),
    optional(
        "variableNamingConvention",
        Type::Enumeration(&["flat", "structured"]),
    ),
];
