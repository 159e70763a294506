//! Every warning code once: what it means in plain words and what to check.
//! The HTML report prints these beside each warning's own message (which
//! quotes the case's values); the readable report and `docs/output.md` use
//! the same codes, so a code cannot be explained one way here and another
//! there (a test holds the three lists together).

use crash_core::warning::Code;

/// The plain explanation of one warning code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Help {
    /// The stable code, as `crash run --json` writes it.
    pub code: Code,
    /// What happened, in plain words.
    pub meaning: &'static str,
    /// What to check in the case.
    pub check: &'static str,
}

const fn h(code: Code, meaning: &'static str, check: &'static str) -> Help {
    Help { code, meaning, check }
}

/// All warning codes of `crash-core`, in the order of `docs/output.md`.
pub const WARNINGS: &[Help] = &[
    h(
        Code::NoSiteData,
        "A separation speed or course is missing, so there is no momentum solution: every site-data output (2.1–2.7) is blank.",
        "Give both vehicles a [vehicle.trajectory] (or separation_speed) and a separation_course, or scene data from which they are derived.",
    ),
    h(
        Code::AxialImpact,
        "The approach courses are nearly parallel or opposed (head-on, rear-end): conservation of momentum alone cannot split the speeds, so there is no momentum solution.",
        "Nothing is wrong: read the impact speeds from the damage solution (5.1). Check the approach courses if the impact was not axial.",
    ),
    h(
        Code::CoursesClose,
        "The approach courses are less than 20° from parallel or opposed: the momentum solution (2.1) divides by a small sine and small input errors give large speed errors.",
        "Rely on the damage solution (5.1) and compare; check the approach courses and the separation courses closely.",
    ),
    h(
        Code::NegativeImpactSpeed,
        "The momentum solution gives a vehicle a negative impact speed, which is physically impossible.",
        "Check the separation courses and speeds (a course off by 180°, a run-out too short or too long) and the approach courses.",
    ),
    h(
        Code::MomentumInconsistent,
        "An arithmetic check of 2.3 failed: the two speed changes are not opposed in space or not in the mass ratio.",
        "This points at a defect in the program, not in the case: report it with the case file.",
    ),
    h(
        Code::MomentumRejected,
        "CRASH3's common-velocity check: the mass centres separate along the force line faster than about 4 mph, and CRASH3 rejects the momentum solution.",
        "Compare with the revised mode, which keeps the momentum solution and checks the rebound at the crush centroids instead; check the separation speeds and courses.",
    ),
    h(
        Code::CoulombExceeded,
        "The force direction found from momentum is further from the damaged surface's normal than friction between the vehicles can turn it (arctan μ_v, about 29°).",
        "Reconsider the inputs: approach and separation courses, separation speeds (friction, distances, spin angles) and masses. The damage branch uses the estimated PDOF instead.",
    ),
    h(
        Code::PdofDisagrees,
        "The PDOF from the momentum solution and the PDOF estimated on the vehicle differ by more than the tolerance (15°).",
        "Check the PDOF estimate against the crush pattern and scrape marks, and the site data behind the momentum solution.",
    ),
    h(
        Code::PdofLimited,
        "The estimated PDOF is further from the surface normal than Coulomb's friction limit allows; it was limited to that angle.",
        "Check the estimated PDOF and the damaged face; if scraping was heavy, a larger intervehicle friction μ_v may be justified.",
    ),
    h(
        Code::PdofNotColinear,
        "The force directions used for the two vehicles are not opposed in space, as one force acting on both must be.",
        "Check both estimated PDOFs together with the headings at impact (courses and sideslips).",
    ),
    h(
        Code::ReboundExceeded,
        "The crush centroids separate faster (2.6) than the rebound limit (about 15 mph): more rebound than crushed structures give.",
        "Check the separation speeds and courses (run-out distances, friction, spin angles) and the damage location.",
    ),
    h(
        Code::RestitutionImplausible,
        "The coefficient of restitution from the trajectories (2.7) is outside 0 to 1: the site data describe an impossible separation.",
        "Check the separation speeds and courses, the separation yaw rates and the damage location (lever arms).",
    ),
    h(
        Code::NoCentroid,
        "2.6 and 2.7 need the crush centroid (damage location) of both vehicles; without it they are blank.",
        "Give [vehicle.damage] with face, width and offset for both vehicles.",
    ),
    h(
        Code::YawRateAssumedZero,
        "A vehicle has no separation yaw rate (no trajectory and none given): it is taken as 0 in 2.6.",
        "Give its trajectory or separation_yaw_rate if it rotated after the impact.",
    ),
    h(
        Code::NoDamageData,
        "A vehicle in the impact has no damage data, so there is no damage solution (3–5).",
        "Give [vehicle.damage] for every vehicle in the impact (a vehicle without measured crush may give its face, width and offset only).",
    ),
    h(
        Code::ObliqueProfileInvalid,
        "Converting the crush to the oblique force direction (3.2d) gives a zero or negative segment width: the profile is too steep for that angle.",
        "Check the PDOF used (too oblique?) and the crush depths; the [options] oblique = \"factor\" treatment avoids the conversion.",
    ),
    h(
        Code::ScrapeBelowFrictionLimit,
        "Scraping is given, but the force is well inside the friction angle: scraping means the friction limit was reached.",
        "Check the scrape length and the PDOF: either the force was more oblique or the vehicles did not slide on each other.",
    ),
    h(
        Code::SeparationSpeedGiven,
        "A separation speed given in the case overrides the one the run-out gives (1.6a).",
        "Nothing is wrong if intended; compare the two values quoted in the message.",
    ),
    h(
        Code::NoSpinSolution,
        "The spin equations (1.6c) have no real positive root, or their solution gives a negative separation speed: the spin distance is too short for the spin angle and final translation.",
        "Check the spin angle, spin distance, final translation, friction and braking of the run-out.",
    ),
    h(
        Code::FixedObject,
        "One \"vehicle\" is a barrier or fixed object: momentum is not conserved between the two, so the impact speed comes from the damage alone (5.1).",
        "Nothing is wrong if intended; give the vehicle's separation speed and course for 5.1.",
    ),
    h(
        Code::BothStopped,
        "Both vehicles are marked stopped: there was no impact to reconstruct.",
        "Mark only the vehicle that was standing still as stopped.",
    ),
    h(
        Code::StoppedResidual,
        "With one vehicle stopped, the momentum across the other's course is more than 10 % of its impact speed: the separation data and the approach course disagree.",
        "Check the separation courses and speeds and the moving vehicle's approach course.",
    ),
    h(
        Code::CombinedRunout,
        "The vehicles did not separate: vehicle 1's trajectory is solved for the two as one rigid body, an approximation of the paper's non-separation case.",
        "Nothing is wrong if they stayed together; the message gives the combined yaw radius used.",
    ),
    h(
        Code::SecondRunoutIgnored,
        "The vehicles did not separate, yet vehicle 2 has its own trajectory or separation data: they are not used.",
        "Give the combined run-out as vehicle 1's trajectory and remove vehicle 2's, or set together = false.",
    ),
    h(
        Code::ContourReconstructed,
        "A vehicle has no crush data: its contour was reconstructed to match the other vehicle's crush force (3.5), as the paper suggests.",
        "Measure the crush if the vehicle can still be inspected; check the damage width and offset given for it.",
    ),
    h(
        Code::AxialSimplification,
        "ξ_Δ was taken as exactly 0° or 180° in 5.1 for a nearly axial impact (the option axial_simplification).",
        "Nothing is wrong if intended; switch the option off to use the directions as found.",
    ),
    h(
        Code::NoSpeedChange,
        "The momentum solution gives no speed change (the separation velocities equal the approach velocities), so no force direction.",
        "Check the separation speeds and courses: they describe no impact.",
    ),
    h(
        Code::ImplausibleInput,
        "An input is valid but outside the range reconstructions meet (weight, yaw radius, friction, crush depth, G against A²/2B, scrape, ε).",
        "Check the value and its unit against the measurement or the vehicle's specification.",
    ),
    h(
        Code::ImplausibleResult,
        "A result is outside the range of real collisions (impact speed above 150 mph or delta-V above 100 mph).",
        "Check the inputs that feed it: run-out distances and friction, stiffness coefficients, crush depths, units.",
    ),
    h(
        Code::NoFinalDeceleration,
        "The braking fraction θ is 0 but a final translation s_f is given: nothing would slow the vehicle over it.",
        "Give θ (about 0.01–0.02 for free rolling) or the final translation's drag factor.",
    ),
    h(
        Code::SpinNotConverged,
        "The iteration on ρ* (1.9) did not converge within its round limit; the last result is kept.",
        "Check the run-out inputs for an unusual combination (very small spin with long travel, extreme braking).",
    ),
    h(
        Code::SpinBelowFit,
        "The spin angle is below 20°, under the range of CRASH's spin fit, and the braking fraction θ is below 1: the spin polynomials then give about the sideways-sliding speed whatever θ is, while ψ_s = 0 gives the θ-slide. The message quotes both.",
        "Check the spin angle: a vehicle that essentially slid on its wheels is better given ψ_s = 0 with its θ; one that slid sideways, θ = 1.",
    ),
    h(
        Code::PdofFromUndamagedSide,
        "The estimated PDOF is more than 90° from the outward normal of the damaged face: the force would come from the undamaged side.",
        "Check the PDOF's convention (the direction the force comes from: dead ahead 0, from the right 90, clockwise positive) and the damaged face.",
    ),
    h(
        Code::Crash3GReplaced,
        "CRASH3 mode takes G = A²/(2B), as CRASH3 always did; the G given differs from it and is not used in this mode.",
        "Nothing, if CRASH3's answer is wanted; revised mode uses the given G.",
    ),
    h(
        Code::ScrapeDominates,
        "The scraping factor R_s (4.3b) is above 2: the energy from intervehicle sliding exceeds the crush energy, so ΔV rests mostly on the scrape lengths and μ_v. R_s = 1 + z_s/z_c grows without bound as the mean crush goes to 0.",
        "Check the scrape lengths and μ_v; compare the damage ΔV with the site branch's.",
    ),
    h(
        Code::SpinOutsideFit,
        "The endwise time t1 exceeds the spin time T (t2 < 0): a large spin with heavy braking lies outside the SMAC fit behind 1.4–1.6.",
        "Treat the separation speed with caution; check the spin angle and the braking fraction.",
    ),
    h(
        Code::PairsDisagree,
        "The two halves of a paired output (site data against damage data) differ by more than the tolerance: k σ (k = 2 by default), σ combining the two branches' model errors and, when the case has uncertain inputs, the spread they imply. The message names each such pair, its two values, the difference and the tolerance; the report adds the inputs that would move it most.",
        "An input behind one of the halves is probably wrong: check those the report names (trajectories, courses, stiffness, crush, PDOF). Give the measured inputs their uncertainty and run `crash refine CASE` to reconcile the pairs within it, or to learn that they cannot be; the tolerances are options agreement_sigmas and [options.model_error] (docs/output.md).",
    ),
    h(
        Code::RecorderIncomplete,
        "The event data recorder marks the event incomplete: its delta-V may miss the end of the pulse (rebound after the recording stopped) or a later impact of a multi-event crash, and read low.",
        "Read the recorder's delta-V as a lower bound; check whether the module locked a later event, and weigh the site and damage values more (docs/edr.md, Limits).",
    ),
    h(
        Code::RecorderWindowShort,
        "The crash pulse estimated from the vehicle's deepest crush and its recorded delta-V (T ≈ 2 C/ΔV) lasts longer than the recorder's window: the recorded delta-V may stop before the pulse ends and read low.",
        "Prefer the site and damage delta-V where they are larger; a longer window (Part 563: 250 ms) or the module's full pulse data settle it (docs/edr.md, Limits).",
    ),
    h(
        Code::RecorderSpeedBraking,
        "The vehicle was braking between the recorded pre-crash speed and impact: a recorder's speed comes from the wheel speeds, which under braking (wheel slip, ABS cycling) depart from the vehicle's, and the impact speed also depends on the deceleration assumed.",
        "Check the recorded speed against the site data (the triple's site half) and state the deceleration's uncertainty; the recorder's pre-crash samples (0.5 s apart) and brake switch give the braking's start (docs/edr.md, Limits).",
    ),
    h(
        Code::RecorderRange,
        "A recorded value is at or beyond the range 49 CFR § 563.8 requires (±100 km/h delta-V, 0–200 km/h speed): it may be clipped, and the stated accuracy does not apply there.",
        "Treat the value as a bound; give it a wider uncertainty ({ value, sd }) or leave it out.",
    ),
    h(
        Code::SiteFromRecorder,
        "A vehicle's separation speed was not given: the momentum solution used the other vehicle's recorded impact speed (the momentum with a known speed, as with a stopped vehicle) to find it and the other impact speed; that vehicle's site impact speed is then the recorder's, not independent evidence.",
        "Measure the run-out if it can be had: with it the momentum solution is over-determined and the recorder is checked against it (docs/edr.md, Over-determined momentum).",
    ),
    h(
        Code::RecorderDisagrees,
        "A recorded value (impact speed, longitudinal or lateral delta-V) differs from the site or the damage value by more than k σ, σ combining the recorder's accuracy (49 CFR § 563.8, or the case's) and the branch's model error.",
        "Check the recorder's limits (incomplete event, short window, braking, the module's location) and the inputs behind the branch's value; the report's recorder table gives each difference (docs/edr.md).",
    ),
    h(
        Code::RecorderMomentumResidual,
        "With a vehicle's impact speed recorded and both run-outs known, momentum is over-determined: the momentum left across the other vehicle's course, as a speed, exceeds k σ of the recorder's accuracy and the site's model error.",
        "The recorder, the separation data and the approach courses do not all agree: check the approach courses and separation courses first, then the recorded speed (docs/edr.md, Over-determined momentum).",
    ),
];

/// The explanation of a warning code.
pub fn help(code: Code) -> Option<&'static Help> {
    WARNINGS.iter().find(|h| h.code == code)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn every_code_of_the_physics_is_explained_once() {
        // The compiler holds the physics to `Code`; here every variant has
        // exactly one explanation, in the order of `Code::ALL`.
        let here: Vec<Code> = WARNINGS.iter().map(|h| h.code).collect();
        assert_eq!(here, Code::ALL.to_vec());
    }

    #[test]
    fn the_list_matches_docs_output_md() {
        let doc = include_str!("../../../docs/output.md");
        let table = &doc[doc.find("## Warning codes").expect("the warning table")..];
        let documented: BTreeSet<&str> = table
            .lines()
            .filter_map(|l| l.strip_prefix("| `"))
            .filter_map(|l| l.split('`').next())
            .collect();
        let here: BTreeSet<&str> = WARNINGS.iter().map(|h| h.code.as_str()).collect();
        assert_eq!(documented, here);
    }

    #[test]
    fn string_forms_read_back() {
        for c in Code::ALL {
            assert_eq!(Code::parse(c.as_str()), Some(c));
        }
        assert_eq!(Code::parse("no_such_code"), None);
    }
}
