//! Standard output, written through one handle. A reader that goes away (`scalecert certify
//! SPEC | head -1`) ends the command quietly with exit code 0, as ripgrep does; any other
//! failure to write is reported.

use anyhow::Result;
use serde_json::Value;
use std::io::Write;

/// Standard output was closed by its reader: the command stops, exit code 0, no message.
#[derive(Debug)]
pub(super) struct Closed;

impl std::fmt::Display for Closed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed")
    }
}
impl std::error::Error for Closed {}

/// Write `text` to standard output and flush it.
pub(super) fn write(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::BrokenPipe => anyhow::Error::new(Closed),
            _ => super::input_error(format!("cannot write to standard output: {e}")),
        })
}

/// The text `--json` prints: `v` pretty-printed and a line break.
pub(super) fn json_text(v: &Value) -> Result<String> {
    Ok(format!("{}\n", serde_json::to_string_pretty(v)?))
}

/// Print `v` as `--json` does.
pub(super) fn json(v: &Value) -> Result<()> {
    write(&json_text(v)?)
}
