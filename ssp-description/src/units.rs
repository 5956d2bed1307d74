//! Units (`ssc:Unit`, SSP 1.0 and FMI's own definition): a dimension in the SI base units and
//! an affine map to the coherent SI unit, and the conversions between them.

use crate::Result;
use crate::refusals::skip_or_refuse;
use crate::xml::Node;
use std::collections::HashMap;

/// A unit of `ssd:Units`: SI value = factor · value + offset, of the dimension `exponents`
/// (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// The `ssc:Unit`s of a `Units` element, by name.
pub(crate) fn read_units(node: &Node) -> Result<HashMap<String, Unit>> {
    let mut units = HashMap::new();
    for u in &node.children {
        if u.name != "Unit" {
            skip_or_refuse(u, "<Units>")?;
            continue;
        }
        let name = u.need("name")?;
        let inside = format!("<Unit name=\"{name}\">");
        let mut base = u.children.iter().filter(|b| b.name == "BaseUnit");
        let (Some(b), None) = (base.next(), base.next()) else {
            return Err(format!("{inside}: a unit needs exactly one <BaseUnit>").into());
        };
        let mut exponents = [0; 8];
        for (e, key) in exponents.iter_mut().zip(BASE_UNITS) {
            if let Some(text) = b.attr(key) {
                *e = text.trim().parse().map_err(|_| {
                    format!("{inside}: <BaseUnit {key}=\"{text}\"> is not a whole number")
                })?;
            }
        }
        let factor = b.number("factor", 1.0)?;
        if factor == 0.0 {
            return Err(format!("{inside}: a factor of 0").into());
        }
        let offset = b.number("offset", 0.0)?;
        units.insert(
            name.to_string(),
            Unit {
                exponents,
                factor,
                offset,
            },
        );
    }
    Ok(units)
}

/// The conversion `to = factor · from + offset` between two units, or `None` when they
/// measure different quantities.
pub fn between(from: &Unit, to: &Unit) -> Option<(f64, f64)> {
    (from.exponents == to.exponents).then(|| {
        (
            from.factor / to.factor,
            (from.offset - to.offset) / to.factor,
        )
    })
}

/// The conversion `to = factor · from + offset` from unit `from` to unit `to`.
pub fn conversion(units: &HashMap<String, Unit>, from: &str, to: &str) -> Result<(f64, f64)> {
    let get = |name: &str| {
        units.get(name).ok_or_else(|| {
            format!("the unit `{name}` is not defined in <ssd:Units>: define it or set suppressUnitConversion=\"true\"")
        })
    };
    between(get(from)?, get(to)?).ok_or_else(|| {
        format!("`{from}` cannot be converted to `{to}`: they measure different quantities").into()
    })
}

/// `outer ∘ inner`: the transformation of a value that passes `inner` first. The identity on
/// either side is skipped, so a chain of plain connections passes the value bit for bit.
pub fn compose(inner: (f64, f64), outer: (f64, f64)) -> (f64, f64) {
    let identity = |t: (f64, f64)| t == (1.0, 0.0);
    if identity(inner) {
        outer
    } else if identity(outer) {
        inner
    } else {
        (outer.0 * inner.0, outer.0 * inner.1 + outer.1)
    }
}
