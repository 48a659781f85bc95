//! Whose fault an error is: the caller's input, or ours. Every error type the entry points
//! return says which ([`Classify`]), so a caller can tell "fix your spec" from "please report
//! this bug" without matching on messages. The command line maps [`Fault::Input`] to exit
//! code 2 and [`Fault::Internal`] to exit code 3.
//!
//! ```
//! use scalecert::error::{Classify, Fault};
//!
//! let seed = include_str!("../examples/seed.toml");
//! let source = seed.replace("delay = 0.33", "delay = -0.3");
//! let bad = scalecert::spec::parse(&source, "seed.toml", &[]).unwrap_err();
//! assert_eq!(bad.fault(), Fault::Input);
//! assert!(bad.to_string().contains("protocol.delay must be >= 0"));
//! ```

use crate::certify::CertifyError;
use crate::design::DesignError;
use crate::gate::CheckError;
use crate::network::NetworkError;
use crate::sim::{RunError, SweepError};
use crate::spec::{Diagnostics, OverrideSyntaxError};

/// Whose fault an error is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// The input (a spec, an option, a file) is invalid or asks for what cannot be done;
    /// changing the input is the remedy.
    Input,
    /// A computation that should succeed on valid input failed: a bug to report.
    Internal,
}

/// An error that knows whose fault it is.
pub trait Classify: std::error::Error {
    /// Whose fault this error is.
    fn fault(&self) -> Fault;
}

/// `impl Classify` for error types that are always the same fault.
macro_rules! always {
    ($fault:expr => $($t:ty),+) => {
        $(impl Classify for $t {
            fn fault(&self) -> Fault {
                $fault
            }
        })+
    };
}

// A spec's diagnostics and an override's syntax; too many agents or none; a coupling whose
// slopes cannot be bounded or a transform of the wrong length; a check on what is not a
// family of circles, or on too many circles.
always!(Fault::Input => Diagnostics, OverrideSyntaxError, NetworkError, CertifyError, CheckError);
// The spec was validated before a simulation starts: a model or integrator failure is ours.
always!(Fault::Internal => RunError);
// Figures, templates and typesetting work on computed results only.
#[cfg(feature = "report")]
always!(Fault::Internal => crate::report::RenderError);

/// The design settings contradict each other, or no design exists (the command line reports
/// [`DesignError::Infeasible`] and [`DesignError::Obstructed`] as a verdict, exit code 1);
/// a found design that does not certify is ours.
impl Classify for DesignError {
    fn fault(&self) -> Fault {
        match self {
            DesignError::Input(_)
            | DesignError::Certify(_)
            | DesignError::Infeasible { .. }
            | DesignError::Obstructed(_) => Fault::Input,
            DesignError::NotCertified { .. } => Fault::Internal,
        }
    }
}

impl Classify for SweepError {
    fn fault(&self) -> Fault {
        match self {
            SweepError::NotAFamily(_)
            | SweepError::WrongSizing { .. }
            | SweepError::BadSize { .. }
            | SweepError::Empty => Fault::Input,
            SweepError::Network(e) => e.fault(),
            SweepError::Run { source, .. } => source.fault(),
        }
    }
}

#[cfg(feature = "report")]
impl Classify for crate::report::AnalysisError {
    fn fault(&self) -> Fault {
        match self {
            crate::report::AnalysisError::Input(_) => Fault::Input,
            crate::report::AnalysisError::Internal(_) => Fault::Internal,
        }
    }
}
