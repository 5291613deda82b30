//! What a check can fail with ([`CheckError`]): a scene it runs (the
//! scene layer's [`RunError`], its message unchanged), or its own
//! computation (a fit, a measurement, a panic inside it).

use latcon_scene::run::RunError;

/// A failed check.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// A scene the check runs failed.
    #[error("{0}")]
    Run(#[from] RunError),
    /// The check's own computation failed.
    #[error("{0}")]
    Compute(String),
}

impl From<String> for CheckError {
    fn from(message: String) -> Self {
        CheckError::Compute(message)
    }
}

impl From<&str> for CheckError {
    fn from(message: &str) -> Self {
        CheckError::Compute(message.to_string())
    }
}

/// Callers that report errors as text take the message.
impl From<CheckError> for String {
    fn from(e: CheckError) -> String {
        e.to_string()
    }
}
