//! The results of `check` as values: which check, its status, what failed, and per instance
//! the evidence; serialised as the `check --json` contract and read back by `merge`.

use crate::network::Sizing;
use crate::sim::SweepRun;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;

/// The checks of one instance, and the family's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Check {
    /// C1-C3 per agent on the instance's explicit graph.
    Certificate,
    /// The per-agent maxima against the uniform certificate.
    Uniform,
    /// The simulation keeps the bound (5).
    Bound,
    /// No agent (or circle) farther from the disturbance deviates more than a nearer one.
    Amplification,
    /// The simulated deviation does not keep growing ([`crate::sim::growth`]).
    Growth,
    /// The same across every simulation of the family.
    NonAmplification,
}

impl Check {
    /// The name in the JSON, the text and the JUnit test case.
    pub fn name(self) -> &'static str {
        match self {
            Check::Certificate => "certificate",
            Check::Uniform => "uniform",
            Check::Bound => "bound",
            Check::Amplification => "amplification",
            Check::Growth => "growth",
            Check::NonAmplification => "non-amplification",
        }
    }
}

/// The outcome of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Passed,
    Failed,
    /// Does not apply (the bound (5) of an uncertified spec, amplification off the circles).
    Skipped,
}

/// What failed: JUnit's failure type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FailureType {
    C1,
    C2,
    C3,
    /// A rigorous bound could not be computed, or C1 not decided.
    #[serde(rename = "inconclusive")]
    Inconclusive,
    /// The per-agent maxima disagree with the uniform certificate.
    #[serde(rename = "uniform")]
    Uniform,
    /// The simulation exceeds the bound (5), or it could not be checked.
    #[serde(rename = "bound (5)")]
    Bound5,
    /// The spec is not certified, so the bound (5) does not apply.
    #[serde(rename = "not certified")]
    NotCertified,
    /// The simulation failed.
    #[serde(rename = "simulation")]
    Simulation,
    #[serde(rename = "amplification")]
    Amplification,
    /// The deviation grows, exceeds the bound's initial value, or does not decay without a
    /// bound (5) that holds.
    #[serde(rename = "growth")]
    Growth,
}

impl FailureType {
    /// The JUnit failure type.
    pub fn name(self) -> &'static str {
        match self {
            FailureType::C1 => "C1",
            FailureType::C2 => "C2",
            FailureType::C3 => "C3",
            FailureType::Inconclusive => "inconclusive",
            FailureType::Uniform => "uniform",
            FailureType::Bound5 => "bound (5)",
            FailureType::NotCertified => "not certified",
            FailureType::Simulation => "simulation",
            FailureType::Amplification => "amplification",
            FailureType::Growth => "growth",
        }
    }
}

/// One check of one instance (or of the family).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub check: Check,
    pub status: Status,
    /// What failed, for a failure (`""` in the JSON otherwise).
    #[serde(rename = "type", with = "failure_or_empty")]
    pub failure: Option<FailureType>,
    /// The numbers, in words.
    pub message: String,
    /// A check that passes but says something a reader should see (the growth check of a
    /// run whose deviation does not decay under a bound (5) that holds).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub flagged: bool,
}

impl Outcome {
    pub(super) fn passed(check: Check, message: String) -> Outcome {
        Outcome {
            check,
            status: Status::Passed,
            failure: None,
            message,
            flagged: false,
        }
    }

    pub(super) fn failed(check: Check, failure: FailureType, message: String) -> Outcome {
        Outcome {
            check,
            status: Status::Failed,
            failure: Some(failure),
            message,
            flagged: false,
        }
    }

    #[cfg(test)]
    pub(super) fn skipped(check: Check, message: String) -> Outcome {
        Outcome {
            check,
            status: Status::Skipped,
            failure: None,
            message,
            flagged: false,
        }
    }

    /// A check that passes, flagged for the reader.
    pub(super) fn flagged(check: Check, message: String) -> Outcome {
        Outcome {
            flagged: true,
            ..Outcome::passed(check, message)
        }
    }
}

/// `Option<FailureType>` as its name, or `""` for none.
mod failure_or_empty {
    use super::*;

    pub fn serialize<S: Serializer>(v: &Option<FailureType>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(f) => f.serialize(s),
            None => s.serialize_str(""),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<FailureType>, D::Error> {
        let text = String::deserialize(d)?;
        if text.is_empty() {
            return Ok(None);
        }
        FailureType::deserialize(serde::de::value::StrDeserializer::<D::Error>::new(&text))
            .map(Some)
    }
}

/// The checks of one instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// How the family is sized; `None` for the spec's own network (no family's instance).
    pub sizing: Option<Sizing>,
    /// The size in `sizing` (circles, agents or side); 0 without one.
    pub size: usize,
    pub agents: usize,
    #[serde(rename = "checks")]
    pub outcomes: Vec<Outcome>,
    /// The numbers behind the outcomes (explicit check, bound tightness), as JSON.
    #[serde(default)]
    pub evidence: Value,
    /// The sweep's record of the simulation (`None` when it failed).
    pub run: Option<SweepRun>,
}

impl Instance {
    /// `3 circles (24 agents)`, `side 4 (16 agents)` or `66 agents`.
    pub fn label(&self) -> String {
        match self.sizing {
            Some(z) => z.label(self.size, self.agents),
            None => format!("{} agents", self.agents),
        }
    }

    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("internal: an instance serialises")
    }

    /// The inverse of [`Instance::to_json`]; the error names the missing or mistyped field.
    pub fn from_json(v: &Value) -> Result<Instance, String> {
        Instance::deserialize(v).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn outcomes_and_instances_round_trip_through_json() {
        let i = Instance {
            sizing: Some(Sizing::Circles),
            size: 3,
            agents: 24,
            outcomes: vec![
                Outcome::failed(
                    Check::Certificate,
                    FailureType::C3,
                    "C3 fails: 0.1 >= 0.01".into(),
                ),
                Outcome::skipped(Check::Bound, "does not apply".into()),
            ],
            evidence: json!({ "x": 0.1 + 0.2 }),
            run: Some(SweepRun {
                size: 3,
                agents: 24,
                max_deviation_per_circle: vec![0.1 + 0.2, 1e-300, f64::INFINITY],
                disturbed_circles: vec![1],
                max_deviation_per_distance: vec![2.5, f64::INFINITY],
                bound_holds: false,
                growth: crate::sim::Growth::decayed(60.0, 0.1 + 0.2, 1e-300),
                resolution: Some(0.1 + 0.7),
                steps: 7,
                rhs_evaluations: 42,
            }),
        };
        let text = serde_json::to_string(&i.to_json()).unwrap();
        assert!(
            text.contains(r#""type":"C3""#) && text.contains(r#""type":"""#),
            "{text}"
        );
        assert!(
            text.contains(r#""check":"certificate","status":"failed""#),
            "{text}"
        );
        let back = Instance::from_json(&serde_json::from_str(&text).unwrap()).unwrap();
        assert_eq!(back, i);
    }

    /// Every check and failure name is the one its serde form writes.
    #[test]
    fn names_are_the_json_names() {
        let checks = [
            Check::Certificate,
            Check::Uniform,
            Check::Bound,
            Check::Amplification,
            Check::Growth,
            Check::NonAmplification,
        ];
        for c in checks {
            assert_eq!(serde_json::to_value(c).unwrap(), json!(c.name()));
        }
        let failures = [
            FailureType::C1,
            FailureType::C2,
            FailureType::C3,
            FailureType::Inconclusive,
            FailureType::Uniform,
            FailureType::Bound5,
            FailureType::NotCertified,
            FailureType::Simulation,
            FailureType::Amplification,
            FailureType::Growth,
        ];
        for f in failures {
            assert_eq!(serde_json::to_value(f).unwrap(), json!(f.name()));
        }
    }

    #[test]
    fn a_malformed_outcome_names_what_is_wrong() {
        let bad = json!({ "check": "bound", "status": "maybe", "type": "", "message": "" });
        let e = serde_json::from_value::<Outcome>(bad)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown variant `maybe`") && e.contains("passed"),
            "{e}"
        );
        let bad = json!({ "check": "bound", "status": "failed", "type": "C4", "message": "" });
        let e = serde_json::from_value::<Outcome>(bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown variant `C4`"), "{e}");
    }
}
