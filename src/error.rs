//! The library's error type.
//!
//! Every error that can reach a user names the file (when there is one) and
//! the reason. The CLI maps [`Error::is_bad_input`] to exit code 2 and
//! everything else to exit code 1.

use std::path::PathBuf;

/// A problem with the contents of a raw-aspect-data (labels) document,
/// located by the JSON field and index where it was found.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct LabelsError {
    /// Where in the document, e.g. `sites[17][2]` or `objects[1].features`.
    pub field: String,
    /// What is wrong there.
    pub reason: String,
}

impl LabelsError {
    /// A labels error at `field`.
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        LabelsError {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// The library's error type.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A labels file that does not hold valid raw aspect data.
    #[error("{}: {source}", path.display())]
    Labels {
        /// The file.
        path: PathBuf,
        /// Field, index and reason.
        #[source]
        source: LabelsError,
    },
    /// Raw aspect data (not from a file) that is not valid.
    #[error("invalid raw aspect data: {0}")]
    InvalidData(#[from] LabelsError),
    /// Any other input file that cannot be used (image, mesh, AAG JSON, ...).
    #[error("{}: {reason}", path.display())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
    /// A parameter outside its meaningful range (e.g. Θp < Θmin).
    #[error("invalid parameter {name}: {reason}")]
    Config {
        /// The parameter's name as the CLI spells it.
        name: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// Drawing a figure failed (a plotting backend error: a bug, not input).
    #[error("drawing {what}: {reason}")]
    Render {
        /// The figure.
        what: String,
        /// The backend's reason.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// True when the error is the user's input or environment (exit code
    /// 2), false when it is a failure of the program (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Labels { .. }
            | Error::InvalidData(_)
            | Error::BadFile { .. }
            | Error::Config { .. } => true,
            Error::Render { .. } => false,
            // Paths, permissions, full or read-only disks, name lengths,
            // symbolic-link loops: the user's environment. Only the kinds
            // that mean the program itself failed are internal.
            Error::Io { source, .. } => !matches!(
                source.kind(),
                std::io::ErrorKind::Other
                    | std::io::ErrorKind::OutOfMemory
                    | std::io::ErrorKind::Interrupted
                    | std::io::ErrorKind::WouldBlock
                    | std::io::ErrorKind::Unsupported
            ),
        }
    }

    /// A `BadFile` error.
    pub fn bad_file(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::BadFile {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// An `Io` error.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_errors_are_bad_input_and_program_errors_are_not() {
        use std::io::ErrorKind as K;
        for k in [
            K::NotFound,
            K::PermissionDenied,
            K::AlreadyExists,
            K::NotADirectory,
            K::IsADirectory,
            K::ReadOnlyFilesystem,
            K::StorageFull,
            K::QuotaExceeded,
            K::InvalidFilename,
        ] {
            assert!(
                Error::io("p", std::io::Error::from(k)).is_bad_input(),
                "{k:?}"
            );
        }
        for k in [K::OutOfMemory, K::Other, K::Unsupported] {
            assert!(
                !Error::io("p", std::io::Error::from(k)).is_bad_input(),
                "{k:?}"
            );
        }
    }
}
