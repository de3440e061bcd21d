//! The one error type of the crate.
//!
//! In: every way a call can go wrong, from a malformed table to an axiom's own error. Out:
//! the message that reaches Lua, always reading `golog: ...` (SPEC §11). Invariant: the
//! `Display` text of every variant starts with `golog: `; the API edge adds the caller's
//! position and nothing else.

use std::fmt;

/// Why a call failed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A malformed input found before the search starts, at a path such as `program[2][3]`.
    Static { path: String, message: String },
    /// A bad argument to a module function, in lauxlib's words (`bad argument #1 to 'Do' ...`).
    Argument(String),
    /// A fluent value of the wrong shape, met when the search needed it.
    Value(String),
    /// An error raised inside an axiom, with the call it came from (`turnoff.Poss(3)`).
    Axiom { origin: String, message: String },
    /// An order comparison between terms Lua cannot order, at a formula's path.
    Compare { path: String, message: String },
    /// The search reached one primitive action more than `max_steps` allows.
    StepsExhausted { path: String, limit: u64 },
    /// A procedure call would nest deeper than `max_depth`.
    DepthExceeded { path: String, limit: u64 },
    /// `Do`, `solutions` or an iterator was called while an axiom runs (SPEC §15 rule 23).
    InsideAxiom,
    /// Lua ran out of memory (its allocator failed, or a memory limit was reached).
    OutOfMemory,
    /// Lua's C stack or stack limit was reached inside one of our Lua calls: axioms, helpers
    /// and metamethods nested too deeply (an axiom's own overflow is an `Axiom` error).
    StackOverflow,
    /// The host failed underneath us (a broken metamethod in `env`, a state gone).
    Host(String),
}

impl Error {
    /// A static error at `path`.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Static {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Static { path, message } => write!(f, "golog: {path}: {message}"),
            Error::Argument(message) | Error::Value(message) => write!(f, "golog: {message}"),
            Error::Axiom { origin, message } => write!(f, "golog: {origin}: {message}"),
            Error::Compare { path, message } => write!(f, "golog: {path}: {message}"),
            Error::StepsExhausted { path, limit } => {
                write!(f, "golog: {path}: max_steps ({limit}) exhausted")
            }
            Error::DepthExceeded { path, limit } => {
                write!(f, "golog: {path}: max_depth ({limit}) exceeded")
            }
            Error::InsideAxiom => write!(f, "golog: Do called from inside an axiom"),
            Error::OutOfMemory => write!(f, "golog: not enough memory"),
            Error::StackOverflow => write!(f, "golog: stack overflow (calls nested too deeply)"),
            Error::Host(message) => write!(f, "golog: internal error: {message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
