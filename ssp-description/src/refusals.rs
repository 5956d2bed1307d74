//! What this reader refuses and skips, one table: an SSD element that would change what a
//! master computes and that the reader does not implement is refused with a message naming
//! the element, where it is, and what to do instead.

use crate::Result;
use crate::xml::Node;

/// Children that change nothing a master computes.
const SKIPPED: &[&str] = &[
    "Annotations",
    "ElementGeometry",
    "SystemGeometry",
    "GraphicalElements",
    "ConnectorGeometry",
    "ConnectionGeometry",
    "MetaData",
];

/// An attribute, and whether a value of it is refused.
type RefusedValue = (&'static str, fn(&str) -> bool);

/// One thing this reader refuses: an element (only when its attribute has a refused value, if
/// the row names one), what is not supported about it, and what to do instead.
struct Refused {
    element: &'static str,
    attribute: Option<RefusedValue>,
    what: &'static str,
    instead: &'static str,
}

impl Refused {
    const fn element(element: &'static str, what: &'static str, instead: &'static str) -> Self {
        Refused {
            element,
            attribute: None,
            what,
            instead,
        }
    }

    const fn value(
        element: &'static str,
        attribute: RefusedValue,
        what: &'static str,
        instead: &'static str,
    ) -> Self {
        Refused {
            element,
            attribute: Some(attribute),
            what,
            instead,
        }
    }
}

pub const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
pub const SSD_TYPE: &str = "application/x-ssp-definition";
pub const SSP_TYPE: &str = "application/x-ssp-package";
const SIGNAL_DICTIONARIES: &str = "signal dictionaries are not supported";
const LINEAR_ONLY: &str = "only LinearTransformation is supported on a connection";
const CONVERT_IN_A_COMPONENT: &str = "convert the values in a component";

/// Everything the reader refuses, one row each; an element no row names and no reader takes
/// is refused as unknown.
#[rustfmt::skip]
const REFUSED: &[Refused] = &[
    Refused::element("SignalDictionaries", SIGNAL_DICTIONARIES, "connect the signals directly"),
    Refused::element("SignalDictionaryReference", SIGNAL_DICTIONARIES, "connect the signals directly"),
    Refused::element("ParameterMapping", "parameter mappings are not supported", "give the parameters their connectors' names"),
    Refused::element("BooleanMappingTransformation", LINEAR_ONLY, CONVERT_IN_A_COMPONENT),
    Refused::element("IntegerMappingTransformation", LINEAR_ONLY, CONVERT_IN_A_COMPONENT),
    Refused::element("EnumerationMappingTransformation", LINEAR_ONLY, CONVERT_IN_A_COMPONENT),
    Refused::element("BaseUnit", "a unit needs exactly one <ssc:BaseUnit>", "put it inside its <ssc:Unit>"),
    Refused::value("Component", ("type", |t| ![FMU_TYPE, SSD_TYPE, SSP_TYPE].contains(&t)), "not a component type of SSP 1.0", "a component is an FMU (application/x-fmu-sharedlibrary), an .ssd (application/x-ssp-definition) or an .ssp (application/x-ssp-package)"),
    Refused::value("ParameterBinding", ("sourceBase", |b| b == "component"), "a parameter source inside the component's FMU is not supported", "extract the .ssv and bind it from the SSD"),
    Refused::value("ParameterBinding", ("source", |s| s.starts_with('#')), "a reference into the document is not supported", "give the .ssv file or the values inline"),
];

/// The row of [`REFUSED`] that refuses `node` in `inside`, as a message: the element with its
/// name and the refused attribute, where it is, what is not supported and what to do.
fn refusal(node: &Node, inside: &str) -> Option<String> {
    REFUSED.iter().find_map(|row| {
        if row.element != node.name {
            return None;
        }
        let mut shown = String::new();
        if let Some(name) = node.attr("name") {
            shown += &format!(" name=\"{name}\"");
        }
        if let Some((key, refused)) = row.attribute {
            let value = node.attr(key).filter(|v| refused(v))?;
            shown += &format!(" {key}=\"{value}\"");
        }
        Some(format!(
            "<{}{shown}> in {inside}: {}; {}",
            node.name, row.what, row.instead
        ))
    })
}

/// Refuses `node` if a row of [`REFUSED`] names it (an element this reader reads otherwise).
pub(crate) fn check(node: &Node, inside: &str) -> Result {
    refusal(node, inside).map_or(Ok(()), |e| Err(e.into()))
}

/// A child no reader takes: skipped if it changes nothing, else refused.
pub(crate) fn skip_or_refuse(node: &Node, inside: &str) -> Result {
    if SKIPPED.contains(&node.name.as_str()) {
        return Ok(());
    }
    Err(refusal(node, inside)
        .unwrap_or_else(|| {
            format!(
                "<{}> in {inside}: not an element this reader knows; remove it or ask for it to be supported",
                node.name
            )
        })
        .into())
}
