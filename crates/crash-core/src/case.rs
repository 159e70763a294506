//! The validated case: everything the solvers need, in SI units.
//!
//! A `Case` is normally built by the case-file layer (`crash-case`), which has
//! checked every rule; the solvers trust it. Code that builds one itself
//! (the crate-level example, the tests) must keep those rules
//! (`docs/case-format.md`). All lengths are metres, masses
//! kilograms, speeds m/s, angles radians (SAE: clockwise positive seen from
//! above), forces newtons, energies joules.

use crate::trig;
use serde::Serialize;
use std::sync::OnceLock;

/// Which equations are used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The paper: closed-loop spin with ρ* ≤ 0.30, restitution, scraping,
    /// oblique crush converted (3.2c,d), rebound check at 15 mph.
    #[default]
    Revised,
    /// CRASH3's assumptions reinstated: ε = 0, no scraping, (1 + tan² α),
    /// polynomials locked at ρ* = 0.25 with the ±15 %/±30 % trial search,
    /// skid switch, and the ~4 mph common-velocity check.
    Crash3,
}

impl Mode {
    /// The case-file word.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Revised => "revised",
            Mode::Crash3 => "crash3",
        }
    }
}

/// The damaged face of a vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Face {
    /// The front face (outward normal ξ_n = 0°).
    Front,
    /// The rear face (ξ_n = 180°).
    Rear,
    /// The left side (ξ_n = −90°).
    Left,
    /// The right side (ξ_n = +90°).
    Right,
}

impl Face {
    /// ξ_n, the outward normal of the face in body axes (rad): front 0,
    /// right +90°, rear 180°, left −90°.
    pub fn normal(self) -> f64 {
        use std::f64::consts::{FRAC_PI_2, PI};
        match self {
            Face::Front => 0.0,
            Face::Right => FRAC_PI_2,
            Face::Rear => PI,
            Face::Left => -FRAC_PI_2,
        }
    }

    /// The case-file word.
    pub fn name(self) -> &'static str {
        match self {
            Face::Front => "front",
            Face::Rear => "rear",
            Face::Left => "left",
            Face::Right => "right",
        }
    }
}

/// Campbell stiffness coefficients per unit damage width (eq. 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Stiffness {
    /// A, threshold force per unit width (N/m).
    pub A: f64,
    /// B, stiffness per unit width (N/m²).
    pub B: f64,
    /// G, energy per unit width absorbed without residual crush (N).
    pub G: f64,
}

/// The run-out from separation to rest (eqs. 1.1–1.9).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trajectory {
    /// ψ_s, rotation from separation to the end of rotation (rad), signed.
    pub spin_angle: f64,
    /// s_s, travel of the mass centre while spinning (m).
    pub spin_distance: f64,
    /// s_f, translation after rotation ends (m).
    pub final_distance: f64,
    /// μ, tyre–road friction.
    pub friction: f64,
    /// θ, braking fraction while rolling endwise (0–1).
    pub braking: f64,
    /// D_f, the drag factor (deceleration / g) over the final translation
    /// when it is not θμ: several surfaces, a grade or rolling wheels
    /// (`crate::surface`). U_f = √(2 D_f g s_f), the sum form of 1.1.
    /// `None`: θμ, as in the paper.
    pub final_drag: Option<f64>,
}

/// Where a damage's stiffness coefficients came from: it sets the damage
/// branch's model-error prior (`crate::agreement`), since the program's
/// leave-one-out study on the NHTSA tests finds coefficients from the
/// vehicle's own tests about twice as accurate as class coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffnessSource {
    /// A, B, G or a barrier line given in the case.
    #[default]
    Given,
    /// The mean of the bundled NHTSA barrier tests of this vehicle.
    VehicleTests,
    /// A CRASH3 size class (Table 1), or the paper's adjusted rear values.
    Class,
}

/// The crush measured on one vehicle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Damage {
    /// The damaged face.
    pub face: Face,
    /// L, the crush depths C_0 … C_n and the segment widths w_j, held
    /// together so that they always agree ([`CrushProfile`]).
    #[serde(flatten)]
    pub profile: CrushProfile,
    /// D, damage centre from the centre of the face (m): + toward the right
    /// (front and rear faces), + forward (side faces).
    pub offset: f64,
    /// Estimated PDOF on the vehicle (rad, body axes, direction the force
    /// comes from). `None`: along the face normal.
    pub pdof: Option<f64>,
    /// A, B, G of this face.
    pub stiffness: Stiffness,
    /// Where A, B, G came from.
    pub stiffness_source: StiffnessSource,
    /// s_v, intervehicle sliding length on this vehicle as target (m).
    pub scrape: f64,
    /// The other part of a corner damage, on the adjoining face, with that
    /// face's own coefficients (the paper's Figure 2c).
    pub corner: Option<DamagePart>,
}

/// A crush profile: n + 1 crush depths C_0 … C_n over n segment widths
/// w_1 … w_n, and the damage width L they span.
///
/// Invariant, kept by every constructor and method (the fields are
/// private): either crush was measured, and then there are n + 1 ≥ 2 depths,
/// each finite and ≥ 0, over exactly n segment widths, each finite and > 0,
/// and L = Σ w_j (to a relative [`CrushProfile::SPAN_AGREEMENT`]: a width
/// as given is kept, not rounded to the sum); or none was measured ([`CrushProfile::unmeasured`]), and
/// then there are no depths and no segments and L (finite, ≥ 0) is the
/// width alone (0: the other vehicle's). The crush functions
/// ([`crate::crush::crush_energy`]) pair w_j with (C_{j−1}, C_j) and can
/// trust the lengths; the Monte Carlo sampler changes one depth or the
/// width in place ([`CrushProfile::set_depth`], [`CrushProfile::set_width`]),
/// which can never change how many there are.
/// Units: m.
#[derive(Clone, Debug, Serialize)]
pub struct CrushProfile {
    /// L (m).
    width: f64,
    /// C_0 … C_n (m).
    #[serde(rename = "crush")]
    depths: Vec<f64>,
    /// w_1 … w_n (m).
    segment_widths: Vec<f64>,
    /// The crushed area and its centroid on the face, computed on first use
    /// and forgotten by every setter: a sampler that never changes this
    /// profile computes them once, not once a sample (issue 10).
    #[serde(skip)]
    moments: OnceLock<FaceMoments>,
}

/// The crushed area of a profile and its centroid on the face.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FaceMoments {
    /// [`crate::crush::crushed_area`] (m²).
    area: f64,
    /// [`crate::crush::centroid_on_face`] (u, c) (m).
    centroid: (f64, f64),
}

/// Two profiles are equal when their widths and depths are: whether the
/// moments have been computed yet does not matter.
impl PartialEq for CrushProfile {
    fn eq(&self, other: &CrushProfile) -> bool {
        self.width == other.width && self.depths == other.depths && self.segment_widths == other.segment_widths
    }
}

/// L agrees with Σ w_j.
#[inline]
fn spans(width: f64, widths: &[f64]) -> Result<(), ProfileError> {
    let sum: f64 = widths.iter().sum();
    if good_width(width) && (width - sum).abs() <= CrushProfile::SPAN_AGREEMENT * width.max(sum) {
        Ok(())
    } else {
        Err(ProfileError::Span)
    }
}

#[inline]
fn good_width(w: f64) -> bool {
    w.is_finite() && w > 0.0
}

#[inline]
fn good_depth(c: f64) -> bool {
    c.is_finite() && c >= 0.0
}

impl CrushProfile {
    /// The relative difference allowed between a width as given and the
    /// sum of its segment widths.
    pub const SPAN_AGREEMENT: f64 = 1e-6;

    /// A measured profile, checked: n + 1 ≥ 2 depths over n widths, the
    /// widths > 0 and the depths ≥ 0, all finite; L = Σ w_j.
    /// Units: m.
    pub fn new(segment_widths: Vec<f64>, depths: Vec<f64>) -> Result<CrushProfile, ProfileError> {
        let width = segment_widths.iter().sum();
        CrushProfile::spanning(width, segment_widths, depths)
    }

    /// [`CrushProfile::new`] with L given: it must agree with Σ w_j to
    /// [`CrushProfile::SPAN_AGREEMENT`] ([`ProfileError::Span`]) and is kept
    /// as given.
    pub fn spanning(width: f64, segment_widths: Vec<f64>, depths: Vec<f64>) -> Result<CrushProfile, ProfileError> {
        let profile = CrushProfile {
            width,
            depths,
            segment_widths,
            moments: OnceLock::new(),
        };
        profile.check()?;
        Ok(profile)
    }

    /// [`CrushProfile::new`] with the depths equally spaced over `width`
    /// (n = depths − 1 segments of width / n; L = `width` as given).
    pub fn even(width: f64, depths: Vec<f64>) -> Result<CrushProfile, ProfileError> {
        let n = depths.len().max(2) - 1;
        CrushProfile::spanning(width, vec![width / n as f64; n], depths)
    }

    /// No crush measured: only the damage width (finite, ≥ 0; 0 = take the
    /// other vehicle's), no depths, no segments.
    pub fn unmeasured(width: f64) -> Result<CrushProfile, ProfileError> {
        if !good_depth(width) {
            return Err(ProfileError::Value);
        }
        Ok(CrushProfile {
            width,
            depths: Vec::new(),
            segment_widths: Vec::new(),
            moments: OnceLock::new(),
        })
    }

    /// Refill this profile in place with `depths` equally spaced over
    /// `width`, reusing its storage (the batch's rows); checked as
    /// [`CrushProfile::even`]. On an error the profile is left unmeasured.
    #[inline]
    pub fn refill_even(&mut self, width: f64, depths: &[f64]) -> Result<(), ProfileError> {
        let n = depths.len().max(2) - 1;
        self.moments = OnceLock::new();
        self.depths.clear();
        self.depths.extend_from_slice(depths);
        self.segment_widths.clear();
        self.segment_widths.resize(n, width / n as f64);
        self.width = width;
        match self.check() {
            Ok(()) => Ok(()),
            Err(e) => {
                self.depths.clear();
                self.segment_widths.clear();
                self.width = 0.0;
                Err(e)
            }
        }
    }

    #[inline]
    fn check(&self) -> Result<(), ProfileError> {
        if self.depths.len() < 2 {
            return Err(ProfileError::TooFewPoints);
        }
        if self.segment_widths.len() + 1 != self.depths.len() {
            return Err(ProfileError::Lengths {
                points: self.depths.len(),
                segments: self.segment_widths.len(),
            });
        }
        if !self.segment_widths.iter().all(|w| good_width(*w)) || !self.depths.iter().all(|c| good_depth(*c)) {
            return Err(ProfileError::Value);
        }
        spans(self.width, &self.segment_widths)
    }

    /// L, the damage width (m).
    #[inline]
    pub fn width(&self) -> f64 {
        self.width
    }

    /// C_0 … C_n (m); empty when none was measured.
    #[inline]
    pub fn depths(&self) -> &[f64] {
        &self.depths
    }

    /// w_1 … w_n (m); one fewer than the depths (none when unmeasured).
    #[inline]
    pub fn segment_widths(&self) -> &[f64] {
        &self.segment_widths
    }

    /// Whether crush depths were measured.
    #[inline]
    pub fn is_measured(&self) -> bool {
        !self.depths.is_empty()
    }

    /// Set depth C_k (m, finite and ≥ 0) in place; the number of depths
    /// cannot change. Never allocates.
    #[inline]
    pub fn set_depth(&mut self, k: usize, depth: f64) -> Result<(), ProfileError> {
        let len = self.depths.len();
        let slot = self.depths.get_mut(k).ok_or(ProfileError::Index { index: k, len })?;
        if !good_depth(depth) {
            return Err(ProfileError::Value);
        }
        *slot = depth;
        self.moments = OnceLock::new();
        Ok(())
    }

    /// Set L (m) in place, every segment width scaled with it (their
    /// proportions kept); for an unmeasured profile, L alone. A measured
    /// profile needs L > 0, an unmeasured one L ≥ 0, finite. Never allocates.
    pub fn set_width(&mut self, width: f64) -> Result<(), ProfileError> {
        self.moments = OnceLock::new();
        if self.is_measured() {
            if !good_width(width) {
                return Err(ProfileError::Value);
            }
            let scale = width / self.width;
            for w in &mut self.segment_widths {
                *w *= scale;
            }
            if !self.segment_widths.iter().all(|w| good_width(*w)) {
                return Err(ProfileError::Value);
            }
        } else if !good_depth(width) {
            return Err(ProfileError::Value);
        }
        self.width = width;
        Ok(())
    }

    /// Set L and the segment widths (m, each > 0, L their sum as
    /// [`CrushProfile::spanning`] checks it) in place, keeping their number:
    /// the sampler restores a nominal profile with it. For an unmeasured
    /// profile, `widths` is empty and L ≥ 0. Never allocates.
    pub fn set_span(&mut self, width: f64, widths: &[f64]) -> Result<(), ProfileError> {
        if widths.len() != self.segment_widths.len() {
            return Err(ProfileError::Lengths {
                points: self.depths.len(),
                segments: widths.len(),
            });
        }
        if !self.is_measured() {
            return self.set_width(width);
        }
        if !widths.iter().all(|w| good_width(*w)) {
            return Err(ProfileError::Value);
        }
        spans(width, widths)?;
        self.moments = OnceLock::new();
        self.segment_widths.copy_from_slice(widths);
        self.width = width;
        Ok(())
    }

    /// The crushed area A_c (m²): [`crate::crush::crushed_area`] of the
    /// widths and depths, computed once until the profile changes.
    #[inline]
    pub fn crushed_area(&self) -> f64 {
        self.moments().area
    }

    /// The centroid (u, c) of the crushed area on the face (m):
    /// [`crate::crush::centroid_on_face`] of the widths and depths,
    /// computed once until the profile changes.
    #[inline]
    pub fn face_centroid(&self) -> (f64, f64) {
        self.moments().centroid
    }

    #[inline]
    fn moments(&self) -> FaceMoments {
        *self.moments.get_or_init(|| FaceMoments {
            area: crate::crush::crushed_area(&self.segment_widths, &self.depths),
            centroid: crate::crush::centroid_on_face(&self.segment_widths, &self.depths),
        })
    }

    /// The segment widths and the depths, taken apart.
    pub fn into_parts(self) -> (Vec<f64>, Vec<f64>) {
        (self.segment_widths, self.depths)
    }
}

/// Why a crush profile cannot be one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileError {
    /// Fewer than 2 crush points.
    TooFewPoints,
    /// n + 1 crush depths need n segment widths.
    Lengths {
        /// Crush depths given.
        points: usize,
        /// Segment widths given.
        segments: usize,
    },
    /// A width ≤ 0, a depth < 0, or a value not finite.
    Value,
    /// A width L that is not the sum of the segment widths.
    Span,
    /// A crush point or segment that the profile does not have.
    Index {
        /// The 0-based index asked for.
        index: usize,
        /// How many there are.
        len: usize,
    },
}

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProfileError::TooFewPoints => write!(f, "a crush profile needs 2 or more points"),
            ProfileError::Lengths { points, segments } => write!(
                f,
                "{points} crush depths need {} segment widths, not {segments}",
                points.saturating_sub(1)
            ),
            ProfileError::Value => write!(f, "segment widths must be > 0 and depths ≥ 0, all finite"),
            ProfileError::Span => write!(f, "the damage width must be the sum of the segment widths"),
            ProfileError::Index { index, len } => write!(f, "no item {index} in a profile of {len}"),
        }
    }
}

impl std::error::Error for ProfileError {}

/// The width, crush depths and segment widths of a damage or a damage part,
/// read from its `profile` (one definition for [`Damage`] and
/// [`DamagePart`]; the three strings are the methods' documentation).
macro_rules! profile_accessors {
    ($width:literal, $crush:literal, $segments:literal $(,)?) => {
        #[doc = $width]
        #[inline]
        pub fn width(&self) -> f64 {
            self.profile.width()
        }

        #[doc = $crush]
        #[inline]
        pub fn crush(&self) -> &[f64] {
            self.profile.depths()
        }

        #[doc = $segments]
        #[inline]
        pub fn segment_widths(&self) -> &[f64] {
            self.profile.segment_widths()
        }
    };
}

impl Damage {
    /// A damage on `face` with crush depths over segments, checked: n + 1
    /// depths over n widths (the crush functions pair them one to one), the
    /// widths > 0 and the depths ≥ 0; centred on the face (offset 0), the
    /// force along the normal (no estimated PDOF), no scraping, no corner,
    /// its stiffness given.
    /// Units: m, N/m, N/m², N.
    pub fn new(
        face: Face,
        segment_widths: Vec<f64>,
        crush: Vec<f64>,
        stiffness: Stiffness,
    ) -> Result<Damage, ProfileError> {
        Ok(Damage::on(face, CrushProfile::new(segment_widths, crush)?, stiffness))
    }

    /// A damage on `face` with a checked `profile`, otherwise as
    /// [`Damage::new`]: centred, no estimated PDOF, no scraping, no corner,
    /// its stiffness given.
    pub fn on(face: Face, profile: CrushProfile, stiffness: Stiffness) -> Damage {
        Damage {
            face,
            profile,
            offset: 0.0,
            pdof: None,
            stiffness,
            scrape: 0.0,
            corner: None,
            stiffness_source: StiffnessSource::Given,
        }
    }

    /// [`Damage::new`] with n + 1 depths equally spaced over `width`.
    pub fn even(face: Face, width: f64, crush: Vec<f64>, stiffness: Stiffness) -> Result<Damage, ProfileError> {
        Ok(Damage::on(face, CrushProfile::even(width, crush)?, stiffness))
    }

    profile_accessors! {
        "L, damage width (m): the sum of the segment widths when crush was measured ([`CrushProfile::width`]).",
        "Crush depths C_0 … C_n (m), clockwise seen from above; empty when none was measured.",
        "w_j, the widths of the n segments between crush points (m).",
    }

    /// ξ_n, the outward normal of the developed damaged surface (rad): the
    /// face's, or for a corner damage the width-weighted mean direction of
    /// the two faces' normals (a corner flattens to a new surface between
    /// them; the paper, text after eq. 2.4).
    pub fn surface_normal(&self) -> f64 {
        let n = self.face.normal();
        let Some(c) = &self.corner else { return n };
        let m = c.face.normal();
        let (w1, w2) = (self.width(), c.width());
        let (x, y) = (
            w1 * trig::cos(n) + w2 * trig::cos(m),
            w1 * trig::sin(n) + w2 * trig::sin(m),
        );
        trig::atan2(y, x)
    }

    /// Σ B L over the parts: the structure's stiffness across the damage
    /// width (N/m), for the peak force 2.5.
    pub fn stiffness_width(&self) -> f64 {
        self.stiffness.B * self.width() + self.corner.as_ref().map_or(0.0, |c| c.stiffness.B * c.width())
    }
}

/// The rule that a force which crushed a surface comes from outside it:
/// the estimated PDOF within 90° of the surface's outward normal. Returns
/// the rule broken, for the case layers to report with the field's path and
/// value, or `None` when the PDOF keeps it (issue 9, finding 7).
///
/// Formula: |wrap(PDOF − ξ_n)| ≤ 90°.
/// Units: angles in rad (body axes); `surface` names the damaged surface.
/// Reference: EQUATIONS.md, Conventions (PDOF, the direction the force comes
/// from; ξ_n, the outward normal); Fonda, CRASH Revisited, eq. 2.4.
pub fn pdof_side_rule(pdof: f64, surface_normal: f64, surface: &str) -> Option<String> {
    let from_normal = crate::angle::wrap(pdof - surface_normal).abs();
    (from_normal > std::f64::consts::FRAC_PI_2 + 1e-9).then(|| {
        format!(
            "the force must come from the damaged side: the PDOF is {:.1}° from the outward normal of the damaged {surface} ({:.1}°), more than 90° (PDOF: from dead ahead 0, from the right 90, clockwise positive)",
            from_normal.to_degrees(),
            surface_normal.to_degrees()
        )
    })
}

/// The part of a corner damage on the adjoining face: the profile divided
/// along the corner trace, each part evaluated with its own face's A, B, G
/// and the results summed (the paper's Figure 2c).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DamagePart {
    /// The adjoining face this part lies on.
    pub face: Face,
    /// Its width along its face, crush depths (clockwise seen from above)
    /// and segment widths, in agreement ([`CrushProfile`]).
    #[serde(flatten)]
    pub profile: CrushProfile,
    /// Centre of this part from the centre of its face (m), as `Damage::offset`.
    pub offset: f64,
    /// A, B, G of the adjoining face.
    pub stiffness: Stiffness,
}

impl DamagePart {
    profile_accessors! {
        "Width of this part along its face (m).",
        "Crush depths (m), clockwise seen from above.",
        "Segment widths (m).",
    }
}

/// One vehicle, validated, SI.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Vehicle {
    /// A name for the report ("car", "Ford Taurus"); not used by the physics.
    pub name: String,
    /// Mass and dimensions (written flat in the JSON: `mass`, `front_axle`, …).
    #[serde(flatten)]
    pub body: Body,
    /// ν_o, course at impact (rad).
    pub approach_course: f64,
    /// β_o, sideslip at impact (rad).
    pub approach_sideslip: f64,
    /// ψ̇_o, yaw rate at impact (rad/s), normally 0.
    pub approach_yaw_rate: f64,
    /// ν_s, course at separation (rad). `None` when not known.
    pub separation_course: Option<f64>,
    /// U_s given directly (m/s); overrides the trajectory's 1.6a value.
    pub separation_speed: Option<f64>,
    /// ψ̇_s given directly (rad/s); overrides the trajectory's 1.6b value.
    pub separation_yaw_rate: Option<f64>,
    /// The run-out from separation to rest (1.1–1.9), when measured.
    pub trajectory: Option<Trajectory>,
    /// The crush measured on the vehicle (3.2–3.5), when measured.
    pub damage: Option<Damage>,
    /// Stopped at impact: its approach speed is known to be zero.
    pub stopped: bool,
    /// A rigid barrier or fixed object, not a vehicle: it does not move,
    /// has no mass to speak of in the momentum balance, and is not crushed.
    pub fixed: bool,
    /// What its event data recorder reported (`[vehicle.edr]`), if read.
    pub recorder: Option<crate::edr::Recorder>,
}

impl Vehicle {
    /// Mass centre to front face (m): a + front overhang.
    pub fn front_face_x(&self) -> f64 {
        self.body.front_axle + self.body.front_overhang
    }

    /// Mass centre to rear face (m, negative): −(length − a − overhang).
    pub fn rear_face_x(&self) -> f64 {
        self.front_face_x() - self.body.length
    }
}

/// Lever arm of the tyre forces in the spin analysis (eq. 1.4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LeverArm {
    /// 0.5 l = 0.5 (a + b), the numerical average (the paper's main form).
    #[default]
    Mean,
    /// √(ab), the geometric average the paper allows.
    Geometric,
}

/// Which rebound factor turns crush energy into E* (eq. 4.3b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ReboundFactor {
    /// (1 + ε)²: the stiffness came from barrier tests, whose fitted energy
    /// already is the approach kinetic energy (the usual case).
    #[default]
    Barrier,
    /// (1 + ε)²/(1 − ε²): the stiffness describes net crush energy.
    Full,
}

/// How oblique crush is treated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Oblique {
    /// Convert depths and widths to the crush direction (3.2c,d): the paper.
    #[default]
    Convert,
    /// CRASH3's (1 + tan² α) energy factor on the crush as measured.
    Factor,
}

/// Options of the case file (`[options]`), with the paper's defaults.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Options {
    /// Revised rebound check: limit on U_Δs (2.6), m/s. Default 15 mph.
    pub rebound_limit: f64,
    /// CRASH3's common-velocity check limit, m/s. Default 4 mph.
    pub common_velocity_limit: f64,
    /// μ_v, intervehicle friction for Coulomb's check and scraping. 0.55.
    pub vehicle_friction: f64,
    /// Upper limit on ρ* in the revised spin solution. 0.30.
    pub rho_cap: f64,
    /// ε given by the user instead of 3.4 (damage branch).
    pub restitution: Option<f64>,
    /// Oblique-crush treatment. Revised default: convert; crash3 always factor.
    pub oblique: Oblique,
    /// Cap on CRASH3's (1 + tan² α). Default 2 (α = 45°).
    pub oblique_factor_cap: f64,
    /// Rebound factor reading of 4.3b. Default barrier.
    pub rebound_factor: ReboundFactor,
    /// Lever arm form in 1.4. Default mean.
    pub lever_arm: LeverArm,
    /// Warn when the momentum PDOF and the estimated PDOF differ by more (rad). 15°.
    pub pdof_tolerance: f64,
    /// Warn when the two adopted force directions are further from 180° apart (rad). 15°.
    pub colinearity_tolerance: f64,
    /// Approach courses closer than this to parallel or opposed are an
    /// axial impact: no momentum solution (rad). 2°: there 2.1 amplifies an
    /// error of the separation velocities 29 times. Above it the momentum
    /// solution is kept and judged by its conditioning: the site priors
    /// grow as 1/|sin(ν_o1 − ν_o2)| (`crate::agreement::conditioning`), and a
    /// case's stated uncertainties propagate through 2.1 (issue 15).
    pub axial_limit: f64,
    /// In a nearly axial impact, take ξ_Δ as exactly 0° or 180° in 5.1 when
    /// it is within `axial_limit` of them (the paper's simplification). Off.
    pub axial_simplification: bool,
    /// How the paired outputs are judged (`agreement_sigmas`,
    /// `[options.model_error]`): `crate::agreement`.
    pub agreement: crate::agreement::AgreementOptions,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rebound_limit: 15.0 * crate::units::MPH,
            common_velocity_limit: 4.0 * crate::units::MPH,
            vehicle_friction: 0.55,
            rho_cap: crate::spin::PAPER_RHO_CAP,
            restitution: None,
            oblique: Oblique::Convert,
            oblique_factor_cap: 2.0,
            rebound_factor: ReboundFactor::Barrier,
            lever_arm: LeverArm::Mean,
            pdof_tolerance: 15.0 * crate::units::DEGREE,
            colinearity_tolerance: 15.0 * crate::units::DEGREE,
            axial_limit: 2.0 * crate::units::DEGREE,
            axial_simplification: false,
            agreement: Default::default(),
        }
    }
}

/// An input the case file did not give directly but that was derived from
/// what it gave (scene coordinates, a stiffness table, wheel states…), with
/// where it came from, so that the report can show the reduction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Derived {
    /// 0 or 1: the vehicle; `None` for the whole case.
    pub vehicle: Option<usize>,
    /// What it is, e.g. "ν_s, separation course".
    pub quantity: String,
    /// The value in SI.
    pub value: f64,
    /// Its dimension (for display in case units).
    #[serde(skip)]
    pub dimension: crate::units::Dimension,
    /// For a length: a distance on the ground (ft) rather than on the vehicle (in).
    pub ground: bool,
    /// Where it came from, e.g. "direction from the separation position to the first path point".
    pub source: String,
}

/// The body of a vehicle: mass and dimensions (SI), what every vehicle of
/// a case has whatever else is known of it (the default: all zero, as a
/// case is blank before it is filled).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Body {
    /// M (kg).
    pub mass: f64,
    /// a, mass centre to front axle (m).
    pub front_axle: f64,
    /// b, mass centre to rear axle (m).
    pub rear_axle: f64,
    /// k, yaw radius of gyration (m).
    pub yaw_radius: f64,
    /// Overall length (m).
    pub length: f64,
    /// Overall width (m).
    pub width: f64,
    /// Front axle to front face (m).
    pub front_overhang: f64,
}

impl Vehicle {
    /// A moving vehicle of `body` on `approach_course` (rad) with nothing
    /// else known: no sideslip or yaw rate at impact, no separation data, no
    /// trajectory, no damage.
    pub fn new(name: impl Into<String>, body: Body, approach_course: f64) -> Vehicle {
        Vehicle {
            name: name.into(),
            body,
            approach_course,
            approach_sideslip: 0.0,
            approach_yaw_rate: 0.0,
            separation_course: None,
            separation_speed: None,
            separation_yaw_rate: None,
            trajectory: None,
            damage: None,
            stopped: false,
            fixed: false,
            recorder: None,
        }
    }
}

impl Case {
    /// A case of two vehicles in `mode`, US units for its messages, the
    /// paper's options, nothing derived and nothing uncertain.
    pub fn new(vehicles: [Vehicle; 2], mode: Mode) -> Case {
        Case {
            title: String::new(),
            units: Default::default(),
            mode,
            vehicles,
            options: Options::default(),
            together: false,
            derived: Vec::new(),
            uncertain: Vec::new(),
        }
    }
}

/// A whole validated two-vehicle case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Case {
    /// A title for the report; not used by the physics.
    pub title: String,
    /// The unit system the case was written in (the output uses it too).
    pub units: crate::units::UnitSystem,
    /// Which equations are used: the paper's or CRASH3's.
    pub mode: Mode,
    /// Vehicle 1 and vehicle 2 (index 0 and 1; R = M2/M1).
    pub vehicles: [Vehicle; 2],
    /// The options, with the paper's defaults.
    pub options: Options,
    /// The vehicles did not separate: one common velocity after impact and
    /// one combined run-out (vehicle 1's trajectory).
    pub together: bool,
    /// Inputs derived from what the case gave, with their sources.
    pub derived: Vec<Derived>,
    /// Inputs given with an uncertainty (the case holds their nominal values).
    pub uncertain: Vec<crate::uncertain::Uncertain>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> Stiffness {
        Stiffness {
            A: 52_900.0,
            B: 1_280_000.0,
            G: 1_100.0,
        }
    }

    #[test]
    fn a_profile_whose_lengths_disagree_cannot_be_built() {
        // Issue 11: `crush_energy` paired widths and depths with a `zip`,
        // silently dropping the extra ones; the constructor refuses them.
        let d = Damage::new(Face::Front, vec![0.5, 0.5], vec![0.2, 0.3, 0.2], steel()).unwrap();
        assert!((d.width() - 1.0).abs() < 1e-15);
        assert_eq!(
            Damage::new(Face::Front, vec![0.5, 0.5, 0.5], vec![0.2, 0.3, 0.2], steel()),
            Err(ProfileError::Lengths { points: 3, segments: 3 })
        );
        assert_eq!(
            Damage::new(Face::Front, vec![], vec![0.2], steel()),
            Err(ProfileError::TooFewPoints)
        );
        assert_eq!(
            Damage::new(Face::Front, vec![0.5], vec![0.2, -0.1], steel()),
            Err(ProfileError::Value)
        );
        assert_eq!(
            Damage::new(Face::Front, vec![f64::NAN], vec![0.2, 0.1], steel()),
            Err(ProfileError::Value)
        );
        let even = Damage::even(Face::Rear, 1.5, vec![0.1, 0.2, 0.3, 0.2], steel()).unwrap();
        assert_eq!(even.segment_widths(), &[0.5, 0.5, 0.5]);
    }

    #[test]
    fn a_profiles_moments_follow_every_change() {
        // Issue 10: the area and centroid are computed once and forgotten by
        // every setter; after each change they equal the crush functions'
        // own on the new widths and depths, bit for bit.
        let fresh = |p: &CrushProfile| {
            (
                crate::crush::crushed_area(p.segment_widths(), p.depths()),
                crate::crush::centroid_on_face(p.segment_widths(), p.depths()),
            )
        };
        let check = |p: &CrushProfile| assert_eq!((p.crushed_area(), p.face_centroid()), fresh(p));
        let mut p = CrushProfile::new(vec![0.4, 0.5, 0.6], vec![0.1, 0.3, 0.2, 0.0]).unwrap();
        check(&p);
        p.set_depth(1, 0.45).unwrap();
        check(&p);
        p.set_width(2.0).unwrap();
        check(&p);
        p.set_span(1.5, &[0.5, 0.5, 0.5]).unwrap();
        check(&p);
        p.refill_even(1.2, &[0.0, 0.2, 0.1]).unwrap();
        check(&p);
        let copy = p.clone();
        p.set_depth(0, 0.3).unwrap();
        check(&p);
        check(&copy);
        // Whether the moments were computed does not make two profiles differ.
        let q = CrushProfile::new(copy.segment_widths().to_vec(), copy.depths().to_vec()).unwrap();
        assert_eq!(q, copy);
    }

    #[test]
    fn a_profile_keeps_its_lengths_when_changed() {
        // Issue 11: the sampler sets one depth or the width in place; the
        // number of points never changes and the width stays the sum.
        let mut p = CrushProfile::new(vec![0.5, 0.5], vec![0.2, 0.3, 0.2]).unwrap();
        p.set_depth(1, 0.4).unwrap();
        assert_eq!(p.depths(), &[0.2, 0.4, 0.2]);
        assert_eq!(p.set_depth(3, 0.1), Err(ProfileError::Index { index: 3, len: 3 }));
        assert_eq!(p.set_depth(0, -0.1), Err(ProfileError::Value));
        p.set_width(2.0).unwrap();
        assert_eq!(p.segment_widths(), &[1.0, 1.0]);
        assert!((p.width() - 2.0).abs() < 1e-15);
        assert!(p.set_span(1.0, &[1.0]).is_err());
        assert_eq!(p.set_span(2.0, &[0.25, 0.75]), Err(ProfileError::Span));
        p.set_span(1.0, &[0.25, 0.75]).unwrap();
        assert!((p.width() - 1.0).abs() < 1e-15);
        assert!(p.refill_even(1.0, &[0.1]).is_err());
        assert!(!p.is_measured());
        p.refill_even(1.2, &[0.1, 0.2, 0.3, 0.4]).unwrap();
        assert_eq!(p.segment_widths().len(), 3);
        let none = CrushProfile::unmeasured(0.0).unwrap();
        assert!(none.depths().is_empty() && none.segment_widths().is_empty());
        assert_eq!(CrushProfile::unmeasured(-1.0), Err(ProfileError::Value));
    }
}
