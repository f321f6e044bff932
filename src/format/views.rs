//! Documents of what a page draws: the state at one instant of a maneuver,
//! a body's pose, and a shape's meridian and plannability. The wasm
//! boundary writes these as JavaScript objects.

use crate::rolling::RollingState;
use crate::shape::Shape;
use crate::surface::{BodyPose, Surface};
use serde::Serialize;

/// Meridian samples in a [`ShapeInfo`].
pub const MERIDIAN_SAMPLES: usize = 129;

/// One instant of a maneuver (see [`crate::Maneuver::state_at`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleDoc {
    /// Maneuver time.
    pub t: f64,
    /// Index of the segment being executed.
    pub segment: usize,
    /// Contact point (the ball's centre) on the lower plate.
    pub position: [f64; 2],
    /// Orientation `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
    /// Contact point on the body, body coordinates.
    pub contact: [f64; 3],
    /// Upper plate's reference point.
    pub plate: [f64; 2],
    /// World position of the body origin.
    pub centre: [f64; 3],
    /// Height of the upper plate.
    pub plate_height: f64,
}

impl From<&RollingState> for SampleDoc {
    fn from(s: &RollingState) -> Self {
        Self {
            t: s.time,
            segment: s.segment,
            position: s.configuration.position.into(),
            orientation: s.configuration.orientation_array(),
            contact: s.contact.into(),
            plate: s.plate.into(),
            centre: s.centre.into(),
            plate_height: s.plate_height,
        }
    }
}

/// Where a closed body is at a configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseDoc {
    /// World position of the body origin.
    pub centre: [f64; 3],
    /// Body point touching the lower plate, body coordinates.
    pub contact: [f64; 3],
    /// World position of the upper contact (its `z` is the plate height).
    pub top_world: [f64; 3],
    /// Contact coordinates `[u, v, psi]`.
    pub chart: [f64; 3],
}

impl From<&BodyPose> for PoseDoc {
    fn from(p: &BodyPose) -> Self {
        Self {
            centre: p.centre.into(),
            contact: p.contact.into(),
            top_world: p.top_world.into(),
            chart: [p.chart.u, p.chart.v, p.chart.psi],
        }
    }
}

/// What a page needs to draw a shape and to know whether it can be planned
/// for: its meridian sampled over the parameter range (the body point at
/// longitude `u` is `(ρ cos u, ρ sin u, h)`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShapeInfo {
    /// The shape's kind, e.g. `"spheroid"`.
    pub kind: &'static str,
    /// The body's length unit (its largest `ρ`).
    pub size: f64,
    /// A closed body (cylinders and cones are open patches).
    pub closed: bool,
    /// The planner accepts it.
    pub plannable: bool,
    /// Why it cannot be planned for, when it cannot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The parameter range `[a, b]` of the samples.
    pub range: [f64; 2],
    /// `ρ` at [`MERIDIAN_SAMPLES`] equally spaced parameters (clamped at 0).
    #[serde(skip)]
    pub rho: Vec<f64>,
    /// `h` at the same parameters.
    #[serde(skip)]
    pub h: Vec<f64>,
}

impl ShapeInfo {
    /// The description of `shape`; an error if its dimensions are invalid.
    pub fn of(shape: &Shape) -> Result<Self, crate::shape::ShapeError> {
        let surface = Surface::analysable(shape)?;
        let error = Surface::new(shape).err().map(|e| e.to_string());
        let (a, b) = surface.parameter_range();
        let (rho, h) = (0..MERIDIAN_SAMPLES)
            .map(|i| {
                let v = a + (b - a) * i as f64 / (MERIDIAN_SAMPLES - 1) as f64;
                let (r, z) = surface.meridian_in(v);
                (r.max(0.0), z)
            })
            .unzip();
        Ok(Self {
            kind: shape.kind().name(),
            size: surface.size,
            closed: surface.is_closed(),
            plannable: error.is_none(),
            error,
            range: [a, b],
            rho,
            h,
        })
    }
}
