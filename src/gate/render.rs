//! `check`'s human text and its JUnit XML, from a [`CheckRun`].

use super::check::CheckRun;
use super::outcome::{FailureType, Outcome, Status};
use crate::numfmt::{self, Rounding};
use serde_json::Value;
use std::fmt::Write as _;

impl CheckRun {
    /// Human text: one line per instance, then every failure with its numbers.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}: check over {}", self.name, self.scope());
        let c = &self.certificate;
        // sigma_bar is a lower bound and prints rounded down, sigma_under rounded up.
        let number = |k: &str, dir: Rounding| {
            c.get(k)
                .and_then(Value::as_f64)
                .map_or("-".into(), |x| numfmt::format(x, numfmt::TEXT_DIGITS, dir))
        };
        if c.get("certified").and_then(Value::as_bool) == Some(true) {
            let _ = writeln!(
                s,
                "  certificate ({}): CERTIFIED, sigma_bar >= {}, sigma_under <= {}",
                if c.get("uniform_in_n").and_then(Value::as_bool) == Some(true) {
                    "every number of agents"
                } else {
                    "this network"
                },
                number("sigma_bar", Rounding::Down),
                number("sigma_under", Rounding::Up)
            );
        } else {
            let why = c
                .pointer("/verdict/message")
                .or_else(|| c.pointer("/verdict/reason"))
                .and_then(Value::as_str)
                .unwrap_or("");
            let _ = writeln!(s, "  certificate: NOT CERTIFIED: {why}");
        }
        let mark = |o: &Outcome| match o.status {
            Status::Passed if o.flagged => "flag",
            Status::Passed => "pass",
            Status::Failed => "FAIL",
            Status::Skipped => "skip",
        };
        let _ = writeln!(
            s,
            "  {:<26} {:<12} {:<8} {:<9} {:<13} growth",
            "instance", "certificate", "uniform", "bound (5)", "amplification"
        );
        for i in &self.instances {
            let m: Vec<&str> = i.outcomes.iter().map(mark).collect();
            let get = |k: usize| m.get(k).copied().unwrap_or("-");
            let _ = writeln!(
                s,
                "  {:<26} {:<12} {:<8} {:<9} {:<13} {}",
                i.label(),
                get(0),
                get(1),
                get(2),
                get(3),
                get(4)
            );
        }
        if let Some((o, _)) = &self.family {
            let _ = writeln!(
                s,
                "  family ({}): non-amplification {}",
                self.scope(),
                mark(o)
            );
        }
        for i in &self.instances {
            for o in i.outcomes.iter().filter(|o| o.flagged) {
                let _ = writeln!(
                    s,
                    "FLAGGED {}: {}: {}",
                    i.label(),
                    o.check.name(),
                    o.message
                );
            }
        }
        for i in &self.instances {
            for o in i.outcomes.iter().filter(|o| o.status == Status::Failed) {
                let _ = writeln!(s, "FAIL {}: {}: {}", i.label(), o.check.name(), o.message);
            }
        }
        if let Some((o, _)) = self
            .family
            .as_ref()
            .filter(|f| f.0.status == Status::Failed)
        {
            let _ = writeln!(
                s,
                "FAIL family ({}): {}: {}",
                self.scope(),
                o.check.name(),
                o.message
            );
        }
        let (tests, failures, skipped) = self.counts();
        let _ = writeln!(
            s,
            "{}: {tests} checks, {failures} failed, {skipped} skipped",
            if failures == 0 {
                "CHECK PASSED"
            } else {
                "CHECK FAILED"
            }
        );
        s
    }

    /// JUnit XML: one testsuite per instance (and one for the family), one testcase per
    /// check. No timestamps or durations, so the file is the same on every run.
    pub fn junit(&self) -> String {
        let (tests, failures, skipped) = self.counts();
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            x,
            "<testsuites name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\">",
            xml(&format!("scalecert check: {}", self.name))
        );
        let suite = |x: &mut String, label: &str, class: &str, outcomes: &[&Outcome]| {
            let f = outcomes
                .iter()
                .filter(|o| o.status == Status::Failed)
                .count();
            let sk = outcomes
                .iter()
                .filter(|o| o.status == Status::Skipped)
                .count();
            let _ = writeln!(
                x,
                "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\" errors=\"0\" skipped=\"{sk}\">",
                xml(&format!("{}: {label}", self.name)),
                outcomes.len()
            );
            for o in outcomes {
                let _ = write!(
                    x,
                    "    <testcase name=\"{}\" classname=\"{}\">",
                    xml(o.check.name()),
                    xml(class)
                );
                match o.status {
                    Status::Passed => {
                        let _ = write!(x, "<system-out>{}</system-out>", xml(&o.message));
                    }
                    Status::Failed => {
                        let _ = write!(
                            x,
                            "<failure message=\"{}\" type=\"{}\">{}</failure>",
                            xml(&o.message),
                            xml(o.failure.map_or("", FailureType::name)),
                            xml(&format!("{label}: {}: {}", o.check.name(), o.message))
                        );
                    }
                    Status::Skipped => {
                        let _ = write!(x, "<skipped message=\"{}\"/>", xml(&o.message));
                    }
                }
                x.push_str("</testcase>\n");
            }
            x.push_str("  </testsuite>\n");
        };
        for i in &self.instances {
            let class = match i.sizing {
                Some(z) => format!("{}.{}_{}", self.name, z.name(), i.size),
                None => format!("{}.network", self.name),
            };
            let outcomes: Vec<&Outcome> = i.outcomes.iter().collect();
            suite(&mut x, &i.label(), &class, &outcomes);
        }
        if let Some((o, _)) = &self.family {
            let label = format!("family ({})", self.scope());
            suite(&mut x, &label, &format!("{}.family", self.name), &[o]);
        }
        x.push_str("</testsuites>\n");
        x
    }
}

/// Escape text for XML attributes and content; characters XML 1.0 cannot hold become U+FFFD.
fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' | '\r' => {
                let _ = write!(out, "&#{};", c as u32);
            }
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_escapes_markup_and_drops_what_xml_cannot_hold() {
        assert_eq!(
            xml("a<b & \"c\" 'd'>\n\u{1}"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;&#10;\u{FFFD}"
        );
    }
}
