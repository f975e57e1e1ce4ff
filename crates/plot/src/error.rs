//! Errors of the plot crate. A figure that cannot be drawn because the data are missing is not an
//! error of the caller's making only when the file is unreadable or malformed; a directory with
//! nothing to draw is reported as [`PlotError::NothingToPlot`].

use std::path::{Path, PathBuf};

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An input file is malformed.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line or key where known.
        message: String,
    },
    /// The data cannot make this figure (e.g. a history without the needed columns).
    #[error("cannot draw {figure}: {message}")]
    Data {
        /// The figure.
        figure: String,
        /// Why.
        message: String,
    },
    /// The directory holds none of `history.csv`, `boundaries.json`, `study.json`.
    #[error("{0}: nothing to plot (no history.csv, boundaries.json or study.json, nor sub-directories with history.csv)")]
    NothingToPlot(PathBuf),
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Draw(String),
}

impl PlotError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> PlotError {
        PlotError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A parse error on `path`.
    pub fn parse(path: &Path, message: impl Into<String>) -> PlotError {
        PlotError::Parse {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    /// The data cannot make `figure`.
    pub fn data(figure: &str, message: impl Into<String>) -> PlotError {
        PlotError::Data {
            figure: figure.to_string(),
            message: message.into(),
        }
    }
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for PlotError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}
