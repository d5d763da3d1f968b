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
        Error::Invalid { what: what.into(), value: short_number(value.to_string()), why: why.into() }
    }
}

/// A number whose plain decimal form is long (1e308 prints as 309 digits, 1e-300 as 302)
/// shown in exponent form instead; any other value as it is.
fn short_number(v: String) -> String {
    if v.len() > 21 {
        if let Ok(x) = v.parse::<f64>() {
            return format!("{x:e}");
        }
    }
    v
}

/// `Result` with cfree's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    #[test]
    fn long_numbers_print_in_exponent_form() {
        let e = super::Error::invalid("time limit", 1e308, "too long").to_string();
        assert!(e.contains("got 1e308") && e.len() < 60, "{e}");
        let e = super::Error::invalid("x", 1e-300, "too small").to_string();
        assert!(e.contains("1e-300"), "{e}");
        let e = super::Error::invalid("id", u64::MAX, "unknown").to_string();
        assert!(e.contains("18446744073709551615"), "{e}");
        assert!(super::Error::invalid("x", 0.25, "").to_string().contains("0.25"));
    }
}
