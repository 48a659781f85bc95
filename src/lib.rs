//! scalecert: rigorous certificates that a delayed multiplex network rejects polynomial
//! disturbances and does not amplify residual ones, uniformly in the number of agents.
//!
//! The theory is Proposition 1 of Xie and Russo, "On the design of scalable networks rejecting
//! first order disturbances" (conditions C1-C3 and the bound (5)). Modules depend downwards only:
//! `spec -> network -> {bound, measure} -> certify`.
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::float_cmp))]

pub mod bound;
pub mod certify;
pub mod design;
pub mod error;
pub mod expr;
mod fields;
pub mod gate;
pub mod interval;
pub mod measure;
pub mod network;
pub mod numfmt;
#[cfg(feature = "report")]
pub mod report;
pub mod sim;
pub mod spec;
