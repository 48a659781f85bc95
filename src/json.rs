//! serde helpers for the JSON scalecert writes and reads back (shard parts): JSON has no
//! infinity or NaN, so non-finite numbers are written as `null`.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// A list of numbers in which +inf (a diverged run) is written as `null` and read back.
pub(crate) mod unbounded_vec {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        v.iter()
            .map(|&x| finite(x))
            .collect::<Vec<_>>()
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v = Vec::<Option<f64>>::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
    }
}

/// An optional number; a non-finite one is written as `null` (and read back as `None`).
pub(crate) mod finite_option {
    use super::*;

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        v.and_then(finite).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<f64>::deserialize(d)
    }
}

/// One number in which a non-finite value (+inf for a diverged run, or NaN) is written as
/// `null` and read back as +inf.
pub(crate) mod unbounded {
    use super::*;

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        finite(*v).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
