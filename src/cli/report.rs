//! `scalecert report SPEC --out DIR`: compute, draw and typeset everything in memory, then
//! write the directory atomically: into a staging directory beside DIR, swapped in by rename,
//! so DIR is either the old report or the complete new one, never half-written.

use super::args::ReportArgs;
use super::{
    fail, input_error, load_spec_and_source, parent_dir, sibling, stdout, EXIT_FAIL, EXIT_OK,
};
use anyhow::Result;
use scalecert::report::{self, OutputFile, Provenance};
use std::io::IsTerminal;
use std::path::Path;

/// Quote `s` for a POSIX shell when it needs it.
fn shell_quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The command that regenerates the report, as the user would type it.
fn command_line(a: &ReportArgs) -> String {
    let mut parts = vec![
        "scalecert".to_string(),
        "report".to_string(),
        shell_quote(&a.input.spec.display().to_string()),
        "--out".to_string(),
        shell_quote(&a.out.display().to_string()),
    ];
    for s in &a.input.set {
        parts.push("--set".into());
        parts.push(shell_quote(&s.written));
    }
    parts.join(" ")
}

pub(super) fn run(a: ReportArgs) -> Result<u8> {
    check_target(&a.out)?;
    let (spec, source) = load_spec_and_source(&a.input.spec, &a.input.overrides())?;
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(report::STAGES.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:24} {pos}/{len} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let progress = |stage: usize| {
        if let Some(b) = &bar {
            b.set_position(stage as u64);
            b.set_message(report::STAGES[stage]);
        }
    };
    let analysis = report::analyse(spec, &progress).map_err(fail)?;
    progress(report::STAGES.len() - 1);
    let prov = Provenance {
        spec_source: source,
        spec_path: a.input.spec.display().to_string(),
        command: command_line(&a),
    };
    let files = report::render(&analysis, &prov).map_err(fail)?;
    write_dir(&a.out, &files)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let cert = &analysis.cert;
    stdout::write(&format!(
        "{}\n  {}: report in {} ({} files)\n",
        analysis.spec.name,
        if cert.certified() {
            "certified"
        } else {
            "NOT certified"
        },
        a.out.display(),
        files.len()
    ))?;
    let ok = cert.certified() && matches!(&analysis.sim.eq5, Ok(b) if b.holds);
    Ok(if ok { EXIT_OK } else { EXIT_FAIL })
}

/// Files a previous report leaves; a non-empty DIR without them is not ours to replace.
const MARKERS: [&str; 2] = ["index.html", "certificate.json"];

fn check_target(out: &Path) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(input_error(format!(
            "--out `{}` is a file; give a directory (new, empty, or an earlier report)",
            out.display()
        )));
    }
    if out.is_dir() {
        let empty = std::fs::read_dir(out)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        let ours = MARKERS.iter().all(|m| out.join(m).is_file());
        if !empty && !ours {
            return Err(input_error(format!(
                "--out `{}` is a non-empty directory that holds no scalecert report; \
                 give a new or empty directory (an earlier report directory is replaced)",
                out.display()
            )));
        }
    }
    Ok(())
}

/// Write `files` under `out`, replacing an earlier report atomically.
fn write_dir(out: &Path, files: &[OutputFile]) -> Result<()> {
    let staging = sibling(out, "tmp");
    // Errors name the report directory; the staging directory's own name means nothing to
    // the user.
    let cannot = |what: &str, p: &Path, e: std::io::Error| {
        let place = if p == staging {
            "a staging directory beside it".to_string()
        } else if let Ok(rel) = p.strip_prefix(&staging) {
            format!("`{}` in it", rel.display())
        } else {
            format!("`{}`", p.display())
        };
        input_error(format!(
            "cannot write the report to `{}`: cannot {what} {place}: {e}",
            out.display()
        ))
    };
    let parent = parent_dir(out);
    std::fs::create_dir_all(parent).map_err(|e| cannot("create directory", parent, e))?;
    let _ = std::fs::remove_dir_all(&staging);
    let result = (|| -> Result<()> {
        std::fs::create_dir_all(&staging).map_err(|e| cannot("create directory", &staging, e))?;
        for f in files {
            let p = staging.join(&f.path);
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|e| cannot("create directory", d, e))?;
            }
            std::fs::write(&p, &f.bytes).map_err(|e| cannot("write", &p, e))?;
        }
        if out.exists() {
            let old = sibling(out, "old");
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(out, &old).map_err(|e| cannot("replace", out, e))?;
            if let Err(e) = std::fs::rename(&staging, out) {
                let _ = std::fs::rename(&old, out);
                return Err(cannot("replace", out, e));
            }
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&staging, out).map_err(|e| cannot("write", out, e))?;
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    result
}
