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

impl Classify for Diagnostics {
    fn fault(&self) -> Fault {
        Fault::Input
    }
}

impl Classify for OverrideSyntaxError {
    fn fault(&self) -> Fault {
        Fault::Input
    }
}

/// Too many agents, or none: the topology asked for is the problem.
impl Classify for NetworkError {
    fn fault(&self) -> Fault {
        Fault::Input
    }
}

/// A coupling whose slopes cannot be bounded, a transform of the wrong length.
impl Classify for CertifyError {
    fn fault(&self) -> Fault {
        Fault::Input
    }
}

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

/// The spec was validated before the simulation started: a model or integrator failure is
/// ours.
impl Classify for RunError {
    fn fault(&self) -> Fault {
        Fault::Internal
    }
}

impl Classify for SweepError {
    fn fault(&self) -> Fault {
        match self {
            SweepError::NotCircles | SweepError::Empty => Fault::Input,
            SweepError::Network(e) => e.fault(),
            SweepError::Run { source, .. } => source.fault(),
        }
    }
}

/// Not a family of circles, too many circles, an instance that cannot be built.
impl Classify for CheckError {
    fn fault(&self) -> Fault {
        Fault::Input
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

/// Figures, templates and typesetting work on computed results only.
#[cfg(feature = "report")]
impl Classify for crate::report::RenderError {
    fn fault(&self) -> Fault {
        Fault::Internal
    }
}
