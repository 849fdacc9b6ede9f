//! The one error type of this crate: every variant names the file and, where it has one, the place.

use std::path::PathBuf;

/// Why a cloud or adjacency file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CloudError {
    #[error("cannot open {}: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A malformed line or record; `line` counts from 1 (for binary files it is the record number).
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    Format { path: PathBuf, message: String },
    #[error("{}: no {what} field named {wanted}; the file has: {available}", path.display())]
    MissingField {
        path: PathBuf,
        what: &'static str,
        wanted: String,
        available: String,
    },
    #[error("{}: the adjacency matrix is not square: {rows} rows of spaces but {cols} columns", path.display())]
    NotSquare {
        path: PathBuf,
        rows: usize,
        cols: usize,
    },
}
