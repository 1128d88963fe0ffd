//! The error type of clamp: bad input (a file, a config, a command-line word) is told
//! apart from everything else, and every bad-input error names where and what was
//! expected.

use std::fmt;
use std::path::Path;

/// Result alias used throughout clamp.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Where in an input a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Location {
    /// The input as a whole.
    Whole,
    /// A 1-based line of a text file.
    Line(usize),
    /// A 1-based line and a named column of a table.
    Cell {
        /// 1-based line number.
        line: usize,
        /// Column name from the header.
        column: String,
    },
    /// A field path, e.g. `obstacle[2].size` or `transitions[4].q`.
    Field(String),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Whole => Ok(()),
            Location::Line(l) => write!(f, ":{l}"),
            Location::Cell { line, column } => write!(f, ":{line}: column `{column}`"),
            Location::Field(p) => write!(f, ": field `{p}`"),
        }
    }
}

/// The class of a bad-input error, so that callers and tests can tell them apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InputKind {
    /// The file is empty or its first row is not a header.
    MissingHeader,
    /// Two columns of a header share a name.
    DuplicateColumn,
    /// The first column of a table is not `t`.
    TimeNotFirst,
    /// A cell or value is not a number.
    NotANumber,
    /// A number is NaN or infinite.
    NonFinite,
    /// A row has a different number of cells than the header.
    RaggedRow,
    /// Times are not strictly increasing.
    TimeNotIncreasing,
    /// A table has fewer rows than needed.
    TooFewRows,
    /// Dimensions disagree (between demos, between a prior and events, ...).
    DimensionMismatch,
    /// A size is zero, negative or otherwise out of range.
    InvalidSize,
    /// An obstacle shape that clamp does not know.
    UnknownShape,
    /// A covariance matrix is not symmetric positive definite.
    NotPositiveDefinite,
    /// A matrix or vector has the wrong number of rows or columns.
    WrongShape,
    /// A file's `format` is not the one expected.
    UnknownFormat,
    /// A file's `version` is not supported.
    UnsupportedVersion,
    /// A required field or column is missing.
    MissingField,
    /// A field that is not accepted.
    UnknownField,
    /// A value has the wrong type.
    WrongType,
    /// A value is of the right type but not allowed.
    InvalidValue,
    /// The text does not parse as the format (TOML, JSON, CSV syntax).
    Syntax,
    /// A plugin name that is not registered.
    UnknownPlugin,
    /// A parameter that the plugin does not accept.
    UnknownParameter,
    /// An input file that does not exist or cannot be read.
    Unreadable,
}

impl fmt::Display for InputKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            InputKind::MissingHeader => "missing header",
            InputKind::DuplicateColumn => "duplicated column",
            InputKind::TimeNotFirst => "time column not first",
            InputKind::NotANumber => "not a number",
            InputKind::NonFinite => "not a finite number",
            InputKind::RaggedRow => "ragged row",
            InputKind::TimeNotIncreasing => "time not strictly increasing",
            InputKind::TooFewRows => "too few rows",
            InputKind::DimensionMismatch => "dimension mismatch",
            InputKind::InvalidSize => "invalid size",
            InputKind::UnknownShape => "unknown shape",
            InputKind::NotPositiveDefinite => "not symmetric positive definite",
            InputKind::WrongShape => "wrong matrix size",
            InputKind::UnknownFormat => "unknown format",
            InputKind::UnsupportedVersion => "unsupported version",
            InputKind::MissingField => "missing field",
            InputKind::UnknownField => "unknown field",
            InputKind::WrongType => "wrong type",
            InputKind::InvalidValue => "invalid value",
            InputKind::Syntax => "syntax error",
            InputKind::UnknownPlugin => "unknown plugin",
            InputKind::UnknownParameter => "unknown parameter",
            InputKind::Unreadable => "cannot read",
        };
        f.write_str(s)
    }
}

/// A bad-input error: which input, where in it, what class of problem, and what was
/// expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// The file path, or a label such as `--learner` or `config` for inputs that are not
    /// files.
    pub origin: String,
    /// Where in the input.
    pub location: Location,
    /// The class of problem.
    pub kind: InputKind,
    /// What was found and what was expected.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}{}: {}: {}",
            self.origin, self.location, self.kind, self.message
        )
    }
}

/// The error type of clamp.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input: a file, a config or a command-line value that is wrong. Exit code 2.
    #[error("{0}")]
    Input(Box<InputError>),
    /// A file could not be written (reading failures are [`Error::Input`]).
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        message: String,
    },
    /// A numerical failure that is not the user's input (a factorisation that failed, ...).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A registry inconsistency, e.g. two plugins registered under the same name.
    #[error("plugin registry: {0}")]
    Registry(String),
}

impl Error {
    /// A bad-input error.
    pub fn input(
        origin: impl Into<String>,
        location: Location,
        kind: InputKind,
        message: impl Into<String>,
    ) -> Self {
        Error::Input(Box::new(InputError {
            origin: origin.into(),
            location,
            kind,
            message: message.into(),
        }))
    }

    /// A failure to read the input file `path`: bad input, naming the file.
    pub fn unreadable(path: &Path, err: &std::io::Error) -> Self {
        Error::input(
            path.display().to_string(),
            Location::Whole,
            InputKind::Unreadable,
            err.to_string(),
        )
    }

    /// A failure to write `path`, keeping only the operating system's message.
    pub fn io(path: &Path, err: &std::io::Error) -> Self {
        Error::Io {
            path: path.display().to_string(),
            message: err.to_string(),
        }
    }

    /// The bad-input details, if this is a bad-input error.
    pub fn as_input(&self) -> Option<&InputError> {
        match self {
            Error::Input(e) => Some(e),
            _ => None,
        }
    }

    /// The class of bad input, if this is a bad-input error.
    pub fn input_kind(&self) -> Option<InputKind> {
        self.as_input().map(|e| e.kind)
    }

    /// Whether the user's input is at fault (command-line exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Error::Input(_))
    }

    /// Replace the origin of a bad-input error (e.g. to name the file a text came from).
    pub fn with_origin(self, origin: impl Into<String>) -> Self {
        match self {
            Error::Input(mut e) => {
                e.origin = origin.into();
                Error::Input(e)
            }
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_origin_line_and_column() {
        let e = Error::input(
            "demo.csv",
            Location::Cell {
                line: 7,
                column: "x".into(),
            },
            InputKind::NonFinite,
            "found `NaN`, expected a finite number",
        );
        assert_eq!(
            e.to_string(),
            "demo.csv:7: column `x`: not a finite number: found `NaN`, expected a finite number"
        );
        assert!(e.is_bad_input());
        assert_eq!(e.input_kind(), Some(InputKind::NonFinite));
    }

    #[test]
    fn numerical_is_not_bad_input() {
        assert!(!Error::Numerical("x".into()).is_bad_input());
    }
}
