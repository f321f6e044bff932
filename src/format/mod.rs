//! The JSON interchange formats: plan requests, `plateball-maneuver/1`, and
//! the records of a JSON Lines stream, read by one set of rules for every
//! entry point (CLI, wasm objects and text, the element's attributes).
//!
//! * `json`: text to a checked tree (limits on size, nesting and counts;
//!   duplicate keys refused);
//! * `read`: typed fields out of the tree, messages that name the field;
//! * `request`, `maneuver`: the documents;
//! * `records`: splitting a byte stream into records and answering each
//!   with one output line (the CLI's `plan` and `check`, and the wasm
//!   batch API, share it);
//! * `study`: the segment-count study as JSON and as an SVG plot;
//! * `simulate`: simulation requests, trial lines and summaries;
//! * `trajectory`: a maneuver's time-stamped samples as JSON and CSV.

mod json;
mod maneuver;
mod read;
mod records;
mod request;
mod scene;
mod simulate;
mod study;
mod trajectory;
mod views;

pub use json::{Json, MAX_ENTRIES, MAX_NESTING, MAX_RECORD_BYTES, MAX_VALUES};
pub use maneuver::{
    ChartDoc, EndErrorDoc, LimitsDoc, ManeuverDoc, ManeuverInput, SegmentDoc, SegmentKind,
    SegmentMotion, MANEUVER_FORMAT, MAX_SEGMENT_LENGTH, MAX_SEGMENT_TURN,
};
pub use read::MAX_SAFE_INTEGER;
pub use records::{
    check_record, error_line, plan_record, refusal_line, refusal_of, Record, Records,
};
#[cfg(target_arch = "wasm32")]
pub(crate) use request::{quaternion_from_tree, shape_from_tree};
pub use request::{
    ConfigDoc, LimitsRequest, RequestDoc, MAX_ID_BYTES, MAX_ID_NESTING, REQUEST_FIELDS,
};
pub use scene::{ProbeDoc, SceneInfo};
pub use simulate::{
    read_simulation, trial_error_line, ControllerDoc, SimRequestDoc, Summaries, SummaryDoc,
    TrialDoc, CONTROLLER_FIELDS, DISTURBANCE_FIELDS, SIMULATE_FIELDS,
};
pub use study::{CellDoc, Fractions, StudyDoc, STUDY_FORMAT};
pub use trajectory::{
    trajectory_csv_row, trajectory_input, trajectory_record, TrajectoryOptions,
    TrajectorySampleDoc, DEFAULT_TRAJECTORY_RATE, TRAJECTORY_CSV_HEADER,
};
pub use views::{PoseDoc, SampleDoc, ShapeInfo, MERIDIAN_SAMPLES};

use crate::config::InputError;
use crate::scene::SceneError;
use crate::shape::ShapeError;
use thiserror::Error;

/// A request, maneuver or record that cannot be trusted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FormatError {
    /// The text is not JSON (serde_json's message: what and where).
    #[error("not JSON: {0}")]
    Syntax(String),
    /// A record breaks a limit of the reader (size, nesting, counts, UTF-8).
    #[error("{0}")]
    Limit(String),
    /// A number is invalid (non-finite, bad quaternion norm, bad radius).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The shape is invalid or cannot be planned for.
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// The workspace, an obstacle or the margin is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A field is missing, unknown, of the wrong type or out of its range;
    /// `field` names it.
    #[error("{field}: {message}")]
    Field {
        /// Path of the field, e.g. `segments[2].duration`.
        field: String,
        /// What is wrong with the value.
        message: String,
    },
}
