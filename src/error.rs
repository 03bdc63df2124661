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
    /// An error of the pipeline's own checks (recordings, split, demo seeds).
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::PipelineError),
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
    fn range_checks_return_their_module_error_with_the_old_messages() {
        // These checks returned `String`s; now each returns its module's error, and the
        // message (what the CLI and the manifest checks show) is the same text.
        use crate::explain::{check_feature_row, ExplainError};
        use crate::features::{FEATURE_NAMES, IN_CORRECT_LANE, NUM_FEATURES};
        use crate::scenario::{synthetic, ScenarioError};
        use crate::stress::{check_seeds, StressError};
        use crate::sumo::{check_seed, SumoError, MAX_SEED};

        let e = check_seeds(0).unwrap_err();
        assert!(matches!(e, StressError::NoSeeds), "{e:?}");
        assert_eq!(e.to_string(), "must be at least 1");
        let e = check_seeds(10_001).unwrap_err();
        assert!(matches!(e, StressError::TooManySeeds(10_001)), "{e:?}");
        assert_eq!(
            e.to_string(),
            "10001 is more than 10000 (run fewer replicates per setting, or several stress runs)"
        );
        assert!(check_seeds(10_000).is_ok());

        let e = check_seed(MAX_SEED + 1).unwrap_err();
        assert!(
            matches!(e, SumoError::SeedTooLarge(s) if s == MAX_SEED + 1),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "seed 2147483648 is too large: SUMO takes seeds up to 2147483647"
        );
        assert!(check_seed(MAX_SEED).is_ok());

        let mut x = [0.0; NUM_FEATURES];
        x[0] = f64::NAN;
        let e = check_feature_row(&x).unwrap_err();
        assert!(matches!(e, ExplainError::NotFinite { .. }), "{e:?}");
        assert_eq!(e.to_string(), format!("{} is NaN", FEATURE_NAMES[0]));
        x[0] = 0.0;
        x[IN_CORRECT_LANE] = 2.0;
        let e = check_feature_row(&x).unwrap_err();
        assert!(
            matches!(e, ExplainError::NotBoolean { value, .. } if value == 2.0),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "in_correct_lane is 2: it must be 0 or 1 (false or true)"
        );

        let e = synthetic::check_vehs_per_hour(1e9).unwrap_err();
        assert!(matches!(e, ScenarioError::VehsPerHour(_)), "{e:?}");
        assert_eq!(
            e.to_string(),
            "1000000000 vehicles per hour is outside [0, 100000]"
        );
        let e = synthetic::check_setting("density", -1.0).unwrap_err();
        assert!(matches!(e, ScenarioError::SettingRange { .. }), "{e:?}");
        assert_eq!(e.to_string(), "density -1 is outside [0, 1000]");
        let e = synthetic::check_setting("speed_dev", 11.0).unwrap_err();
        assert_eq!(e.to_string(), "speed_dev 11 is outside [0, 10]");
        let e = synthetic::check_setting("lanes", 1.0).unwrap_err();
        assert!(
            matches!(e, ScenarioError::UnknownSetting(ref n) if n == "lanes"),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "unknown setting \"lanes\"");

        // A model's own check is typed; loading a file still names it.
        let mut m =
            crate::tree::GritModel::load(&crate::util::repo_dir().join("models/t_junction.json")).unwrap();
        m.schema_version = 99;
        let e = m.validate().unwrap_err();
        assert!(matches!(e, crate::tree::TreeError::Invalid(_)), "{e:?}");
        assert_eq!(e.to_string(), "schema version 99 is not supported (expected 1)");
        m.schema_version = crate::tree::MODEL_SCHEMA_VERSION;
        m.trees.clear();
        let e = lift(m.validate()).unwrap_err();
        assert!(
            matches!(e, Error::Tree(crate::tree::TreeError::Invalid(_))),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "the model has no trees (\"trees\" is empty)");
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
