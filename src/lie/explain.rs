//! The words of the controllability analysis: the `reason` and the short
//! `explanation` a UI shows beside the growth vector. Kept apart from the
//! mathematics (`flag`) so that either can change without the other.

use crate::shape::ShapeKind;

/// What the flag found, in the terms the sentences need.
pub(super) struct Findings<'a> {
    /// The body's kind.
    pub kind: ShapeKind,
    /// `dim Γ₀, dim Γ₁, …`.
    pub dims: &'a [usize],
    /// A cylinder or cone (`κ ≡ 0`).
    pub developable: bool,
    /// `K` is singular at the state, so the triangular fields were used.
    pub k_singular: bool,
    /// The longest bracket taken.
    pub longest: usize,
    /// Spheres and spheroids: `[2, 3, 5]` at every state.
    pub everywhere: bool,
}

impl Findings<'_> {
    fn controllable(&self) -> bool {
        self.dims.last() == Some(&5)
    }

    fn top(&self) -> usize {
        self.dims.last().copied().unwrap_or(0)
    }

    /// Why the fields or the answer are what they are, when it is not the
    /// plain case.
    pub fn reason(&self) -> Option<String> {
        let (kind, longest, top) = (self.kind.name(), self.longest, self.top());
        if self.developable {
            Some(format!(
                "a {kind} is developable (kappa = 0 along its generators): its curvature form K is \
                 singular, so Montana's fields and the feedback of Proposition 1 (both need K^-1) \
                 do not exist and the triangular fields g1, g2 of Proposition 2 are used. \
                 [g1, g2] = 0 identically, so {{g1, g2}} is involutive and, by Frobenius, the set \
                 reachable from any state is two-dimensional: not controllable (rolling without \
                 slip or spin is controllable only if the surfaces are not isometric, and a {kind} \
                 is isometric to the plane)"
            ))
        } else if self.k_singular {
            let mut s = String::from(
                "the curvature form K is singular at this state (kappa = 0: the meridian has an \
                 inflection or a flat point here), so Montana's fields, which need K^-1, are \
                 undefined; the triangular fields g1, g2 of Proposition 2, which span the same \
                 rolling distribution wherever both are defined, are used instead",
            );
            if !self.controllable() {
                s += &format!(
                    "; brackets up to length {longest} span only {top} of the five directions here"
                );
            }
            Some(s)
        } else if !self.controllable() {
            Some(format!(
                "brackets up to length {longest} span only {top} of the five directions at this state"
            ))
        } else {
            None
        }
    }

    /// One or two plain sentences for a UI panel.
    pub fn explanation(&self) -> String {
        let (kind, longest, top, dims) = (self.kind.name(), self.longest, self.top(), self.dims);
        let growth = format_growth(dims);
        let (a, b) = if self.k_singular {
            ("g1", "g2")
        } else {
            ("X1", "X2")
        };
        if self.developable {
            format!(
                "[g1, g2] = 0 on a {kind}: the two rolling directions never generate a third, so \
                 from any start the body reaches only a two-dimensional set of positions and \
                 orientations."
            )
        } else if dims == [2, 3, 5] {
            let reach = if self.everywhere {
                "as at every state of this body, so any position and orientation can be reached"
            } else {
                "so every nearby position and orientation can be reached from here"
            };
            format!(
                "[{a}, {b}] spins the body about the vertical; [{a}, [{a}, {b}]] and \
                 [{b}, [{a}, {b}]] displace it on the plate without turning it: five independent \
                 directions, {reach}."
            )
        } else if self.controllable() && dims[1] == 2 {
            format!(
                "Here [{a}, {b}] adds no direction (k = 0: an inflection of the meridian), but \
                 longer brackets still give five independent directions (growth {growth}), so every \
                 nearby position and orientation can be reached, by slower bracket motions."
            )
        } else if self.controllable() {
            format!(
                "Brackets up to length {} give five independent directions (growth {growth}), so \
                 every nearby position and orientation can be reached from here.",
                dims.len()
            )
        } else {
            format!(
                "Brackets up to length {longest} span only {top} of the five directions at this \
                 state (growth {growth}): the rank condition fails here."
            )
        }
    }
}

/// Why a ball at a pole of its chart is analysed in another chart.
pub(super) fn ball_pole_reason() -> String {
    "the contact is at a tip of the ball (rho = 0), where the chart (u, v, psi) is \
     singular: a singularity of the chart, not of the system. In the world form \
     (docs/MATH.md §2) the brackets span all five directions at every orientation; the \
     state was analysed in the rotated chart with its poles on body ±x, which has \
     the same equations (§3)"
        .into()
}

/// The explanation of a body's tip contact, analysed `offset` rad beside
/// the tip, followed by the explanation there.
pub(super) fn tip_explanation(kind: ShapeKind, offset: f64, beside: &str) -> String {
    format!(
        concat!(
            "The contact is at a tip of the {}, where the chart (u, v, psi) is singular ",
            "(only psi - u or psi + u is defined there): a singularity of the chart, not of ",
            "the rolling. Rolling on a plane is a (2,3,5) system wherever the body's Gaussian ",
            "curvature differs from the plane's (zero), and the tip is an umbilic with ",
            "K = kappa^2 > 0; the brackets were taken {} rad off the tip. {}"
        ),
        kind.name(),
        offset,
        beside
    )
}

fn format_growth(dims: &[usize]) -> String {
    let items: Vec<String> = dims.iter().map(usize::to_string).collect();
    format!("[{}]", items.join(", "))
}
