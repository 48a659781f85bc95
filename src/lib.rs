//! scalecert: rigorous certificates that a delayed multiplex network rejects polynomial
//! disturbances and does not amplify residual ones, uniformly in the number of agents.
//!
//! The theory is Proposition 1 of Xie and Russo, "On the design of scalable networks rejecting
//! first order disturbances" (conditions C1-C3 and the bound (5)). Modules depend downwards only:
//! `spec -> network -> {bound, measure} -> certify`.
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::float_cmp))]
//!
//! # Using the library
//!
//! A spec (TOML; `examples/seed.toml` is the paper's formation) is parsed once into a
//! [`spec::Spec`], with every error in it reported at once ([`spec::parse`]); its topology is
//! built into a [`network::Network`] ([`network::Network::build`]); [`certify::certify`]
//! returns a [`certify::Certificate`] whose [`certify::Verdict`] is an outcome, not an error,
//! with the constants of the bound (5) as evidence. [`sim::simulate`] checks the bound along a
//! simulated trajectory and [`design::design`] finds gains that certify. Errors are for bad
//! input, and say so ([`error::Classify`]).
//!
//! ```
//! use scalecert::certify::{certify, CertifyOptions};
//! use scalecert::network::Network;
//!
//! let spec = scalecert::spec::parse(include_str!("../examples/seed.toml"), "seed.toml", &[])?;
//! let net = Network::build(&spec.topology)?;
//! let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec))?;
//! assert!(cert.certified());
//! assert!(cert.sigma_bar > cert.sigma_under);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `examples/certify.rs` is the same as a program that prints the verdict and the constants:
//! `cargo run --example certify -- examples/seed.toml`. The `scalecert` command line is a thin
//! binary over these functions; it is not part of the library.

pub mod certify;
pub mod design;
pub mod equilibrium;
pub mod error;
pub mod expr;
pub mod gate;
pub mod interval;
pub mod jacobian;
mod json;
pub mod measure;
pub mod network;
pub mod numfmt;
pub mod optimise;
#[cfg(feature = "report")]
pub mod report;
pub mod sim;
pub mod spec;
