//! The one error every constructor and query returns: which argument, and why.
use crate::real::Real;
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub struct InvalidArgument {
    pub argument: String,
    pub reason: String,
}

impl InvalidArgument {
    pub fn new(argument: impl Into<String>, reason: impl Into<String>) -> Self {
        InvalidArgument {
            argument: argument.into(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for InvalidArgument {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} {}", self.argument, self.reason)
    }
}

impl std::error::Error for InvalidArgument {}

pub type Result<T> = std::result::Result<T, InvalidArgument>;

/// `value` itself if finite, or an error naming it (a NaN or an infinity
/// would otherwise travel silently into every formula).
pub fn require_finite(value: Real, name: &str) -> Result<Real> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(InvalidArgument::new(
            name,
            format!("must be finite, got {value}"),
        ))
    }
}
