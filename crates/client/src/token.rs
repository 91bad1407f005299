//! The bearer token `panda-stream` sends to a planning service that asks for one: from
//! `--token-file` (`PANDA_STREAM_TOKEN_FILE`), or from the `PANDA_STREAM_TOKEN` variable
//! (`panda-planner health` takes its own the same way).
//! There is no flag holding the token itself: a command line is visible to every user of
//! the robot's PC.
//!
//! # Behaviour
//!
//! The file holds the token alone (surrounding whitespace and a final newline are
//! ignored). A token must be RFC 6750's `b64token` (letters, digits, `-._~+/`, trailing
//! `=`); anything else is refused before any request, and no error shows the token.

use std::fmt;

/// The variable holding the token.
pub const TOKEN_VAR: &str = "PANDA_STREAM_TOKEN";

/// A token to send as `Authorization: Bearer <token>`; its `Debug` form hides it.
#[derive(Clone, PartialEq, Eq)]
pub struct BearerToken(String);

impl fmt::Debug for BearerToken {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("BearerToken(..)")
    }
}

impl BearerToken {
    /// A token from text; `source` names where it came from in the error.
    pub fn new(text: &str, source: &str) -> Result<Self, String> {
        let token = text.trim();
        let body = token.trim_end_matches('=');
        let valid = !body.is_empty()
            && body
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"-._~+/".contains(&b));
        if !valid {
            return Err(format!(
                "{source}: a bearer token is one word of letters, digits, - . _ ~ + / and trailing ="
            ));
        }
        Ok(BearerToken(token.to_string()))
    }

    /// The token of a `--token-file`.
    pub fn read_file(path: &str) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("--token-file: cannot read {path:?}: {e}"))?;
        Self::new(&text, &format!("--token-file {path:?}"))
    }

    /// The token of `PANDA_STREAM_TOKEN`, if it is set.
    pub fn from_env() -> Result<Option<Self>, String> {
        Self::from_var(TOKEN_VAR)
    }

    /// The token of the environment variable `name`, if it is set.
    pub fn from_var(name: &str) -> Result<Option<Self>, String> {
        match std::env::var(name) {
            Ok(text) => Self::new(&text, name).map(Some),
            Err(std::env::VarError::NotPresent) => Ok(None),
            Err(std::env::VarError::NotUnicode(_)) => Err(format!("{name} is not valid UTF-8")),
        }
    }

    /// The `Authorization` header's value.
    pub fn authorization(&self) -> String {
        format!("Bearer {}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_trimmed_and_sent_as_bearer() {
        let token = BearerToken::new(" lab-token.0123456789==\n", "t").unwrap();
        assert_eq!(token.authorization(), "Bearer lab-token.0123456789==");
        assert_eq!(format!("{token:?}"), "BearerToken(..)");
    }

    #[test]
    fn a_token_that_is_not_one_b64token_is_refused_without_showing_it() {
        for text in ["", "two words", "secret!value", "a=b"] {
            let error = BearerToken::new(text, "--token-file \"t\"").unwrap_err();
            assert!(
                error.starts_with("--token-file \"t\": a bearer token is one word"),
                "{error}"
            );
            if !text.is_empty() {
                assert!(!error.contains(text), "{error}");
            }
        }
    }
}
