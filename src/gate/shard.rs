//! Shards: `--shard I/N` runs the I-th of N shares of a sweep's or a check's instances, and
//! prints a partial result; [`merge`] joins the partial results into exactly what the
//! unsharded run prints, because both conclude through the same function from the same
//! records (JSON numbers round-trip exactly: serde_json's `float_roundtrip`).
//!
//! A partial result is the command's own JSON with a `partial` header: the command, the
//! shard, every size of the whole run (with its sizing), and a digest of the spec text and its
//! `--set` overrides, so parts of different runs are refused rather than mixed.

use super::check::{conclude_check, CheckRun, Scope};
use super::outcome::Instance;
use crate::sim::{conclude, Sweep, SweepRun};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::str::FromStr;

/// The most shards a run may be split into.
pub const MAX_SHARDS: usize = 100_000;

/// `--shard I/N`: the I-th (1-based) of N shares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    #[serde(rename = "shard")]
    pub index: usize,
    #[serde(rename = "of")]
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}` is not a shard; expected I/N with 1 <= I <= N, e.g. `2/8`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        if count > MAX_SHARDS {
            return Err(format!("`{s}`: at most {MAX_SHARDS} shards"));
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// This shard's share of `all`: every N-th item starting at the I-th, so each shard gets
    /// small and large instances alike (the cost of an instance grows with its size).
    pub fn select<T: Copy>(&self, all: &[T]) -> Vec<T> {
        all.iter()
            .skip(self.index - 1)
            .step_by(self.count)
            .copied()
            .collect()
    }
}

/// What identifies a run, so that only parts of one run are merged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// `sweep` or `check`.
    pub command: String,
    #[serde(flatten)]
    pub shard: Shard,
    /// Every size of the whole run, in its order, and how they size the family.
    #[serde(flatten)]
    pub scope: Scope,
    /// [`digest`] of the spec text and the overrides.
    pub spec: String,
    /// The scalecert version that wrote the part.
    #[serde(rename = "scalecert")]
    pub version: String,
}

impl Header {
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("internal: a header serialises")
    }

    fn from_json(v: &Value) -> Result<Header, String> {
        let h = Header::deserialize(v).map_err(|e| format!("partial header: {e}"))?;
        let (index, of) = (h.shard.index, h.shard.count);
        if of > MAX_SHARDS {
            return Err(format!(
                "partial header: {of} shards, more than {MAX_SHARDS}"
            ));
        }
        if index == 0 || index > of {
            return Err(format!("partial header: shard {index} is not in 1..={of}"));
        }
        Ok(h)
    }
}

/// FNV-1a (64 bit) of the spec text and each override, as `fnv1a64:` and 16 hex digits. It
/// tells parts of different runs apart; it is not a cryptographic hash.
pub fn digest(source: &str, sets: &[String]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    eat(source.as_bytes());
    for s in sets {
        eat(b"\0--set\0");
        eat(s.as_bytes());
    }
    format!("fnv1a64:{h:016x}")
}

/// A partial result: the command's JSON object with the header in front.
pub fn partial(header: &Header, body: Value) -> Value {
    let mut m = Map::new();
    m.insert("partial".into(), header.to_json());
    if let Value::Object(b) = body {
        m.extend(b);
    }
    Value::Object(m)
}

/// The merged result of a set of parts.
#[derive(Debug)]
pub enum Merged {
    Sweep(Sweep),
    Check(CheckRun),
}

/// Join parts (each named, for messages, and parsed) into the result of the unsharded run.
/// Every part must carry a header of the same run, the shards 1..=N must each be present
/// once, and together they must cover every size exactly once.
pub fn merge(parts: &[(String, Value)]) -> Result<Merged, String> {
    let Some((first_name, _)) = parts.first() else {
        return Err("merge needs at least one part".into());
    };
    let mut headers = Vec::with_capacity(parts.len());
    for (name, v) in parts {
        let h = v
            .get("partial")
            .ok_or_else(|| {
                format!(
                    "{name}: not a partial result (no `partial` header); \
                     write parts with `--shard I/N --json`"
                )
            })
            .and_then(|h| Header::from_json(h).map_err(|e| format!("{name}: {e}")))?;
        headers.push(h);
    }
    let h0 = &headers[0];
    for ((name, _), h) in parts.iter().zip(&headers).skip(1) {
        let differs = if h.command != h0.command {
            Some(format!("is a `{}` part, not `{}`", h.command, h0.command))
        } else if h.spec != h0.spec {
            Some("comes from a different spec or --set overrides".to_string())
        } else if h.scope != h0.scope {
            Some("covers a different range of sizes".to_string())
        } else if h.shard.count != h0.shard.count {
            Some(format!(
                "is one of {} shards, not {}",
                h.shard.count, h0.shard.count
            ))
        } else if h.version != h0.version {
            Some(format!(
                "was written by scalecert {}, not {}",
                h.version, h0.version
            ))
        } else {
            None
        };
        if let Some(why) = differs {
            return Err(format!("{name} {why} (compared with {first_name})"));
        }
    }
    let count = h0.shard.count;
    let mut seen = vec![None::<&str>; count];
    for ((name, _), h) in parts.iter().zip(&headers) {
        if let Some(other) = seen[h.shard.index - 1] {
            return Err(format!(
                "{name} and {other} are both shard {}/{count}",
                h.shard.index
            ));
        }
        seen[h.shard.index - 1] = Some(name);
    }
    let missing: Vec<String> = (1..=count)
        .filter(|i| seen[i - 1].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing shard(s) {}", missing.join(", ")));
    }
    match h0.command.as_str() {
        "sweep" => merge_sweep(parts, &h0.scope).map(Merged::Sweep),
        "check" => merge_check(parts, &h0.scope).map(Merged::Check),
        other => Err(format!(
            "{first_name}: unknown command `{other}` (expected sweep or check)"
        )),
    }
}

/// The items of every part's `key` array, each with its size, in the order of the scope's
/// sizes; every size must come exactly once.
fn collect<T>(
    parts: &[(String, Value)],
    key: &str,
    scope: &Scope,
    read: impl Fn(&Value) -> Result<(usize, T), String>,
) -> Result<Vec<T>, String> {
    let sizes = &scope.sizes;
    let what = |k: usize| match scope.sizing {
        Some(z) => format!("{} {k}", z.name()),
        None => "the spec's network".to_string(),
    };
    let mut slot: Vec<Option<T>> = sizes.iter().map(|_| None).collect();
    let mut owner: Vec<Option<String>> = vec![None; sizes.len()];
    for (name, v) in parts {
        let items = v
            .get(key)
            .and_then(Value::as_array)
            .ok_or_else(|| format!("{name}: `{key}` is missing or not an array"))?;
        for (i, item) in items.iter().enumerate() {
            let (k, t) = read(item).map_err(|e| format!("{name}: {key}[{i}]: {e}"))?;
            let at = sizes.iter().position(|&c| c == k).ok_or_else(|| {
                format!("{name}: {key}[{i}] is {}, outside the run's range", what(k))
            })?;
            if let Some(other) = &owner[at] {
                return Err(if other == name {
                    format!("{name}: {} appears twice in it", what(k))
                } else {
                    format!("{} appears in both {other} and {name}", what(k))
                });
            }
            owner[at] = Some(name.clone());
            slot[at] = Some(t);
        }
    }
    let missing: Vec<String> = sizes
        .iter()
        .zip(&slot)
        .filter(|(_, s)| s.is_none())
        .map(|(k, _)| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "no part has the results for {} {}",
            scope.sizing.map_or("sizes", |z| z.name()),
            missing.join(", ")
        ));
    }
    Ok(slot.into_iter().flatten().collect())
}

fn merge_sweep(parts: &[(String, Value)], scope: &Scope) -> Result<Sweep, String> {
    let runs = collect(parts, "runs", scope, |v| {
        let r = SweepRun::from_json(v)?;
        Ok((r.size, r))
    })?;
    Ok(conclude(scope.sizing, runs))
}

fn merge_check(parts: &[(String, Value)], scope: &Scope) -> Result<CheckRun, String> {
    let (first_name, first) = &parts[0];
    let same = |k: &str| -> Result<Value, String> {
        let v0 = first
            .get(k)
            .ok_or_else(|| format!("{first_name}: `{k}` is missing"))?;
        for (name, v) in &parts[1..] {
            if v.get(k) != Some(v0) {
                return Err(format!(
                    "{name}: `{k}` differs from {first_name}'s; the parts are not of one run"
                ));
            }
        }
        Ok(v0.clone())
    };
    let name = same("name")?
        .as_str()
        .ok_or(format!("{first_name}: `name` is not a string"))?
        .to_string();
    let certificate = same("certificate")?;
    let instances = collect(parts, "instances", scope, |v| {
        let i = Instance::from_json(v)?;
        Ok((i.size, i))
    })?;
    Ok(conclude_check(name, certificate, scope.sizing, instances))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_instances_round_robin() {
        let all: Vec<usize> = (1..=10).collect();
        let parts: Vec<Vec<usize>> = (1..=3)
            .map(|i| Shard { index: i, count: 3 }.select(&all))
            .collect();
        assert_eq!(parts[0], vec![1, 4, 7, 10]);
        assert_eq!(parts[1], vec![2, 5, 8]);
        assert_eq!(parts[2], vec![3, 6, 9]);
        // More shards than instances: the extra shards are empty, none is lost.
        let many: Vec<usize> = (1..=12)
            .flat_map(|i| {
                Shard {
                    index: i,
                    count: 12,
                }
                .select(&all)
            })
            .collect();
        assert_eq!(many, all);
    }

    #[test]
    fn shard_syntax_errors_say_what_is_valid() {
        assert_eq!("3/8".parse::<Shard>(), Ok(Shard { index: 3, count: 8 }));
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains("expected I/N with 1 <= I <= N"), "{bad}: {e}");
        }
        assert!("1/100001".parse::<Shard>().unwrap_err().contains("at most"));
    }

    #[test]
    fn digest_separates_spec_text_and_overrides() {
        let a = digest("x = 1", &[]);
        assert_eq!(a, digest("x = 1", &[]));
        assert_ne!(a, digest("x = 2", &[]));
        assert_ne!(a, digest("x = 1", &["protocol.delay=0.5".into()]));
        // FNV-1a test vectors: the offset basis for the empty input, and "a".
        assert_eq!(digest("", &[]), "fnv1a64:cbf29ce484222325");
        assert_eq!(digest("a", &[]), "fnv1a64:af63dc4c8601ec8c");
    }
}
