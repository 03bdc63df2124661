//! The crate's error type: one enum that wraps each stage's own typed error.
//!
//! Every stage (`sumo`, `map`, `data`, ...) defines its own `thiserror` enum; this enum wraps
//! them so that callers that span several stages can use `?` throughout. The CLI turns it into
//! a message at the edge.

use std::path::PathBuf;

/// Any error of the library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error from SUMO or the libsumo shim.
    #[error(transparent)]
    Sumo(#[from] crate::sumo::SumoError),
    /// An error while reading or querying a lane map.
    #[error(transparent)]
    Map(#[from] crate::map::MapError),
    /// An error in a scenario file.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// An error while reading or writing trajectory data.
    #[error(transparent)]
    Data(#[from] crate::data::DataError),
    /// An error in the parameters of a simulated recording.
    #[error(transparent)]
    Simulate(#[from] crate::simulate::SimulateError),
    /// An error in decision-tree training or model files.
    #[error(transparent)]
    Tree(#[from] crate::tree::TreeError),
    /// An error in inference input.
    #[error(transparent)]
    Infer(#[from] crate::infer::InferError),
    /// An error while building, reading or writing a dataset.
    #[error(transparent)]
    Dataset(#[from] crate::dataset::DatasetError),
    /// An error in verification.
    #[error(transparent)]
    Verify(#[from] crate::verify::VerifyError),
    /// An error in co-simulation input (model, parameters, replay track).
    #[error(transparent)]
    Cosim(#[from] crate::cosim::CosimError),
    /// An error in stress-test settings.
    #[error(transparent)]
    Stress(#[from] crate::stress::StressError),
    /// An error in evaluation input, or while writing its tables and plots.
    #[error(transparent)]
    Eval(#[from] crate::eval::EvalError),
    /// An error in a batch manifest, run, output directory or merge.
    #[error(transparent)]
    Batch(#[from] crate::batch::BatchError),
    /// An error in explanation input.
    #[error(transparent)]
    Explain(#[from] crate::explain::ExplainError),
    /// A coordinate outside the UTM projection's domain.
    #[error(transparent)]
    Utm(#[from] crate::map::utm::UtmError),
    /// An I/O error on a named file.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Any other error with a message.
    #[error("{0}")]
    Other(String),
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::Error;
    use std::error::Error as _;

    /// `e` through `?` in a function returning the crate's error.
    fn lift<T, E>(r: std::result::Result<T, E>) -> super::Result<T>
    where
        Error: From<E>,
    {
        Ok(r?)
    }

    #[test]
    fn batch_explain_utm_and_eval_errors_keep_their_variant_and_message() {
        // Each module's error becomes its own variant with the module's message, not a string.
        let shard = "3/2".parse::<crate::batch::Shard>().unwrap_err();
        let text = shard.to_string();
        let e = lift(Err::<(), _>(shard)).unwrap_err();
        assert!(
            matches!(e, Error::Batch(crate::batch::BatchError::Shard(ref s)) if s == "3/2"),
            "{e:?}"
        );
        assert_eq!(e.to_string(), text);

        let model =
            crate::tree::GritModel::load(&crate::util::repo_dir().join("models/t_junction.json")).unwrap();
        let e = lift(crate::explain::explain_prediction(&model, &[])).unwrap_err();
        assert!(
            matches!(e, Error::Explain(crate::explain::ExplainError::Input(_))),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "no goals to explain");

        let e = lift(crate::map::utm::UtmProjector::new([89.0, 7.0])).unwrap_err();
        assert!(
            matches!(e, Error::Utm(crate::map::utm::UtmError::OutOfDomain { lat, .. }) if lat == 89.0),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .contains("latitude 89 / longitude 7 is outside the UTM domain"),
            "{e}"
        );

        // Evaluation errors were flattened into `Error::Other` strings: now typed, same text.
        let e = crate::cosim::evaluate_runs(&[]).unwrap_err();
        assert!(
            matches!(e, Error::Eval(crate::eval::EvalError::Empty(_))),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "method GRIT: no samples");
    }

    #[test]
    fn an_eval_write_error_names_the_file_once_with_its_cause() {
        let dir = tempfile::tempdir().unwrap();
        let blocker = dir.path().join("file");
        std::fs::write(&blocker, "x").unwrap();
        // The output's directory is a file: the write fails, naming the directory.
        let path = blocker.join("samples.csv");
        let e = lift(crate::eval::write_predictions_csv(&path, &[])).unwrap_err();
        assert!(
            matches!(e, Error::Eval(crate::eval::EvalError::Io(ref io)) if io.path == blocker),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            format!("{}: exists and is not a directory", blocker.display())
        );
        // The I/O error is still reachable as the cause (transparent all the way down).
        let cause = e.source().expect("the I/O error");
        assert_eq!(cause.to_string(), "exists and is not a directory");
    }
}
