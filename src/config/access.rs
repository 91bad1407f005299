//! The access settings of `serve`: bearer tokens, whether the probes need one, and the
//! per-client rate limit. All off by default.
//!
//! Tokens come from `--tokens-file` / `PANDA_PLANNER_TOKENS_FILE` and from the
//! `PANDA_PLANNER_TOKENS` variable (read by [`AccessConfig::with_env_tokens`]); there is no
//! flag carrying tokens themselves, since a command line is visible to every user of the
//! machine. The file is read and checked when the flags are parsed, so a bad entry stops
//! the start with its line and the rule broken.

use crate::access::rate_limit::RequestsPerSecond;
use crate::access::tokens::TokenTable;
use clap::Args;
use std::path::Path;

/// The variable holding tokens inline, entries separated by newlines or `;`.
pub const TOKENS_VAR: &str = "PANDA_PLANNER_TOKENS";

#[derive(Debug, Clone, Default, Args)]
pub struct AccessConfig {
    /// Bearer tokens the service accepts, one a line: `TOKEN SCOPE[,SCOPE...]` with scopes
    /// `plan`, `read` and `probes`; `#` starts a comment. With any token (here or in
    /// PANDA_PLANNER_TOKENS) every API request needs one.
    #[arg(long, env = "PANDA_PLANNER_TOKENS_FILE", value_name = "FILE",
          value_parser = |path: &str| TokenTable::read_file(Path::new(path)))]
    pub tokens_file: Option<TokenTable>,
    /// Tokens from the `PANDA_PLANNER_TOKENS` variable (no flag: see the module doc).
    #[arg(skip)]
    env_tokens: Option<TokenTable>,
    /// Make `/healthz`, `/readyz` and `/metrics` need a token with the `probes` scope
    /// (when tokens are configured); they are open otherwise.
    #[arg(long, env = "PANDA_PLANNER_PROTECT_PROBES")]
    pub protect_probes: bool,
    /// Requests per second each client may make (bursts of as many), per bearer token or
    /// else per client IP address; beyond it the answer is 429 with Retry-After. Off
    /// unless set. The dashboard's files and the probes are not limited.
    #[arg(long, env = "PANDA_PLANNER_RATE_LIMIT", value_name = "RPS")]
    pub rate_limit: Option<RequestsPerSecond>,
}

impl AccessConfig {
    /// This configuration with the tokens of `PANDA_PLANNER_TOKENS`, if it is set.
    pub fn with_env_tokens(self) -> Result<Self, String> {
        match std::env::var(TOKENS_VAR) {
            Ok(text) => self.with_tokens_text(&text),
            Err(std::env::VarError::NotPresent) => Ok(self),
            Err(std::env::VarError::NotUnicode(_)) => {
                Err(format!("{TOKENS_VAR} is not valid UTF-8"))
            }
        }
    }

    /// This configuration with the tokens of a `PANDA_PLANNER_TOKENS` value (replacing any
    /// earlier ones); a token also in the file is refused.
    pub fn with_tokens_text(mut self, text: &str) -> Result<Self, String> {
        let env = TokenTable::parse(text, TOKENS_VAR, true)?;
        self.file_tokens().merged(env.clone(), TOKENS_VAR)?;
        self.env_tokens = Some(env);
        Ok(self)
    }

    fn file_tokens(&self) -> TokenTable {
        self.tokens_file.clone().unwrap_or_default()
    }

    /// Every accepted token: the file's, then the variable's.
    pub fn tokens(&self) -> TokenTable {
        match &self.env_tokens {
            Some(env) => self
                .file_tokens()
                .merged(env.clone(), TOKENS_VAR)
                .expect("with_tokens_text refused a token in both sources"),
            None => self.file_tokens(),
        }
    }
}
