//! The scene's errors: bad input, named by its file (and where known its
//! line and key), or a parameter out of range. The renderer's error
//! (`waterline::Error`) takes each as the variant of the same name.

use std::path::PathBuf;

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
    #[error("{0}")]
    InvalidParameter(String),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Input { path: path.into(), message: message.into() }
    }

    /// The command's exit status: 1, bad input (docs/commands.md, "Exit
    /// status").
    pub fn exit_code(&self) -> u8 {
        1
    }
}
