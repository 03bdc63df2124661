//! Formal verification of GRIT models: SMT-LIB2 for Z3, and a native exact verifier.

/// An error in verification.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// The solver could not be found, started, or answered unexpectedly.
    #[error("solver: {0}")]
    Solver(String),
    /// A proposition file does not parse.
    #[error("{path}:{line}: {message}")]
    Syntax {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
}
