//! The versions a report names: scalecert's own and those of the libraries that computed,
//! drew and typeset it (read from Cargo.lock at build time).

include!(concat!(env!("OUT_DIR"), "/versions.rs"));

/// (name, version) pairs, scalecert first.
pub fn list() -> Vec<(&'static str, &'static str)> {
    let mut v = vec![("scalecert", env!("CARGO_PKG_VERSION"))];
    v.extend_from_slice(DEPENDENCIES);
    v
}
