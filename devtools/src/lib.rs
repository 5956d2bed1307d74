//! What the workspace's developer tools (`xtask`, the native master `closed-loop`) and its tests
//! share, written once: where things are ([`paths`]) and how golden files and reviewed copies are
//! checked and regenerated ([`golden`]). Standard library only, so that xtask builds on a
//! machine without libclang.

pub mod firmware;
pub mod golden;
pub mod paths;
