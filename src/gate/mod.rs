//! The CI gate: `check` across the instances of a family with JUnit output, and shards of a
//! sweep or a check with `merge`, which joins their partial results into exactly the
//! unsharded result.

mod check;
mod outcome;
mod render;
mod shard;

pub use check::{check_instances, conclude_check, instances, CheckError, CheckRun, Scope};
pub use outcome::{Check, FailureType, Instance, Outcome, Status};
pub use shard::{digest, merge, partial, Header, Merged, Shard, MAX_SHARDS};
