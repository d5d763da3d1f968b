//! Errors as values: every fallible call in cfree returns [`Result`], and the message names
//! what was wrong (the argument or field, and the value), so a command line or a Python caller
//! can show it as it is.

/// What went wrong, with enough context to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An argument had a value outside what the call accepts.
    #[error("invalid {what}: {why} (got {value})")]
    Invalid {
        /// The argument or field, e.g. `dim` or `lower[2]`.
        what: String,
        /// The offending value as the caller gave it.
        value: String,
        /// What the call expected instead.
        why: String,
    },
    /// A name (engine, sampler, metric, …) that cfree does not know.
    #[error("unknown {what} '{name}' (expected one of: {expected})")]
    UnknownName {
        /// What kind of name was looked up.
        what: String,
        /// The name given.
        name: String,
        /// The accepted names, comma separated.
        expected: String,
    },
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(what: impl Into<String>, value: impl std::fmt::Display, why: impl Into<String>) -> Self {
        Error::Invalid { what: what.into(), value: value.to_string(), why: why.into() }
    }
}

/// `Result` with cfree's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
