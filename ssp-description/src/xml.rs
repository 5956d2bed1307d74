//! The element tree of an SSP document: SSD and SSV need their elements and attributes only.

use crate::Result;
use quick_xml::events::{BytesStart, Event};

/// One XML element: its local name, attributes (local names) and child elements.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
}

impl Node {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    pub fn need(&self, key: &str) -> Result<&str> {
        self.attr(key)
            .ok_or_else(|| format!("<{}> needs {key}=\"...\"", self.name).into())
    }

    pub fn number(&self, key: &str, default: f64) -> Result<f64> {
        match self.attr(key) {
            None => Ok(default),
            Some(s) => finite(s).ok_or_else(|| {
                format!("<{} {key}=\"{s}\">: not a finite number", self.name).into()
            }),
        }
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn start_node(e: &BytesStart) -> Result<Node> {
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        attrs.push((key, a.unescape_value()?.into_owned()));
    }
    Ok(Node {
        name: String::from_utf8_lossy(e.local_name().as_ref()).into_owned(),
        attrs,
        children: Vec::new(),
    })
}

/// The element tree of an XML document (text content is not needed by SSD or SSV).
pub fn parse_tree(xml: &str) -> Result<Node> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<Node> = Vec::new();
    loop {
        match reader.read_event()? {
            Event::Start(e) => stack.push(start_node(&e)?),
            Event::Empty(e) => {
                let node = start_node(&e)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None => return Ok(node),
                }
            }
            Event::End(_) => {
                let node = stack.pop().ok_or("an end tag without a start")?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None => return Ok(node),
                }
            }
            Event::Eof => return Err("the document ends inside an element".into()),
            _ => {}
        }
    }
}

/// An XML attribute's number: a finite f64, surrounding blanks allowed.
pub fn finite(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}
