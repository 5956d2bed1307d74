//! A small XML Schema checker: element rules with their attributes (typed as in XSD) and content
//! models (sequences, choices, occurrences), enough to check a modelDescription.xml the way the
//! FMI 2.0 and 3.0 XSDs do, with the line and the reason of the first thing they refuse.
//!
//! As an XSD validator does, it takes namespace declarations and the `xsi:` attributes of any
//! element, and anything inside an element whose content is `xs:any` (vendor annotations).

use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;
use std::collections::BTreeSet;

const XSI: &[u8] = b"http://www.w3.org/2001/XMLSchema-instance";

/// An XSD simple type of an attribute.
#[derive(Clone, Copy, Debug)]
pub enum Type {
    /// xs:string, xs:normalizedString: any text.
    Text,
    /// xs:double and xs:float (the same lexical space).
    Double,
    /// An integer type with its value range (xs:int, xs:unsignedInt, xs:long, ...).
    Integer(i128, i128),
    Boolean,
    DateTime,
    HexBinary,
    /// One of the listed words.
    Enumeration(&'static [&'static str]),
    /// A whitespace-separated list of values of the item type.
    List(&'static Type),
    /// Exactly this text (`fixed="..."`).
    Fixed(&'static str),
    /// FMI 3.0's fmiVersion: `3[.](0|[1-9][0-9]*)([.](0|[1-9][0-9]*))?(-.+)?`.
    Fmi3Version,
}

pub const INT: Type = Type::Integer(i32::MIN as i128, i32::MAX as i128);
pub const UINT: Type = Type::Integer(0, u32::MAX as i128);
pub const LONG: Type = Type::Integer(i64::MIN as i128, i64::MAX as i128);
pub const ULONG: Type = Type::Integer(0, u64::MAX as i128);
pub const NON_NEGATIVE: Type = Type::Integer(0, i128::MAX);

/// An attribute an element may (or must) carry.
#[derive(Clone, Copy, Debug)]
pub struct Attribute {
    pub name: &'static str,
    pub ty: Type,
    pub required: bool,
}

pub const fn optional(name: &'static str, ty: Type) -> Attribute {
    Attribute {
        name,
        ty,
        required: false,
    }
}

pub const fn required(name: &'static str, ty: Type) -> Attribute {
    Attribute {
        name,
        ty,
        required: true,
    }
}

/// What an element may hold.
#[derive(Clone, Copy, Debug)]
pub enum Content {
    /// Nothing but whitespace.
    Empty,
    /// Child elements as the particle says, whitespace between them.
    Elements(Particle),
    /// Up to `max` elements of any name and content (`xs:any`), and text when `mixed`.
    Any { max: u32, mixed: bool },
}

/// How often a particle may occur.
#[derive(Clone, Copy, Debug)]
pub struct Occurs {
    pub min: u32,
    /// `u32::MAX`: unbounded.
    pub max: u32,
}

pub const ONCE: Occurs = Occurs { min: 1, max: 1 };
pub const OPTIONAL: Occurs = Occurs { min: 0, max: 1 };
pub const ANY_NUMBER: Occurs = Occurs {
    min: 0,
    max: u32::MAX,
};
pub const AT_LEAST_ONCE: Occurs = Occurs {
    min: 1,
    max: u32::MAX,
};

/// A content model: an element, or a sequence or choice of particles, each with its occurrences.
#[derive(Clone, Copy, Debug)]
pub enum Particle {
    Element(&'static Element, Occurs),
    Sequence(&'static [Particle], Occurs),
    Choice(&'static [Particle], Occurs),
}

/// An element's rule: its attributes (in groups, as the XSD composes them) and its content.
#[derive(Debug)]
pub struct Element {
    pub name: &'static str,
    pub attributes: &'static [&'static [Attribute]],
    /// `xs:anyAttribute`: attributes not listed are taken (and reported as unused).
    pub any_attribute: bool,
    pub content: Content,
}

/// An element of the document as read: name, attributes, children, the line it starts on.
#[derive(Debug)]
pub struct Node {
    pub name: String,
    /// The attributes, without namespace declarations.
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Node>,
    /// It holds text other than whitespace.
    pub has_text: bool,
    /// In no namespace, as every FMI element is.
    pub unqualified: bool,
    pub line: usize,
}

impl Node {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    pub fn children<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }
}

/// Why a document is refused, and the line.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub line: usize,
    pub reason: String,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.reason)
    }
}

fn refuse<T>(line: usize, reason: String) -> Result<T, Refusal> {
    Err(Refusal { line, reason })
}

/// Line numbers of byte offsets, counted as the reader moves forward.
struct Lines<'a> {
    text: &'a [u8],
    offset: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            self.offset = 0;
            self.line = 1;
        }
        self.line += self.text[self.offset..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.offset = offset;
        self.line
    }
}

/// Reads `xml` into a tree of [`Node`]s: well-formedness and namespaces only.
pub fn read_tree(xml: &str) -> Result<Node, Refusal> {
    let mut reader = quick_xml::NsReader::from_str(xml);
    let mut lines = Lines {
        text: xml.as_bytes(),
        offset: 0,
        line: 1,
    };
    let mut stack: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let start = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let line = lines.at(reader.error_position() as usize);
                return refuse(line, format!("not well-formed XML: {e}"));
            }
        };
        match event {
            Event::Start(e) | Event::Empty(e) if root.is_some() => {
                let line = lines.at(start);
                return refuse(
                    line,
                    format!(
                        "element <{}> after the document's root element",
                        String::from_utf8_lossy(e.name().as_ref())
                    ),
                );
            }
            Event::Start(ref e) => {
                let line = lines.at(start);
                stack.push(node_of(&reader, e, line)?);
            }
            Event::Empty(ref e) => {
                let line = lines.at(start);
                let node = node_of(&reader, e, line)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None => root = Some(node),
                }
            }
            Event::End(_) => {
                let Some(node) = stack.pop() else {
                    return refuse(lines.at(start), "an end tag without its start".into());
                };
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None => root = Some(node),
                }
            }
            Event::Text(t) => {
                let has_text = !t.iter().all(u8::is_ascii_whitespace);
                if has_text {
                    match stack.last_mut() {
                        Some(node) => node.has_text = true,
                        None => {
                            return refuse(lines.at(start), "text outside the root element".into());
                        }
                    }
                }
            }
            Event::CData(_) | Event::GeneralRef(_) => {
                if let Some(node) = stack.last_mut() {
                    node.has_text = true;
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return refuse(
            open.line,
            format!("<{}> is not closed before the end", open.name),
        );
    }
    root.ok_or_else(|| Refusal {
        line: 1,
        reason: "no root element".into(),
    })
}

fn node_of(
    reader: &quick_xml::NsReader<&[u8]>,
    e: &BytesStart,
    line: usize,
) -> Result<Node, Refusal> {
    let bad = |what: String| Refusal { line, reason: what };
    let (ns, _) = reader.resolve_element(e.name());
    let unqualified = matches!(ns, ResolveResult::Unbound);
    let mut attributes = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| bad(format!("a malformed attribute: {err}")))?;
        let key = a.key;
        let name = String::from_utf8_lossy(key.as_ref()).into_owned();
        if name == "xmlns" || name.starts_with("xmlns:") {
            continue;
        }
        let value = a
            .unescape_value()
            .map_err(|err| bad(format!("attribute {name}: {err}")))?
            .into_owned();
        let (attr_ns, local) = reader.resolve_attribute(key);
        let name = match attr_ns {
            ResolveResult::Bound(ns) if ns.as_ref() == XSI => {
                format!("xsi:{}", String::from_utf8_lossy(local.as_ref()))
            }
            ResolveResult::Unknown(prefix) => {
                return Err(bad(format!(
                    "attribute {name}: the prefix {} is not declared",
                    String::from_utf8_lossy(&prefix)
                )));
            }
            _ => name,
        };
        attributes.push((name, value));
    }
    Ok(Node {
        name: String::from_utf8_lossy(e.name().as_ref()).into_owned(),
        attributes,
        children: Vec::new(),
        has_text: false,
        unqualified,
        line,
    })
}

/// What a check found that the document may carry but the importer does not use.
#[derive(Default, Debug)]
pub struct Unused {
    /// `xsi:` attributes, by name.
    pub xsi: BTreeSet<String>,
    /// Attributes beyond the schema's list where it takes any (`xs:anyAttribute`).
    pub extra_attributes: BTreeSet<String>,
}

/// Checks `node` as the root element `rule`.
pub fn check(node: &Node, rule: &'static Element, unused: &mut Unused) -> Result<(), Refusal> {
    if node.name != rule.name || !node.unqualified {
        return refuse(
            node.line,
            format!(
                "the root element is <{}>, not <{}> in no namespace",
                node.name, rule.name
            ),
        );
    }
    check_element(node, rule, unused)
}

fn check_element(node: &Node, rule: &'static Element, unused: &mut Unused) -> Result<(), Refusal> {
    let declared = || rule.attributes.iter().flat_map(|group| group.iter());
    for (name, value) in &node.attributes {
        if let Some(local) = name.strip_prefix("xsi:") {
            if !matches!(
                local,
                "type" | "nil" | "schemaLocation" | "noNamespaceSchemaLocation"
            ) {
                return refuse(
                    node.line,
                    format!(
                        "<{}>: xsi:{local} is no attribute of XML Schema instances",
                        rule.name
                    ),
                );
            }
            unused.xsi.insert(name.clone());
            continue;
        }
        match declared().find(|a| a.name == name) {
            Some(a) => {
                if let Err(why) = check_value(&a.ty, value) {
                    return refuse(
                        node.line,
                        format!("<{}> {name}=\"{value}\": {why}", rule.name),
                    );
                }
            }
            None if rule.any_attribute => {
                unused
                    .extra_attributes
                    .insert(format!("{}@{name}", rule.name));
            }
            None => {
                return refuse(
                    node.line,
                    format!(
                        "<{}> has no attribute {name} in the schema (it has: {})",
                        rule.name,
                        declared().map(|a| a.name).collect::<Vec<_>>().join(", ")
                    ),
                );
            }
        }
    }
    for a in declared().filter(|a| a.required) {
        if node.attribute(a.name).is_none() {
            return refuse(
                node.line,
                format!("<{}> lacks its required attribute {}", rule.name, a.name),
            );
        }
    }
    match rule.content {
        Content::Empty => {
            if node.has_text {
                return refuse(
                    node.line,
                    format!("<{}> holds text; it must be empty", rule.name),
                );
            }
            if let Some(c) = node.children.first() {
                return refuse(
                    c.line,
                    format!("<{}> inside <{}>, which must be empty", c.name, rule.name),
                );
            }
        }
        Content::Any { max, mixed } => {
            if node.has_text && !mixed {
                return refuse(node.line, format!("<{}> holds text", rule.name));
            }
            if node.children.len() > max as usize {
                return refuse(
                    node.children[max as usize].line,
                    format!("<{}> holds at most {max} element(s)", rule.name),
                );
            }
        }
        Content::Elements(particle) => {
            if node.has_text {
                return refuse(
                    node.line,
                    format!("<{}> holds text; it holds elements only", rule.name),
                );
            }
            let rules = match_children(node, &particle)?;
            for (child, child_rule) in node.children.iter().zip(rules) {
                check_element(child, child_rule, unused)?;
            }
        }
    }
    Ok(())
}

/// Matches the children's names against the content model; returns the rule of each child.
fn match_children(node: &Node, particle: &Particle) -> Result<Vec<&'static Element>, Refusal> {
    let names: Vec<&str> = node
        .children
        .iter()
        .map(|c| if c.unqualified { c.name.as_str() } else { "" })
        .collect();
    let mut matcher = Matcher {
        names: &names,
        furthest: 0,
        expected: BTreeSet::new(),
    };
    let ends = matcher.particle(particle, &BTreeSet::from([0]));
    // The model may also end before the children do: that is as far as it got too.
    if let Some(&last) = ends.last() {
        if last > matcher.furthest {
            matcher.furthest = last;
            matcher.expected.clear();
        }
    }
    if ends.contains(&names.len()) {
        let mut rules = Vec::with_capacity(names.len());
        for (i, name) in names.iter().enumerate() {
            // Every name matched some element rule of this model; element names are unique
            // within an FMI content model, so the first rule of that name is the one.
            match find_rule(particle, name) {
                Some(rule) => rules.push(rule),
                None => return refuse(node.children[i].line, format!("unexpected <{name}>")),
            }
        }
        return Ok(rules);
    }
    let expected = matcher.expected.iter().copied().collect::<Vec<_>>();
    let expected = match expected.len() {
        0 => String::from("no more elements"),
        _ => format!("<{}>", expected.join(">, <")),
    };
    match node.children.get(matcher.furthest) {
        Some(child) => refuse(
            child.line,
            format!(
                "<{}> is not allowed here in <{}> (expected {expected})",
                child.name, node.name
            ),
        ),
        None => refuse(
            node.line,
            format!("<{}> ends too early: expected {expected}", node.name),
        ),
    }
}

fn find_rule(particle: &Particle, name: &str) -> Option<&'static Element> {
    match particle {
        Particle::Element(e, _) => (e.name == name).then_some(*e),
        Particle::Sequence(items, _) | Particle::Choice(items, _) => {
            items.iter().find_map(|p| find_rule(p, name))
        }
    }
}

/// Runs a content model over the children's names as a set of positions (an NFA): every
/// position is visited at most once per particle, so long lists of variables stay linear.
struct Matcher<'a> {
    names: &'a [&'a str],
    /// The furthest position tried, and the elements that could have come there.
    furthest: usize,
    expected: BTreeSet<&'static str>,
}

impl Matcher<'_> {
    fn particle(&mut self, p: &Particle, starts: &BTreeSet<usize>) -> BTreeSet<usize> {
        let occurs = match p {
            Particle::Element(_, o) | Particle::Sequence(_, o) | Particle::Choice(_, o) => *o,
        };
        let mut reached = BTreeSet::new();
        if occurs.min == 0 {
            reached.extend(starts.iter().copied());
        }
        let mut frontier = starts.clone();
        let mut count = 0u32;
        while !frontier.is_empty() && count < occurs.max {
            let next = self.once(p, &frontier);
            count += 1;
            frontier = if count >= occurs.min {
                next.difference(&reached).copied().collect()
            } else {
                next
            };
            if count >= occurs.min {
                reached.extend(frontier.iter().copied());
            }
        }
        reached
    }

    fn once(&mut self, p: &Particle, starts: &BTreeSet<usize>) -> BTreeSet<usize> {
        match p {
            Particle::Element(e, _) => {
                let mut out = BTreeSet::new();
                for &pos in starts {
                    if self.names.get(pos) == Some(&e.name) {
                        out.insert(pos + 1);
                    } else {
                        self.note(pos, e.name);
                    }
                }
                out
            }
            Particle::Sequence(items, _) => {
                let mut at = starts.clone();
                for item in *items {
                    at = self.particle(item, &at);
                    if at.is_empty() {
                        break;
                    }
                }
                at
            }
            Particle::Choice(items, _) => {
                let mut out = BTreeSet::new();
                for item in *items {
                    out.extend(self.particle(item, starts));
                }
                out
            }
        }
    }

    fn note(&mut self, pos: usize, name: &'static str) {
        if pos > self.furthest {
            self.furthest = pos;
            self.expected.clear();
        }
        if pos == self.furthest {
            self.expected.insert(name);
        }
    }
}

/// Checks a value against its XSD type (after XSD's whitespace collapse, where it applies).
pub fn check_value(ty: &Type, value: &str) -> Result<(), String> {
    let v = value.trim_matches(|c: char| c == ' ' || c == '\t' || c == '\n' || c == '\r');
    let ok = match ty {
        Type::Text => true,
        Type::Double => is_xsd_double(v),
        Type::Integer(lo, hi) => {
            let digits = v.strip_prefix(['+', '-']).unwrap_or(v);
            !digits.is_empty()
                && digits.bytes().all(|b| b.is_ascii_digit())
                && v.parse::<i128>().is_ok_and(|x| (*lo..=*hi).contains(&x))
        }
        Type::Boolean => matches!(v, "true" | "false" | "1" | "0"),
        Type::DateTime => is_xsd_date_time(v),
        Type::HexBinary => v.len() % 2 == 0 && v.bytes().all(|b| b.is_ascii_hexdigit()),
        Type::Enumeration(words) => words.contains(&v),
        Type::List(item) => {
            for x in v.split_ascii_whitespace() {
                check_value(item, x).map_err(|why| format!("item \"{x}\": {why}"))?;
            }
            true
        }
        Type::Fixed(text) => value == *text,
        Type::Fmi3Version => is_fmi3_version(value),
    };
    if ok {
        Ok(())
    } else {
        Err(match ty {
            Type::Text | Type::List(_) => unreachable_text(),
            Type::Double => "not a number (xs:double)".into(),
            Type::Integer(lo, hi) => format!("not an integer in [{lo}, {hi}]"),
            Type::Boolean => "not true, false, 1 or 0".into(),
            Type::DateTime => "not a date and time (xs:dateTime, e.g. 2024-05-01T12:00:00Z)".into(),
            Type::HexBinary => "not hexadecimal bytes".into(),
            Type::Enumeration(words) => format!("not one of {}", words.join(", ")),
            Type::Fixed(text) => format!("must be \"{text}\""),
            Type::Fmi3Version => "not an FMI 3 version (3.0, 3.0.1, 3.1-beta, ...)".into(),
        })
    }
}

fn unreachable_text() -> String {
    String::from("refused")
}

/// xs:double's lexical space: `(+|-)?(d+(.d*)?|.d+)([Ee](+|-)?d+)?`, `(+|-)?INF`, `NaN`.
fn is_xsd_double(v: &str) -> bool {
    if matches!(v, "INF" | "-INF" | "+INF" | "NaN") {
        return true;
    }
    let s = v.strip_prefix(['+', '-']).unwrap_or(v);
    let (mantissa, exponent) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], Some(&s[i + 1..])),
        None => (s, None),
    };
    let (int, frac) = match mantissa.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (mantissa, None),
    };
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    let mantissa_ok = digits(int)
        && frac.is_none_or(digits)
        && !(int.is_empty() && frac.is_none_or(str::is_empty));
    let exponent_ok = exponent.is_none_or(|e| {
        let e = e.strip_prefix(['+', '-']).unwrap_or(e);
        !e.is_empty() && digits(e)
    });
    mantissa_ok && exponent_ok
}

/// xs:dateTime: `-?YYYY-MM-DDThh:mm:ss(.s+)?(Z|(+|-)hh:mm)?`.
fn is_xsd_date_time(v: &str) -> bool {
    let v = v.strip_prefix('-').unwrap_or(v);
    let Some((date, time)) = v.split_once('T') else {
        return false;
    };
    let number = |t: &str, len: usize, max: u32| {
        t.len() == len
            && t.bytes().all(|b| b.is_ascii_digit())
            && t.parse::<u32>().is_ok_and(|x| x <= max)
    };
    let date: Vec<&str> = date.split('-').collect();
    let date_ok = date.len() == 3
        && date[0].len() >= 4
        && date[0].bytes().all(|b| b.is_ascii_digit())
        && number(date[1], 2, 12)
        && date[1] != "00"
        && number(date[2], 2, 31)
        && date[2] != "00";
    let (clock, zone) = match time.find(['Z', '+', '-']) {
        Some(i) => (&time[..i], Some(&time[i..])),
        None => (time, None),
    };
    let (hms, fraction) = match clock.split_once('.') {
        Some((hms, f)) => (hms, Some(f)),
        None => (clock, None),
    };
    let hms: Vec<&str> = hms.split(':').collect();
    let clock_ok = hms.len() == 3
        && number(hms[0], 2, 24)
        && number(hms[1], 2, 59)
        && number(hms[2], 2, 60)
        && fraction.is_none_or(|f| !f.is_empty() && f.bytes().all(|b| b.is_ascii_digit()));
    let zone_ok = zone.is_none_or(|z| {
        z == "Z"
            || z.len() == 6 && number(&z[1..3], 2, 14) && &z[3..4] == ":" && number(&z[4..6], 2, 59)
    });
    date_ok && clock_ok && zone_ok
}

fn is_fmi3_version(v: &str) -> bool {
    let Some(rest) = v.strip_prefix("3.") else {
        return false;
    };
    let (numbers, suffix) = match rest.split_once('-') {
        Some((n, s)) => (n, Some(s)),
        None => (rest, None),
    };
    let number = |t: &str| {
        !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) && (t == "0" || !t.starts_with('0'))
    };
    let parts: Vec<&str> = numbers.split('.').collect();
    parts.len() <= 2 && parts.iter().all(|p| number(p)) && suffix.is_none_or(|s| !s.is_empty())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn xsd_numbers_dates_and_versions() {
        for ok in [
            "1", "-1.5", "+.5", "5.", "1e-3", "2.5E+07", "INF", "-INF", "NaN", " 3 ",
        ] {
            assert!(check_value(&Type::Double, ok).is_ok(), "{ok}");
        }
        for bad in ["", ".", "1e", "inf", "nan", "1,5", "0x10", "e5", "1.2.3"] {
            assert!(check_value(&Type::Double, bad).is_err(), "{bad}");
        }
        assert!(check_value(&UINT, "4294967295").is_ok());
        assert!(check_value(&UINT, "4294967296").is_err());
        assert!(check_value(&UINT, "-1").is_err());
        assert!(check_value(&INT, "+7").is_ok());
        assert!(check_value(&INT, "1.0").is_err());
        for ok in [
            "2024-05-01T12:00:00Z",
            "2019-11-19T15:10:56",
            "2020-01-01T00:00:00.123+01:00",
        ] {
            assert!(check_value(&Type::DateTime, ok).is_ok(), "{ok}");
        }
        for bad in [
            "2024-05-01",
            "2024-13-01T00:00:00Z",
            "2024-05-01 12:00:00",
            "yesterday",
        ] {
            assert!(check_value(&Type::DateTime, bad).is_err(), "{bad}");
        }
        for ok in ["3.0", "3.0.2", "3.1", "3.0-beta.2"] {
            assert!(check_value(&Type::Fmi3Version, ok).is_ok(), "{ok}");
        }
        for bad in ["2.0", "3", "3.00", "3.0.1.2", "3.0-"] {
            assert!(check_value(&Type::Fmi3Version, bad).is_err(), "{bad}");
        }
        assert!(check_value(&Type::List(&UINT), "1 2  3").is_ok());
        assert!(check_value(&Type::List(&UINT), "1 x").is_err());
    }

    static LEAF: Element = Element {
        name: "Leaf",
        attributes: &[&[required("n", UINT)]],
        any_attribute: false,
        content: Content::Empty,
    };
    static HEAD: Element = Element {
        name: "Head",
        attributes: &[],
        any_attribute: true,
        content: Content::Any {
            max: 1,
            mixed: false,
        },
    };
    static ROOT: Element = Element {
        name: "Root",
        attributes: &[],
        any_attribute: false,
        content: Content::Elements(Particle::Sequence(
            &[
                Particle::Element(&HEAD, OPTIONAL),
                Particle::Element(&LEAF, AT_LEAST_ONCE),
            ],
            ONCE,
        )),
    };

    fn run(xml: &str) -> Result<Unused, Refusal> {
        let mut unused = Unused::default();
        check(&read_tree(xml)?, &ROOT, &mut unused)?;
        Ok(unused)
    }

    #[test]
    fn content_models_attributes_and_lines() {
        let unused = run(
            "<Root xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"r.xsd\">\n<Head x=\"1\"><v:any xmlns:v=\"urn:v\"><deep/></v:any></Head>\n<Leaf n=\"1\"/><Leaf n = \"2\"/>\n</Root>",
        )
        .unwrap();
        assert!(unused.xsi.contains("xsi:noNamespaceSchemaLocation"));
        assert!(unused.extra_attributes.contains("Head@x"));
        let e = run("<Root>\n<Leaf n=\"1\"/>\n<Head/>\n</Root>").unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        assert!(e.reason.contains("<Head> is not allowed here"), "{e}");
        let e = run("<Root><Head/></Root>").unwrap_err();
        assert!(e.reason.contains("ends too early: expected <Leaf>"), "{e}");
        let e = run("<Root>\n\n<Leaf n=\"-1\"/></Root>").unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.reason.contains("n=\"-1\""), "{e}");
        let e = run("<Root><Leaf/></Root>").unwrap_err();
        assert!(e.reason.contains("lacks its required attribute n"), "{e}");
        let e = run("<Root><Leaf n=\"1\" m=\"2\"/></Root>").unwrap_err();
        assert!(e.reason.contains("no attribute m"), "{e}");
        let e = run("<Root><Head><a/><b/></Head><Leaf n=\"1\"/></Root>").unwrap_err();
        assert!(e.reason.contains("at most 1"), "{e}");
        let e = run("<Root>\n<Leaf n=\"1\">\n</Root>").unwrap_err();
        assert!(e.reason.contains("not well-formed"), "{e}");
        let e = run("<Root><Leaf n=\"1\" p:x=\"1\"/></Root>").unwrap_err();
        assert!(e.reason.contains("prefix p is not declared"), "{e}");
    }
}
