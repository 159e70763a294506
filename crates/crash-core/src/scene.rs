//! Scene data: positions of the mass centre and headings measured on a
//! scene frame, reduced to the inputs of the run-out (1.1–1.9) and of the
//! momentum solution (2.1): approach and separation courses, sideslip, spin
//! angle, spin distance and final distance.
//!
//! The scene frame is any fixed pair of ground axes X, Y with **Y 90°
//! clockwise from X seen from above** (SAE J670 earth axes: X east and Y
//! south, or X north and Y east). A direction at angle a is (cos a, sin a);
//! headings are clockwise from X and keep full turns (a vehicle that spun
//! 410° is written 410), so a rotation is a plain difference of headings.
//!
//! The mass centre's path from separation to rest is the polyline
//! separation → `path` points → rest; without `path` points it is
//! separation → end of rotation → rest (or straight to rest). The end of
//! rotation splits it into the spin (s_s) and the final translation (s_f).

use crate::angle::wrap;
use crate::trig;

/// Two points closer than this (m) are the same point: 1 µm.
pub const SAME_POINT: f64 = 1e-6;
/// The end of rotation may lie off the path by this fraction of the path's
/// length (1 %: scene measurements are rounded), plus [`SAME_POINT`].
pub const ON_PATH_TOLERANCE: f64 = 0.01;
/// With an end of rotation, the rest heading must match its heading within
/// this (rad; 1°, modulo full turns): there is no rotation after it.
pub const REST_HEADING_TOLERANCE: f64 = std::f64::consts::PI / 180.0;

/// A point of the scene frame (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// X, along the frame's first axis (m).
    pub x: f64,
    /// Y, along the axis 90° clockwise from X seen from above (m).
    pub y: f64,
}

impl Point {
    /// The point (X, Y), in m.
    pub fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    /// Distance to another point (m): √(ΔX² + ΔY²).
    pub fn distance(self, other: Point) -> f64 {
        (other.x - self.x).hypot(other.y - self.y)
    }
}

/// A mass-centre position with the heading there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The mass centre (m).
    pub at: Point,
    /// ψ, clockwise from X (rad), full turns kept.
    pub heading: f64,
}

/// Direction of travel from one point to the next.
///
/// Formula: ν = atan2(Y2 − Y1, X2 − X1) (a direction a is (cos a, sin a), Y
/// 90° clockwise from X, so ν is clockwise positive).
/// Units: coordinates in m; returns rad in (−π, π], or `None` when the
/// points are closer than [`SAME_POINT`].
/// Reference: EQUATIONS.md, Conventions (SAE J670 earth axes); Fonda,
/// CRASH Revisited, Figure 1 (courses ν_o, ν_s).
pub fn course(from: Point, to: Point) -> Option<f64> {
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    (dx.hypot(dy) >= SAME_POINT).then(|| trig::atan2(dy, dx))
}

/// Length of a polyline.
///
/// Formula: s = Σ √(ΔX_i² + ΔY_i²) over consecutive points.
/// Units: m.
/// Reference: the travel s_s and s_f of eqs. 1.3 and 1.1.
pub fn path_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Where a point lies relative to a polyline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnPath {
    /// Path length from the first point to the nearest point of the path (m).
    pub along: f64,
    /// Distance from the point to the path (m).
    pub off: f64,
}

/// The nearest point of a polyline to a point.
///
/// Formula: on each segment P_i → P_{i+1}, t = clamp((Q − P_i)·d / |d|², 0, 1),
/// d = P_{i+1} − P_i; nearest P_i + t d; the least distance wins, the first
/// segment on a tie.
/// Units: m; `None` for an empty polyline.
/// Reference: plane geometry (used to split the path at the end of rotation).
pub fn locate(points: &[Point], q: Point) -> Option<OnPath> {
    let first = *points.first()?;
    let mut best = OnPath {
        along: 0.0,
        off: first.distance(q),
    };
    let mut start = 0.0;
    for w in points.windows(2) {
        let (p, r) = (w[0], w[1]);
        let (dx, dy) = (r.x - p.x, r.y - p.y);
        let len2 = dx * dx + dy * dy;
        let len = len2.sqrt();
        let t = if len2 > 0.0 {
            (((q.x - p.x) * dx + (q.y - p.y) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let near = Point::new(p.x + t * dx, p.y + t * dy);
        let off = near.distance(q);
        if off < best.off {
            best = OnPath {
                along: start + t * len,
                off,
            };
        }
        start += len;
    }
    Some(best)
}

/// Signed rotation between two headings, full turns kept.
///
/// Formula: ψ_s = ψ_end − ψ_sep (no wrapping: 410° − 0° = 410°).
/// Units: rad.
/// Reference: Fonda, CRASH Revisited, eq. 1.2 (ψ_s, rotation while spinning);
/// EQUATIONS.md 1.6 (ψ_s signed, clockwise positive).
pub fn rotation(from_heading: f64, to_heading: f64) -> f64 {
    to_heading - from_heading
}

/// Sideslip from course and heading.
///
/// Formula: β = ν − ψ, wrapped into (−π, π].
/// Units: rad.
/// Reference: EQUATIONS.md, Conventions (ν = ψ + β).
pub fn sideslip(course: f64, heading: f64) -> f64 {
    wrap(course - heading)
}

/// Scene data of one vehicle (SI, scene frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// A point on the approach path before impact, if measured.
    pub approach: Option<Point>,
    /// Mass centre and heading ψ_o at impact.
    pub impact: Pose,
    /// Mass centre and heading at separation.
    pub separation: Pose,
    /// Mass centre and heading where rotation ends (start of the final
    /// translation s_f), if measured.
    pub end_of_rotation: Option<Pose>,
    /// Mass centre and heading at rest.
    pub rest: Pose,
    /// Intermediate points of the mass centre's path from separation to
    /// rest (neither included; repeating them is harmless).
    pub path: Vec<Point>,
    /// The survey's stated uncertainty (`survey_uncertainty`, else
    /// [`Survey::TYPICAL`]).
    pub survey: Survey,
}

/// The uncertainty of a scene's survey, 1 sd: the spread the pair "spin
/// analysis vs simulation" gives the simulation's half through the
/// inverse's Jacobian (`crate::simulate::InverseSolution::uncertainty`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Survey {
    /// σ of each coordinate (X, Y) of a surveyed position (m).
    pub position: f64,
    /// σ of a surveyed heading (rad).
    pub heading: f64,
}

impl Survey {
    /// What a case that states none gets: 0.15 m and 2°
    /// ([`crate::agreement::SURVEY_SIGMA`]). \[CHOICE\] typical of a
    /// tape-and-wheel survey of tyre marks (docs/simulation.md).
    pub const TYPICAL: Survey = Survey {
        position: crate::agreement::SURVEY_SIGMA.0,
        heading: crate::agreement::SURVEY_SIGMA.1,
    };
    /// The largest position σ a case may state (m): 10 m is no longer a
    /// survey of the rest position.
    pub const MAX_POSITION: f64 = 10.0;
    /// The largest heading σ a case may state (rad): 45°.
    pub const MAX_HEADING: f64 = std::f64::consts::FRAC_PI_4;
}

impl Default for Survey {
    fn default() -> Survey {
        Survey::TYPICAL
    }
}

/// What the separation course points at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// `path[i]` (0-based).
    PathPoint(usize),
    /// The end-of-rotation position.
    EndOfRotation,
    /// The rest position.
    Rest,
}

/// The reduced inputs of one vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// ν_o from the approach point to the impact position (rad).
    pub approach_course: Option<f64>,
    /// ν_s, towards the first point of the path that is not the separation
    /// position (rad); `None` when the vehicle did not move after separation.
    pub separation_course: Option<f64>,
    /// The point ν_s points at.
    pub course_target: Option<Target>,
    /// ψ_s, rotation from separation to the end of rotation, or to rest (rad).
    pub spin_angle: f64,
    /// s_s, path length from separation to the end of rotation, or to rest (m).
    pub spin_distance: f64,
    /// s_f, path length from the end of rotation to rest (m).
    pub final_distance: f64,
}

/// A broken rule of scene data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SceneError {
    /// The approach point is the impact position: no direction.
    ApproachAtImpact,
    /// The end of rotation is further from the path than the tolerance (m).
    EndOfRotationOffPath {
        /// Distance of the end of rotation from the path (m).
        off: f64,
        /// The distance allowed (m): [`ON_PATH_TOLERANCE`] of the path's
        /// length plus [`SAME_POINT`].
        tolerance: f64,
    },
    /// The heading changes but the mass centre does not move while spinning.
    SpinWithoutTravel {
        /// ψ_s, the rotation found (rad).
        spin_angle: f64,
        /// The rest position is the separation position and there is no path.
        rest_at_separation: bool,
    },
    /// With an end of rotation, the rest heading differs from its heading
    /// (rad, wrapped): there is no rotation in the final translation.
    RestHeadingDiffers {
        /// Rest heading − end-of-rotation heading (rad, wrapped).
        difference: f64,
    },
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneError::ApproachAtImpact => write!(f, "the approach point is the impact position: no direction"),
            SceneError::EndOfRotationOffPath { off, tolerance } => write!(
                f,
                "the end of rotation lies {off:.3} m off the path (tolerance {tolerance:.3} m)"
            ),
            SceneError::SpinWithoutTravel { spin_angle, .. } => write!(
                f,
                "the heading changes by {:.1}° but the mass centre does not move while spinning",
                spin_angle.to_degrees()
            ),
            SceneError::RestHeadingDiffers { difference } => write!(
                f,
                "the rest heading differs from the end-of-rotation heading by {:.1}°",
                difference.to_degrees()
            ),
        }
    }
}

/// The mass centre's path from separation to rest as a polyline.
///
/// Formula: separation, `path` points, rest; without `path` points,
/// separation, end of rotation (if given), rest.
/// Units: m.
/// Reference: the run-out of eqs. 1.1–1.9.
pub fn polyline(scene: &Scene) -> Vec<Point> {
    let mut points = vec![scene.separation.at];
    if !scene.path.is_empty() {
        points.extend(&scene.path);
    } else if let Some(e) = scene.end_of_rotation {
        points.push(e.at);
    }
    points.push(scene.rest.at);
    points
}

/// Reduce scene data to the inputs of the run-out and of 2.1.
///
/// Formula: ν_o = course(approach → impact); ν_s = course(separation → the
/// first path point, end of rotation or rest not at the separation
/// position); ψ_s = ψ_end − ψ_sep, ψ_end the end-of-rotation heading or
/// else the rest heading; s_s = path length from separation to the end of
/// rotation (its nearest point on the path) or to rest; s_f = the rest of
/// the path (0 without an end of rotation).
/// Units: SI (m, rad); every broken rule, or the reduction.
/// Reference: Fonda, CRASH Revisited, eqs. 1.1–1.3 (ψ_s, s_s, s_f) and
/// Figure 1 (courses); EQUATIONS.md, Conventions.
pub fn reduce(scene: &Scene) -> Result<Reduction, Vec<SceneError>> {
    let mut errors = Vec::new();
    let approach_course = match scene.approach {
        None => None,
        Some(p) => {
            let c = course(p, scene.impact.at);
            if c.is_none() {
                errors.push(SceneError::ApproachAtImpact);
            }
            c
        }
    };

    let points = polyline(scene);
    let total = path_length(&points);
    let mut course_target = None;
    let mut separation_course = None;
    for (i, p) in points.iter().enumerate().skip(1) {
        if let Some(c) = course(scene.separation.at, *p) {
            separation_course = Some(c);
            course_target = Some(if i == points.len() - 1 {
                Target::Rest
            } else if scene.path.is_empty() {
                Target::EndOfRotation
            } else {
                Target::PathPoint(i - 1)
            });
            break;
        }
    }

    let (end_heading, spin_distance) = match scene.end_of_rotation {
        None => (scene.rest.heading, total),
        Some(e) => {
            let on = locate(&points, e.at).unwrap_or(OnPath { along: 0.0, off: 0.0 });
            let tolerance = ON_PATH_TOLERANCE * total + SAME_POINT;
            if on.off > tolerance {
                errors.push(SceneError::EndOfRotationOffPath { off: on.off, tolerance });
            }
            let difference = wrap(scene.rest.heading - e.heading);
            if difference.abs() > REST_HEADING_TOLERANCE {
                errors.push(SceneError::RestHeadingDiffers { difference });
            }
            (e.heading, on.along.min(total))
        }
    };
    let spin_angle = rotation(scene.separation.heading, end_heading);
    if spin_angle != 0.0 && spin_distance < SAME_POINT {
        errors.push(SceneError::SpinWithoutTravel {
            spin_angle,
            rest_at_separation: scene.path.is_empty()
                && scene.end_of_rotation.is_none()
                && scene.rest.at.distance(scene.separation.at) < SAME_POINT,
        });
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(Reduction {
        approach_course,
        separation_course,
        course_target,
        spin_angle,
        spin_distance,
        final_distance: (total - spin_distance).max(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn course_is_clockwise_from_x() {
        // Y is 90° clockwise from X: (0, 1) is +90°, (0, −1) is −90°.
        assert_relative_eq!(
            course(Point::new(0.0, 0.0), Point::new(0.0, 1.0)).unwrap(),
            90f64.to_radians()
        );
        assert_relative_eq!(
            course(Point::new(1.0, 1.0), Point::new(1.0, 0.0)).unwrap(),
            -90f64.to_radians()
        );
        assert_eq!(course(Point::new(1.0, 1.0), Point::new(1.0, 1.0)), None);
    }

    #[test]
    fn locate_on_a_bent_path() {
        // (0,0) → (4,0) → (4,3): the point (4.1, 1) is 0.1 off, 4 + 1 = 5 along.
        let pts = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 3.0)];
        let on = locate(&pts, Point::new(4.1, 1.0)).unwrap();
        assert_relative_eq!(on.along, 5.0, epsilon = 1e-12);
        assert_relative_eq!(on.off, 0.1, epsilon = 1e-12);
        assert_relative_eq!(path_length(&pts), 7.0, epsilon = 1e-12);
    }
}
