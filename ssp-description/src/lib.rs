//! Reads SSP 1.0 (System Structure and Parameterization): a system structure description
//! (`.ssd`, a folder with `SystemStructure.ssd`, or an `.ssp` archive), its parameter sets
//! (`.ssv`, inline or in files) and units, as one [`SystemDescription`].
//!
//! What is read: FMU components (`application/x-fmu-sharedlibrary`, with their
//! `implementation`), nested
//! `ssd:System` elements to any depth with their connectors, connections between components and
//! to and from system connectors (an absent `startElement`/`endElement` is the enclosing system),
//! `ssc:LinearTransformation` on any connection, unit conversion through `ssd:Units` and the
//! connectors' units, ParameterBindings at every level, inline or in
//! `.ssv` files, with `prefix` (prepended to the names of the source's parameters, so a set
//! written for a component applies at a system level with `prefix="component."`) and values
//! with units (and the parameter set's own `ssv:Units`), and
//! `ssd:DefaultExperiment`. Connections are oriented by their connectors' kinds (SSP: start and
//! end say nothing of the direction). Whatever else changes the meaning of a system (other
//! mapping transformations, signal dictionaries, parameter mappings, parameter sources inside a
//! component) is refused with a message naming the element; geometry and metadata change
//! nothing and are skipped.
//!
//! Referenced systems (SSP 1.0, 5.3.4 Component): a component of type
//! `application/x-ssp-definition` (source: an `.ssd`) or `application/x-ssp-package` (source:
//! an `.ssp`, unpacked as the top archive is; its `SystemStructure.ssd`, or the one a fragment
//! names, `sub.ssp#VariantB.ssd`) is read as the top system of that description put in the
//! component's place, under the component's name: its sources are relative to its own SSD
//! (inside a package: the package's root), its units join the others (one name, one
//! definition), and the component's ParameterBindings apply as if they were the referenced top
//! system's, after its own (so they win). The connectors the component declares must be the
//! referenced system's. A source that is absolute, has a scheme or a `..` (a path out of the
//! referencing SSD's folder), a same-document reference (`#system`) and a reference cycle are
//! refused by name.
//!
//! Annotations are given as written ([`SystemDescription::annotations`]), for the tool whose
//! `type` they carry to interpret. Parameter mappings (`.ssm`, `ssd:ParameterMapping`) are
//! refused, as the table of [`refusals`] says with everything else this reader refuses.

mod archive;
pub mod model;
pub mod refusals;
mod ssd;
pub mod ssv;
pub mod units;
pub mod xml;

pub type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

pub use archive::{fresh_dir, stays_inside, unpack_ssp};
pub use model::{
    Annotation, Component, Connection, Connector, DefaultExperiment, Element, End, Parameter,
    Scratch, System, SystemDescription,
};
pub use ssv::{read_ssv, write_ssv};
pub use units::{BASE_UNITS, Unit, between, compose, conversion};
pub use xml::finite;
