//! The cylinder's build script: its table (src/variables.rs, whose rows are the plant's) and the
//! split plant's generation (../split_build.rs).

#[path = "src/variables.rs"]
mod variables;

include!("../split_build.rs");
