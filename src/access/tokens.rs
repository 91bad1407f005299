//! The bearer tokens the service accepts, each with its scopes, and the lookup of a
//! presented token.
//!
//! # Behaviour
//!
//! A token table is read from text, one token a line: the token, then its scopes
//! comma-separated (`plan`, `read`, `probes`), blank lines and `#` comments ignored; in the
//! `PANDA_PLANNER_TOKENS` variable `;` also ends an entry. A token is 16 to 256 characters
//! of RFC 6750's `b64token` alphabet (letters, digits, `-._~+/`, trailing `=`). Errors name
//! the source and the line, never the token itself.
//!
//! Only SHA-256 digests are kept: the table's `Debug` form, a log line or a core dump holds no
//! usable token. A presented token is hashed and compared with every entry in constant time
//! (`subtle`), so the time an answer takes says nothing of how much of a token was right,
//! nor which entry matched.
//!
//! # Cost
//!
//! One SHA-256 of the presented token plus one 32-byte comparison per table entry: well
//! under a microsecond for a lab's handful of tokens.

use sha2::{Digest, Sha256};
use std::fmt;
use std::path::Path;
use subtle::{ConditionallySelectable, ConstantTimeEq};

/// Shortest accepted token: 16 characters of the `b64token` alphabet carry ~96 bits.
pub const MIN_TOKEN_CHARS: usize = 16;
/// Longest accepted token.
pub const MAX_TOKEN_CHARS: usize = 256;

/// What a token allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scope {
    /// `POST /v1/plan` and anything else that plans.
    Plan,
    /// The API's reads: maps, robot, course pairs, the OpenAPI document.
    Read,
    /// `/healthz`, `/readyz` and `/metrics` when `--protect-probes` is on.
    Probes,
}

impl Scope {
    pub const ALL: [Scope; 3] = [Scope::Plan, Scope::Read, Scope::Probes];

    pub fn as_str(self) -> &'static str {
        match self {
            Scope::Plan => "plan",
            Scope::Read => "read",
            Scope::Probes => "probes",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// A set of scopes.
#[derive(Clone, Copy, PartialEq, Eq, Default)]
pub struct Scopes(u8);

impl Scopes {
    pub fn contains(self, scope: Scope) -> bool {
        self.0 & scope.bit() != 0
    }

    fn insert(&mut self, scope: Scope) {
        self.0 |= scope.bit();
    }
}

impl fmt::Debug for Scopes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_set()
            .entries(
                Scope::ALL
                    .iter()
                    .filter(|s| self.contains(**s))
                    .map(|s| s.as_str()),
            )
            .finish()
    }
}

/// Which table entry a presented token matched: its position, for rate limiting and logs
/// (`token 3`), never the token.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TokenId(pub u32);

#[derive(Clone)]
struct Entry {
    digest: [u8; 32],
    scopes: Scopes,
}

/// The accepted tokens, as digests.
#[derive(Clone, Default)]
pub struct TokenTable {
    entries: Vec<Entry>,
}

impl fmt::Debug for TokenTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("TokenTable")
            .field("tokens", &self.entries.len())
            .field(
                "scopes",
                &self.entries.iter().map(|e| e.scopes).collect::<Vec<_>>(),
            )
            .finish()
    }
}

fn digest(token: &[u8]) -> [u8; 32] {
    Sha256::digest(token).into()
}

/// Whether `token` is made of RFC 6750's `b64token` characters.
pub fn is_b64token(token: &str) -> bool {
    let body = token.trim_end_matches('=');
    !body.is_empty()
        && body
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-._~+/".contains(&b))
}

impl TokenTable {
    /// Parses `text`; `source` names it in errors (`--tokens-file /etc/x`, line numbers
    /// follow). Entries end at a newline, and also at `;` when `semicolons` is set.
    pub fn parse(text: &str, source: &str, semicolons: bool) -> Result<Self, String> {
        let mut table = TokenTable::default();
        let entries = text
            .split(|c| c == '\n' || (semicolons && c == ';'))
            .enumerate();
        for (index, raw) in entries {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let unit = if semicolons { "entry" } else { "line" };
            let at = format!("{source}, {unit} {}", index + 1);
            let mut words = line.split_whitespace();
            let token = words.next().unwrap_or("");
            let scope_list = words.next().ok_or_else(|| {
                format!("{at}: expected `TOKEN SCOPE[,SCOPE...]`, found no scopes after the token")
            })?;
            if words.next().is_some() {
                return Err(format!(
                    "{at}: expected `TOKEN SCOPE[,SCOPE...]`, found more than two words (scopes are comma-separated, without spaces)"
                ));
            }
            let chars = token.chars().count();
            if !(MIN_TOKEN_CHARS..=MAX_TOKEN_CHARS).contains(&chars) {
                return Err(format!(
                    "{at}: a token must have {MIN_TOKEN_CHARS} to {MAX_TOKEN_CHARS} characters, this one has {chars}"
                ));
            }
            if !is_b64token(token) {
                return Err(format!(
                    "{at}: a token may hold only letters, digits, - . _ ~ + / and trailing ="
                ));
            }
            let mut scopes = Scopes::default();
            for name in scope_list.split(',') {
                let scope = Scope::ALL
                    .into_iter()
                    .find(|s| s.as_str() == name)
                    .ok_or_else(|| {
                        format!(
                            "{at}: unknown scope {name:?}; the scopes are plan, read and probes"
                        )
                    })?;
                scopes.insert(scope);
            }
            table.push(digest(token.as_bytes()), scopes, &at)?;
        }
        Ok(table)
    }

    /// Reads a tokens file (`--tokens-file`).
    pub fn read_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the tokens file {}: {e}", path.display()))?;
        Self::parse(&text, &format!("tokens file {}", path.display()), false)
    }

    fn push(&mut self, digest: [u8; 32], scopes: Scopes, at: &str) -> Result<(), String> {
        if self.entries.iter().any(|e| e.digest == digest) {
            return Err(format!("{at}: this token is listed twice"));
        }
        self.entries.push(Entry { digest, scopes });
        Ok(())
    }

    /// This table and `other`'s entries after it; a token in both is refused.
    pub fn merged(mut self, other: TokenTable, source: &str) -> Result<Self, String> {
        for entry in other.entries {
            self.push(entry.digest, entry.scopes, source)?;
        }
        Ok(self)
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// The entry `token` matches, and its scopes. Every entry is compared, in constant time.
    pub fn find(&self, token: &str) -> Option<(TokenId, Scopes)> {
        let presented = digest(token.as_bytes());
        let mut found = subtle::Choice::from(0);
        let mut index = 0u32;
        let mut scopes = 0u8;
        for (i, entry) in self.entries.iter().enumerate() {
            let same = entry.digest.ct_eq(&presented);
            index = u32::conditional_select(&index, &(i as u32), same);
            scopes = u8::conditional_select(&scopes, &entry.scopes.0, same);
            found |= same;
        }
        bool::from(found).then_some((TokenId(index), Scopes(scopes)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLANNER: &str = "planner-0123456789abcdef";
    const VIEWER: &str = "viewer-0123456789abcdef=";

    #[test]
    fn entries_carry_their_scopes_and_comments_and_blank_lines_are_skipped() {
        let text = format!("# lab tokens\n\n{PLANNER} plan,read  # the robot PC\n{VIEWER} read\n");
        let table = TokenTable::parse(&text, "test", false).unwrap();
        assert_eq!(table.len(), 2);
        let (id, scopes) = table.find(PLANNER).unwrap();
        assert_eq!(id, TokenId(0));
        assert!(scopes.contains(Scope::Plan) && scopes.contains(Scope::Read));
        assert!(!scopes.contains(Scope::Probes));
        let (id, scopes) = table.find(VIEWER).unwrap();
        assert_eq!(id, TokenId(1));
        assert!(scopes.contains(Scope::Read) && !scopes.contains(Scope::Plan));
        assert_eq!(table.find("planner-0123456789abcdeF"), None);
        assert_eq!(table.find(""), None);
    }

    #[test]
    fn semicolons_end_entries_only_where_allowed() {
        let text = format!("{PLANNER} plan;{VIEWER} read");
        assert_eq!(TokenTable::parse(&text, "env", true).unwrap().len(), 2);
        assert!(TokenTable::parse(&text, "file", false).is_err());
    }

    #[test]
    fn bad_entries_are_refused_naming_the_entry_and_the_rule_but_never_the_token() {
        for (text, rule) in [
            (PLANNER.to_string(), "found no scopes"),
            (format!("{PLANNER} plan read"), "more than two words"),
            (
                "short-token plan".to_string(),
                "16 to 256 characters, this one has 11",
            ),
            (format!("{PLANNER}! plan"), "may hold only letters"),
            (format!("{PLANNER} plan,write"), "unknown scope \"write\""),
            (format!("{PLANNER} plan\n{PLANNER} read"), "listed twice"),
        ] {
            let error = TokenTable::parse(&text, "tokens file t", false).unwrap_err();
            assert!(error.starts_with("tokens file t, line "), "{error}");
            assert!(error.contains(rule), "{text}: {error}");
            assert!(
                !error.contains(PLANNER),
                "the error shows the token: {error}"
            );
        }
    }

    #[test]
    fn the_debug_form_holds_no_token() {
        let table = TokenTable::parse(&format!("{PLANNER} plan"), "t", false).unwrap();
        let shown = format!("{table:?}");
        assert!(!shown.contains(PLANNER), "{shown}");
        assert!(shown.contains("tokens: 1"), "{shown}");
    }

    #[test]
    fn a_token_in_both_sources_is_refused() {
        let file = TokenTable::parse(&format!("{PLANNER} plan"), "f", false).unwrap();
        let env = TokenTable::parse(&format!("{PLANNER} read"), "env", true).unwrap();
        let error = file.merged(env, "PANDA_PLANNER_TOKENS").unwrap_err();
        assert!(error.contains("listed twice"), "{error}");
    }
}
