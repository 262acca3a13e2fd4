//! What the analysis cannot read: anything in a module it does not
//! understand is refused with a message, never guessed at.

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{0}")]
    Unsupported(String),
}
