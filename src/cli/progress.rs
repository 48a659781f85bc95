//! Progress bars on a terminal: none with --json or when stderr is not a terminal.

use std::io::IsTerminal;

/// A progress bar on stderr, or nothing.
pub(super) struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    /// A bar of `len` units of work, labelled `what` (instances, simulations).
    pub(super) fn new(json: bool, len: usize, what: &str) -> Progress {
        Progress(shown(json).then(|| {
            let b = indicatif::ProgressBar::new(len as u64);
            b.set_message(what.to_string());
            b
        }))
    }

    /// A bar over the simulated time [0, horizon], with the time reached, the elapsed time
    /// and an estimate of what remains.
    pub(super) fn over_time(json: bool, horizon: f64) -> Progress {
        Progress(shown(json).then(|| {
            let b = indicatif::ProgressBar::new(TIME_UNITS);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:32} {msg} [{elapsed_precise}, about {eta} left]",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_message(format!("t = 0 of {horizon} s"));
            b
        }))
    }

    /// One unit done.
    pub(super) fn tick(&self) {
        if let Some(b) = &self.0 {
            b.inc(1);
        }
    }

    /// Simulated time t of `horizon` reached (a bar made by [`Progress::over_time`]).
    pub(super) fn reached(&self, t: f64, horizon: f64) {
        if let Some(b) = &self.0 {
            let done = (t / horizon).clamp(0.0, 1.0);
            b.set_position((done * TIME_UNITS as f64) as u64);
            b.set_message(format!("t = {t:.2} of {horizon} s"));
        }
    }

    pub(super) fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

/// The resolution of a bar over simulated time.
const TIME_UNITS: u64 = 1000;

fn shown(json: bool) -> bool {
    !json && std::io::stderr().is_terminal()
}
