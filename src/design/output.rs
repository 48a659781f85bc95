//! A design as JSON (`design --json`), as text, and as a spec file that certifies as is.

use super::Design;
use crate::numfmt::{self, Rounding};
use crate::spec::{DesignObjective, GainKind};
use serde_json::{json, Value};
use std::fmt::Write as _;

fn objective_name(o: DesignObjective) -> &'static str {
    match o {
        DesignObjective::Coupling => "coupling",
        DesignObjective::Margin => "margin",
        DesignObjective::Gain => "gain",
    }
}

/// The name of a gain vector in design.free.
pub fn gain_name(k: GainKind) -> &'static str {
    match k {
        GainKind::Leader => "leader",
        GainKind::Delayed => "delayed",
        GainKind::Instant => "instant",
    }
}

impl Design {
    /// The object of `design --json`.
    pub fn to_json(&self) -> Value {
        let p = &self.spec.protocol;
        json!({
            "objective": objective_name(self.objective),
            "value": self.value,
            "gains": { "leader": p.leader_gains, "delayed": p.delayed_gains, "instant": p.instant_gains },
            "transform": self.transform,
            "free": self.settings.free.iter().map(|&k| gain_name(k)).collect::<Vec<_>>(),
            "bounds": [self.settings.bounds.0, self.settings.bounds.1],
            "min_margin": self.settings.min_margin,
            "transform_box": self.settings.transform_box,
            "transforms_evaluated": self.evaluations,
            "backoff": self.backoff,
            "warnings": self.warnings.iter().map(|w| json!({ "kind": w.kind(), "message": w.message() })).collect::<Vec<_>>(),
            "certificate": self.certificate.to_json(),
        })
    }

    /// A short human summary. Gains and the transform print as the shortest decimal that
    /// reads back as the designed double (copied into a spec they give exactly this design);
    /// bounds print rounded to their safe side ([`numfmt`]): sigma_bar and the margin down,
    /// sigma_under and gamma up.
    pub fn render(&self) -> String {
        let p = &self.spec.protocol;
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut s = String::new();
        let _ = writeln!(s, "{}", self.spec.name);
        let _ = writeln!(
            s,
            "  objective {}: {}",
            objective_name(self.objective),
            match self.objective {
                DesignObjective::Coupling => format!(
                    "sum of delayed gains c_k = {}",
                    numfmt::format(self.value, numfmt::TEXT_DIGITS, Rounding::Nearest)
                ),
                DesignObjective::Margin =>
                    format!("sigma_bar - sigma_under >= {}", numfmt::lower(self.value)),
                DesignObjective::Gain => format!("gamma <= {}", numfmt::upper(self.value)),
            }
        );
        let _ = writeln!(s, "  leader gains  a = [{}]", list(&p.leader_gains));
        let _ = writeln!(s, "  delayed gains c = [{}]", list(&p.delayed_gains));
        let _ = writeln!(s, "  instant gains b = [{}]", list(&p.instant_gains));
        let _ = writeln!(s, "  transform alpha = ({})", list(&self.transform));
        let c = &self.certificate;
        let _ = writeln!(
            s,
            "CERTIFIED (rigorous re-check): sigma_bar {}, sigma_under {}, margin {}, gamma {}",
            numfmt::lower(c.sigma_bar),
            numfmt::upper(c.sigma_under),
            numfmt::lower(c.margin),
            c.gamma.map_or("-".to_string(), numfmt::upper)
        );
        for w in &self.warnings {
            let _ = writeln!(s, "WARNING: {}", w.message());
        }
        s
    }

    /// `source` (the spec as written) with the designed gains and the transform fixed; other
    /// fields are kept (comments are not: the file is rewritten from its values).
    pub fn spec_toml(&self, source: &str, origin: &str) -> Result<String, String> {
        let mut doc: toml::Table = toml::from_str(source).map_err(|e| e.to_string())?;
        let p = &self.spec.protocol;
        let arr =
            |v: &[f64]| toml::Value::Array(v.iter().map(|&x| toml::Value::Float(x)).collect());
        let protocol = doc
            .entry("protocol")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(t) = protocol.as_table_mut() {
            t.insert("leader_gains".into(), arr(&p.leader_gains));
            t.insert("delayed_gains".into(), arr(&p.delayed_gains));
            t.insert("instant_gains".into(), arr(&p.instant_gains));
        }
        let cert = doc
            .entry("certificate")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(t) = cert.as_table_mut() {
            t.insert("transform".into(), arr(&self.transform));
        }
        let body = toml::to_string(&doc).map_err(|e| e.to_string())?;
        Ok(format!(
            "# Written by `scalecert design --objective {}` from {origin}: gains and transform\n# designed; it certifies as is (margin >= {}).\n{body}",
            objective_name(self.objective),
            numfmt::lower(self.certificate.margin)
        ))
    }
}
