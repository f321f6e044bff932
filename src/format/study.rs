//! `plateball-segments/1`: the segment-count study as a document
//! (`docs/segments.json`) and as a plot (`docs/segments.svg`, plain SVG).
//!
//! Schema: `format`; `tolerance` (end error counted as solved); `grid`
//! (`distances` radii, `angles` rad, `axes`, `goals_per_cell`, `starts`,
//! `counts`, `seed`); `by_count[N]` and `cells[i].by_count[N]` with
//! `goals_solved` (fraction of goals some start solves) and
//! `starts_converging` (fraction of all starts that converge and are
//! accepted); `cells[i]` has `distance`, `angle`, `axis`; `goals[j]`
//! (`index`, `distance`, `angle`, `axis`, `tallies[{n, converged}]`);
//! `unsolved_at_5` (goal indices); `continuations` (`goal`, `neighbour`,
//! `reached`, `s_end`, `sigma_start`, `sigma_end`, `ending`).

use crate::planner::{Axis, Continuation, GoalResult, SegmentStudy, StudyGrid, STUDY_TOLERANCE};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The `format` tag of the study document.
pub const STUDY_FORMAT: &str = "plateball-segments/1";

/// Fractions for one segment count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fractions {
    /// Fraction of goals that some start solves.
    pub goals_solved: f64,
    /// Fraction of all starts that converge and are accepted.
    pub starts_converging: f64,
}

/// One cell of the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellDoc {
    /// Displacement, radii.
    pub distance: f64,
    /// Rotation angle, rad.
    pub angle: f64,
    /// Rotation axis.
    pub axis: Axis,
    /// Per segment count (keys are N).
    pub by_count: BTreeMap<usize, Fractions>,
}

/// The study document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyDoc {
    /// Always [`STUDY_FORMAT`].
    pub format: &'static str,
    /// End error (radii, rad) counted as solved.
    pub tolerance: f64,
    /// The grid.
    pub grid: StudyGrid,
    /// Over the whole grid, per segment count.
    pub by_count: BTreeMap<usize, Fractions>,
    /// Per cell.
    pub cells: Vec<CellDoc>,
    /// Goals no start solves with five segments.
    pub unsolved_at_5: Vec<usize>,
    /// Where the branch of a solved neighbour ends, for those goals.
    pub continuations: Vec<Continuation>,
    /// Per goal.
    pub goals: Vec<GoalResult>,
}

fn fractions(goals: &[&GoalResult], n: usize, starts: usize) -> Fractions {
    let tallies: Vec<usize> = goals
        .iter()
        .filter_map(|g| g.tallies.iter().find(|t| t.n == n).map(|t| t.converged))
        .collect();
    let count = tallies.len().max(1) as f64;
    Fractions {
        goals_solved: tallies.iter().filter(|&&c| c > 0).count() as f64 / count,
        starts_converging: tallies.iter().sum::<usize>() as f64 / (count * starts.max(1) as f64),
    }
}

impl StudyDoc {
    /// The document of a study.
    pub fn from_study(study: &SegmentStudy) -> Self {
        let grid = &study.grid;
        let all: Vec<&GoalResult> = study.goals.iter().collect();
        let by = |goals: &[&GoalResult]| {
            grid.counts
                .iter()
                .map(|&n| (n, fractions(goals, n, grid.starts)))
                .collect::<BTreeMap<_, _>>()
        };
        let cells = all
            .chunks(grid.goals_per_cell.max(1))
            .map(|goals| CellDoc {
                distance: goals[0].distance,
                angle: goals[0].angle,
                axis: goals[0].axis,
                by_count: by(goals),
            })
            .collect();
        let unsolved_at_5 = study
            .goals
            .iter()
            .filter(|g| g.tallies.iter().any(|t| t.n == 5 && t.converged == 0))
            .map(|g| g.index)
            .collect();
        Self {
            format: STUDY_FORMAT,
            tolerance: STUDY_TOLERANCE,
            grid: grid.clone(),
            by_count: by(&all),
            cells,
            unsolved_at_5,
            continuations: study.continuations.clone(),
            goals: study.goals.clone(),
        }
    }

    /// The plot: the fraction of goals solved against the displacement and
    /// against the rotation angle, one line per segment count.
    pub fn svg(&self) -> String {
        let (w, h) = (880.0, 360.0);
        let mut out = String::new();
        let _ = write!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
             <rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
        );
        let colours = ["#d62728", "#ff7f0e", "#2ca02c", "#1f77b4", "#9467bd"];
        let panels: [(&str, Vec<f64>, bool); 2] = [
            ("displacement (radii)", self.grid.distances.clone(), true),
            ("rotation angle (rad)", self.grid.angles.clone(), false),
        ];
        for (p, (label, xs, by_distance)) in panels.iter().enumerate() {
            let x0 = 60.0 + p as f64 * 420.0;
            let (pw, ph, y0) = (340.0, 250.0, 40.0);
            let _ = write!(
                out,
                "<rect x=\"{x0}\" y=\"{y0}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#888\"/>\n\
                 <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{label}</text>\n\
                 <text x=\"{}\" y=\"25\" text-anchor=\"middle\">goals solved by some start</text>\n",
                x0 + pw / 2.0,
                y0 + ph + 35.0,
                x0 + pw / 2.0
            );
            for t in 0..=4 {
                let f = t as f64 / 4.0;
                let y = y0 + ph * (1.0 - f);
                let _ = writeln!(
                    out,
                    "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{f:.2}</text>",
                    x0 - 5.0,
                    y + 4.0
                );
            }
            let n_x = xs.len().max(2) as f64 - 1.0;
            for (i, x) in xs.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                    x0 + pw * i as f64 / n_x,
                    y0 + ph + 16.0,
                    if *by_distance {
                        format!("{x}")
                    } else {
                        format!("{:.2}", x)
                    }
                );
            }
            for (c, &n) in self.grid.counts.iter().enumerate() {
                let points: Vec<String> = xs
                    .iter()
                    .enumerate()
                    .map(|(i, &x)| {
                        let goals: Vec<&GoalResult> = self
                            .goals
                            .iter()
                            .filter(|g| {
                                if *by_distance {
                                    g.distance == x
                                } else {
                                    g.angle == x
                                }
                            })
                            .collect();
                        let f = fractions(&goals, n, self.grid.starts).goals_solved;
                        format!("{:.1},{:.1}", x0 + pw * i as f64 / n_x, y0 + ph * (1.0 - f))
                    })
                    .collect();
                let colour = colours[c % colours.len()];
                let _ = writeln!(
                    out,
                    "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>",
                    points.join(" ")
                );
                if p == 1 {
                    let y = y0 + 20.0 + 16.0 * c as f64;
                    let _ = writeln!(
                        out,
                        "<text x=\"{}\" y=\"{y}\" fill=\"{colour}\">N = {n}</text>",
                        x0 + pw + 10.0
                    );
                }
            }
        }
        out.push_str("</svg>\n");
        out
    }
}
