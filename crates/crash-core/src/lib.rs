//! The physics of CRASH as rederived in A. G. Fonda, "CRASH Revisited:
//! Additions to Its Clarity, Generality, and Utility".
//!
//! `crash-core` reconstructs a two-vehicle collision twice: once from the
//! site data (the run-out of each vehicle to rest, then conservation of
//! momentum, the paper's eqs. 1–2) and once from the damage data (the crush
//! measured on each vehicle, its energy, the speed changes and the approach
//! speeds, eqs. 3–5), so that every quantity comes out as a pair that can be
//! checked against itself. One module per physical concept, one pure
//! function per equation, no I/O, no globals: the case files, the reports
//! and the command line live in the other crates of the workspace.
//! [`reconstruct::reconstruct`] runs a whole validated [`case::Case`] in
//! either [`case::Mode`]: the paper's (`Revised`) or CRASH3's assumptions
//! reinstated (`Crash3`).
//!
//! # Conventions
//!
//! - **SI inside.** Every function takes and returns metres, kilograms,
//!   seconds, m/s, radians, rad/s, newtons and joules, unless its `Units:`
//!   line says otherwise (the momentum equations work in any one speed
//!   unit). The empirical fits keep the US units of their constants and
//!   convert where they are used: ρ* in thousands of inches ([`spin::alphas`]),
//!   0.358 and 36.8 in ([`damage::restitution_from_crush`]), the 30 mph of
//!   [`stiffness::rotate_about_30_mph`], CRASH3's 500 in, 20° and 4 mph.
//! - **The case's units only at the edges.** A case written in US customary
//!   or metric units ([`units::UnitSystem`]) is converted to SI once, when
//!   it is read (the `crash-case` crate), and back only for display, always
//!   through the exact constants of [`units`] (1 in = 0.0254 m,
//!   1 lb = 0.453 592 37 kg, g = 9.806 65 m/s²): write `30.0 * MPH`, read
//!   `x / MPH`.
//! - **SAE J670 angles: clockwise positive seen from above.** Earth axes X,
//!   Y with Y 90° clockwise from X (X east, Y south); body axes x forward,
//!   y right, from the mass centre; a direction at angle a is
//!   (cos a, sin a). Heading ψ, sideslip β, course ν = ψ + β; subscript o
//!   at impact, s at separation. ξ_Δ, the direction of a speed change, is
//!   measured from the vehicle's own approach course. The PDOF is the
//!   direction the force comes **from**, in body axes (0 dead ahead, +90°
//!   from the right); ξ_n is the outward normal of the damaged face (front
//!   0, right +90°, rear 180°, left −90°). Angle differences are wrapped to
//!   (−π, π] ([`angle::wrap`]).
//! - **Crush points clockwise** around the vehicle seen from above (front
//!   face left → right, right side front → rear, …): the oblique conversion
//!   3.2d depends on it.
//! - **Vehicle 1 and 2** are indices 0 and 1; R = M2 / M1.
//! - **Doc comments in four parts**: a summary; `Formula:`; `Units:`;
//!   `Reference:` with the paper's equation number. Where the paper's
//!   printed text is garbled, wrong or open, the reference says so with the
//!   reading guide's marks \[OCR\], \[PAPER\] and \[CHOICE\] (`EQUATIONS.md`
//!   in the project's shared folder).
//!
//! # Equations
//!
//! Every equation of the paper that the program computes (as the reading
//! guide restates them; the steps of the paper's derivations, such as 4.1
//! and 4.2, are inside them), by section, each with the function that
//! computes it. `docs/equations.md` in the repository adds, for each, the
//! test that checks it against an outside number and its differential test.
//!
//! ## 1. Trajectories: speed at separation (eqs. 1.1–1.9)
//!
//! - **1.1** sliding speed U = √(U_e² + 2 θ μ g s): [`spin::slide_speed`];
//!   the final translation after rotation, U_f and its time:
//!   [`spin::post_spin`]; over several surfaces and grades (the sum form
//!   U² = Σ 2 D_k g s_k): [`surface::mean_drag`], [`surface::speed_before`],
//!   [`surface::effective_friction`]; θ from the state of each wheel:
//!   [`surface::wheel_braking`].
//! - **1.2–1.5** rotation, travel and impulses while spinning, through
//!   CRASH's empirical coefficients α1…α5 of ρ*: [`spin::alphas`]; the lever
//!   arm of the tyre forces 0.5 l or √(ab) (1.4): [`spin::lever_arm`].
//! - **1.6c** spin time, the root of T² + 2 B T − C = 0: [`spin::spin_time`].
//! - **1.6a,b** separation speed U_s and yaw rate ψ̇_s, and **1.9** the
//!   closed loop on ρ* ([`spin::rho_star`]) with its cap
//!   [`spin::PAPER_RHO_CAP`]: [`spin::solve_revised`], the paper's solution.
//! - **CRASH3's run-out**: polynomials locked at ρ* = 0.25
//!   ([`spin::CRASH3_RHO_LOCK`]), the ±15 %/±30 % trial search and the skid
//!   switch ([`spin::CRASH3_SKID_RHO`], [`spin::CRASH3_SKID_ANGLE`]):
//!   [`spin::solve_crash3`]. The result of either: [`spin::Runout`].
//! - **Scene data** reduced to these inputs (courses, sideslip, ψ_s, s_s,
//!   s_f; what the paper leaves to the program): [`scene::reduce`],
//!   [`scene::course`], [`scene::sideslip`], [`scene::rotation`],
//!   [`scene::path_length`].
//!
//! ## 2. Impulse (momentum) solution, angular impacts (eqs. 2.1–2.7)
//!
//! - **2.1a,b** impact speeds from conservation of momentum:
//!   [`momentum::impact_speeds`]; how much 2.1 amplifies an error of the
//!   separation velocities, 1/|sin(ν_o1 − ν_o2)|: [`agreement::conditioning`].
//! - **2.2** closing velocity U_Δo, ξ_Δo: [`momentum::closing_velocity`]
//!   (Pol[x, y]: [`angle::pol`]).
//! - **2.3** speed change U_Δ, ξ_Δ of each vehicle: [`momentum::speed_change`];
//!   the PDOF β + ξ_Δ + 180°: [`momentum::pdof`], on a clock face:
//!   [`angle::clock`].
//! - **2.4** force angle from the normal ξ_r = ξ_n − PDOF:
//!   [`momentum::force_angle_from_normal`]; Coulomb's limit arctan μ_v:
//!   [`momentum::coulomb_limit`]; the normal of the damaged face:
//!   [`case::Face::normal`], of a corner damage: [`case::Damage::surface_normal`].
//! - **2.5** peak force F = U_Δ √(B L M): [`momentum::peak_force`]
//!   (Σ B L over a corner damage: [`case::Damage::stiffness_width`]).
//! - **2.6** separation speed at the crush centroids U_Δs, one vehicle's
//!   term: [`momentum::centroid_separation_term`].
//! - **2.7** restitution from the trajectories ε = −U_Δs / Σ(U_o cos ξ_Δ − h ψ̇_o):
//!   [`momentum::restitution_from_trajectories`], with
//!   [`momentum::centroid_approach_term`] for each term of its denominator.
//!
//! ## 3. Damage: stiffness and crush energy (eqs. 3.1–3.5)
//!
//! - **3.1b–d** A, B, G from a barrier test line and back:
//!   [`stiffness::from_barrier_line`], [`stiffness::to_barrier_line`];
//!   G = A²/2B: [`stiffness::square_completing_G`]; V_o from G:
//!   [`stiffness::intercept_from_G`]; the rotation about 30 mph (text after
//!   3.2b): [`stiffness::rotate_about_30_mph`]; US units of A, B, G:
//!   [`stiffness::us`].
//! - **3.2b** crush energy over segments of any widths:
//!   [`crush::crush_energy`].
//! - **3.2c,d** crush converted to an oblique crush direction:
//!   [`crush::oblique_profile`], and its energy without building it:
//!   [`crush::oblique_crush_energy`]; CRASH3's (1 + tan² α) instead (the
//!   1/cos² α of 4.3b): [`crush::crash3_oblique_factor`].
//! - **3.3** mean crush C* along the crush direction: [`crush::mean_crush`]
//!   (as measured, C̄: [`crush::mean_crush_measured`]).
//! - **3.4** restitution from the crush, ε' = 0.358 (1 − C**/36.8 in):
//!   [`damage::restitution_from_crush`] (constants
//!   [`damage::RESTITUTION_INTERCEPT`], [`damage::RESTITUTION_ZERO_CRUSH`]);
//!   **3.4a** from SMAC's coefficient of recovery:
//!   [`damage::restitution_from_recovery`].
//! - **3.5** crush force F_c' = L (A cos ξ_c + B C̄): [`crush::crush_force`].
//! - **The crush centroid** (CRASH3 computed it; the paper leaves it to the
//!   program): [`crush::centroid_on_face`], [`crush::centroid_in_body`]
//!   (through [`crush::face_to_body`], a point of a face in body axes),
//!   [`crush::damage_centroid`] (a corner damage, the paper's Figure 2c),
//!   [`crush::crushed_area`].
//!
//! ## 4. Damage dynamics: ΔV and restitution (eqs. 4.3–4.6)
//!
//! - **4.3a** closing speed of the crush centroids from damage,
//!   ż_o = Δż / (1 + ε): [`damage::centroid_closing_from_damage`].
//! - **4.3b** the equivalent energy E* = R_s Σ (E_c / cos² α) f(ε):
//!   [`damage::equivalent_energy`], with the scraping factor R_s:
//!   [`damage::scraping_factor`], and the rebound factor f(ε), (1 + ε)² or
//!   (1 + ε)/(1 − ε) ([`case::ReboundFactor`]): [`damage::rebound_factor`].
//! - **4.5a** signed lever arm h of the force line: [`damage::lever_arm`];
//!   **4.5b** effective mass factor γ = k² / (h² + k²):
//!   [`damage::effective_mass_factor`].
//! - **4.6a,b** speed change from E*: [`damage::delta_v_from_energy`]
//!   (U'_Δ2 = U'_Δ1 / R); the central impact's **4.4a,b** is the same with
//!   γ1 = γ2 = 1.
//! - **4.6c** separation yaw rate from damage: [`damage::yaw_rate_from_damage`].
//! - **4.6d** separation speed at the crush centroids from damage,
//!   U'_Δs = ε U'_Δ1 (γ1⁻¹ + R⁻¹ γ2⁻¹) / (1 + ε):
//!   [`damage::centroid_separation_from_damage`].
//!
//! ## 5. Approach speeds from damage (eq. 5.1)
//!
//! - **5.1** U'_o = U_s cos(ν_s − ν_o) − U'_Δ cos ξ_Δ, and its crosswise
//!   residual: [`damage::approach_speed_from_damage`]; the closing velocity
//!   inferred from them is 2.2 again ([`momentum::closing_velocity`]).
//!
//! ## Paired outputs and model error ([`agreement`])
//!
//! The paper's extended outputs: each quantity from site data and from
//! damage data ([`reconstruct::Reconstruction::pairs`], the rows of
//! [`agreement::PAIR_ROWS`], one [`agreement::PairKind`] per family). The
//! paper leaves the expected agreement "to be found by experience"; here a
//! pair disagrees when |damage − site| > k √(σ_site² + σ_damage² + σ_inputs²):
//! each branch's model error [`agreement::ModelError::sigma`], their sum
//! [`agreement::PairTolerance::sigma`], the defaults
//! [`agreement::DEFAULT_TOLERANCES`] scaled by the source of the stiffness
//! ([`agreement::stiffness_prior_factor`]) and by the conditioning of 2.1
//! ([`agreement::AgreementOptions::defaults_for`]); one pair judged:
//! [`agreement::judge`], all of a result: [`agreement::verdicts`], the
//! warning it raises: [`agreement::check`].
//!
//! # Modules
//!
//! | module | what it holds |
//! |---|---|
//! | [`case`] | the validated case: vehicles, trajectories, damage, options (SI) |
//! | [`reconstruct`] | a whole reconstruction: the site branch, the damage branch, the results and the pairs |
//! | [`spin`] | 1.1–1.9: slide, spin quadratic, closed loop on ρ*, CRASH3's search |
//! | [`momentum`] | 2.1–2.7: momentum solution, closing velocity, PDOF, Coulomb, peak force, restitution |
//! | [`stiffness`] | 3.1: A, B, G from barrier lines, rotation about 30 mph |
//! | [`crush`] | 3.2–3.5: crush energy, oblique conversion, mean crush, crush force, centroid |
//! | [`damage`] | 3.4, 4.3–5.1: restitution from crush, scraping, E*, effective mass, ΔV, yaw rate, approach speeds |
//! | [`agreement`] | the paired outputs judged against the branches' model errors |
//! | [`scene`] | scene coordinates → courses, spin angles, distances |
//! | [`surface`] | friction along the run-out: several surfaces, grades, wheel states |
//! | [`simulate`] | run-out simulation (not in the paper): a 3-DOF vehicle on four Coulomb tyres from separation to rest, and its inverse from the rest pose |
//! | [`uncertain`] | inputs with a distribution, read and written in place in a case |
//! | [`plausibility`] | valid but implausible inputs and results, flagged |
//! | [`warning`] | warnings: a stable code and a plain message |
//! | [`rules`] | the rules of the inputs written once for both case layers: intervals, the words of the choices |
//! | [`format`](mod@format) | numbers written for people: significant digits, shortest exact form |
//! | [`units`] | SI inside, US customary and metric at the edges: exact constants |
//! | [`angle`] | wrapping, Cartesian to polar, clock directions |
//! | [`trig`] | sin, cos, atan2 of our own: the same last bits on every platform and in SIMD lanes |
//!
//! # Example: a whole reconstruction
//!
//! A right-angle intersection impact built by hand: vehicle 1 east at
//! 30 mph, vehicle 2 north at 20 mph into vehicle 1's right side. The
//! separation velocities are made by a forward impulse exchange, so the
//! answer of the site branch is known; the crush is of the depth that such
//! an impact leaves, and the damage branch finds nearly the same speeds from
//! it. A [`case::Case`] built in code is trusted as a validated one:
//! keep the rules of the case format yourself (`docs/case-format.md`; the
//! crush profile's own, one more depth than segments and the damage width
//! their sum, are kept by [`case::CrushProfile`], which cannot be built
//! otherwise), or build it from a case file with the `crash-case` crate,
//! which checks them all.
//!
//! ```
//! use crash_core::case::{Body, Case, CrushProfile, Damage, Face, Mode, Options, Stiffness, Vehicle};
//! use crash_core::reconstruct::reconstruct;
//! use crash_core::stiffness::us;
//! use crash_core::units::{DEGREE, INCH, MPH, POUND_MASS};
//!
//! // A car of the given weight (lb) on the given course at impact (deg).
//! fn vehicle(name: &str, weight_lb: f64, course_deg: f64) -> Vehicle {
//!     Vehicle {
//!         name: name.into(),
//!         body: Body {
//!             mass: weight_lb * POUND_MASS,
//!             front_axle: 42.0 * INCH,
//!             rear_axle: 60.0 * INCH,
//!             yaw_radius: 48.0 * INCH,
//!             length: 180.0 * INCH,
//!             width: 70.0 * INCH,
//!             front_overhang: 38.0 * INCH,
//!         },
//!         approach_course: course_deg * DEGREE,
//!         approach_sideslip: 0.0,
//!         approach_yaw_rate: 0.0,
//!         separation_course: None,
//!         separation_speed: None,
//!         separation_yaw_rate: None,
//!         trajectory: None,
//!         damage: None,
//!         stopped: false,
//!         fixed: false,
//!         recorder: None,
//!     }
//! }
//!
//! // Crush depths (in) evenly over 60 in of one face, the PDOF estimated on
//! // the vehicle (deg), and the face's A, B, G (lb/in, lb/in², lb).
//! fn damage(face: Face, crush_in: &[f64], pdof_deg: f64, [a, b, g]: [f64; 3]) -> Damage {
//!     let depths = crush_in.iter().map(|c| c * INCH).collect();
//!     Damage {
//!         face,
//!         profile: CrushProfile::even(60.0 * INCH, depths).unwrap(),
//!         offset: 0.0,
//!         pdof: Some(pdof_deg * DEGREE),
//!         stiffness: Stiffness { A: us::a(a), B: us::b(b), G: us::g(g) },
//!         stiffness_source: Default::default(),
//!         scrape: 0.0,
//!         corner: None,
//!     }
//! }
//!
//! // Courses: east is 0°, north −90° (Y is 90° clockwise from X: south).
//! let (u1, u2) = (30.0 * MPH, 20.0 * MPH);
//! let mut v1 = vehicle("car", 3000.0, 0.0);
//! let mut v2 = vehicle("suv", 4200.0, -90.0);
//!
//! // Site data by a forward impulse exchange: an impulse P on vehicle 1
//! // along −110° (from 70° on its right side; −P on vehicle 2, from −20°
//! // on its front), |P| = M1 M2 / (M1 + M2) × 36 mph, so that
//! // ΔV1 = 36 × 4200/7200 = 21 mph and ΔV2 = 36 × 3000/7200 = 15 mph.
//! let (m1, m2) = (v1.body.mass, v2.body.mass);
//! let p = m1 * m2 / (m1 + m2) * 36.0 * MPH;
//! let (px, py) = (p * (-110.0 * DEGREE).cos(), p * (-110.0 * DEGREE).sin());
//! let after1 = (u1 + px / m1, py / m1);
//! let after2 = (-px / m2, -u2 - py / m2);
//! v1.separation_speed = Some(after1.0.hypot(after1.1));
//! v1.separation_course = Some(after1.1.atan2(after1.0));
//! v2.separation_speed = Some(after2.0.hypot(after2.1));
//! v2.separation_course = Some(after2.1.atan2(after2.0));
//!
//! // Damage data: vehicle 1's right side (CRASH3 class side coefficients),
//! // vehicle 2's front.
//! v1.damage = Some(damage(Face::Right, &[3.0, 8.0, 12.0, 12.0, 8.0, 3.0], 70.0, [143.0, 50.0, 203.0]));
//! v2.damage = Some(damage(Face::Front, &[10.0, 12.0, 13.0, 13.0, 12.0, 10.0], -20.0, [302.0, 47.0, 970.0]));
//!
//! let case = Case {
//!     title: "right-angle intersection".into(),
//!     units: Default::default(), // US customary, for display
//!     mode: Mode::Revised,
//!     vehicles: [v1, v2],
//!     options: Options::default(),
//!     together: false,
//!     derived: Vec::new(),
//!     uncertain: Vec::new(),
//! };
//! let rec = reconstruct(&case);
//!
//! let mph = |x: Option<f64>| x.map_or(f64::NAN, |x| x / MPH);
//! let (site, damage) = (&rec.site.vehicles, &rec.damage.vehicles);
//! for i in 0..2 {
//!     println!(
//!         "vehicle {}: impact speed {:.1} mph (site, 2.1) / {:.1} mph (damage, 5.1); \
//!          delta-V {:.1} mph (2.3) / {:.1} mph (4.6)",
//!         i + 1,
//!         mph(site[i].impact_speed),
//!         mph(damage[i].impact_speed),
//!         mph(site[i].delta_v),
//!         mph(damage[i].delta_v),
//!     );
//! }
//! for w in &rec.warnings {
//!     println!("[{}] {}", w.code, w.message);
//! }
//!
//! // The site branch returns the exchange it was fed: 30 and 20 mph at
//! // impact, 21 and 15 mph of delta-V.
//! let close = |x: Option<f64>, expected: f64| (x.unwrap() - expected).abs() < 1e-9 * expected;
//! let [s1, s2] = site;
//! assert!(close(s1.impact_speed, u1) && close(s2.impact_speed, u2));
//! assert!(close(s1.delta_v, 21.0 * MPH) && close(s2.delta_v, 15.0 * MPH));
//! // The damage branch conserves momentum too: ΔV1 M1 = ΔV2 M2 (4.6b).
//! let [d1, d2] = damage;
//! assert!(close(d2.delta_v.map(|dv| dv * m2), d1.delta_v.unwrap() * m1));
//! // From the crush alone it finds 21.0 and 15.0 mph of delta-V and, with
//! // the separation velocities, 30.0 and 20.0 mph at impact (5.1).
//! assert!((mph(d1.delta_v) - 21.0).abs() < 0.1);
//! assert!((mph(d1.impact_speed) - 30.0).abs() < 0.1);
//! assert!((mph(d2.impact_speed) - 20.0).abs() < 0.1);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod agreement;
pub mod angle;
pub mod case;
pub mod crush;
pub mod damage;
pub mod edr;
pub mod format;
pub mod momentum;
pub mod plausibility;
pub mod reconstruct;
pub mod rules;
pub mod scene;
pub mod simulate;
pub mod spin;
pub mod stiffness;
pub mod surface;
pub mod trig;
pub mod uncertain;
pub mod units;
pub mod warning;
