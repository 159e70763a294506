//! The pair "spin analysis vs simulation" as evidence for the refinement
//! (issue 18): a case whose two halves disagree is moved toward agreement,
//! and the simulation's first-order move agrees with a fresh inverse at the
//! refined inputs; a case without scene data refines exactly as before.

mod common;

use crash_core::agreement::SimulationPair;
use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::scene::Scene;
use crash_core::simulate::case::simulation_pairs;
use crash_core::uncertain::Target;
use crash_core::units::{LengthKind, DEGREE, FOOT};
use crash_mc::{refine, refine_surveyed};

const SCENE: &str = include_str!("../../../examples/scene-intersection.toml");

/// examples/scene-intersection.toml with the sedan fully braked (θ = 1:
/// its yaw-rate pair then disagrees, 76.7 against 50.1°/s, limit ± 25.5),
/// both frictions uncertain (sd 0.05) and the sedan's spin angle and spin
/// distance (sd 10°, 1 ft; the simulation reads the surveyed poses, not
/// these).
fn disagreeing() -> (Case, [Option<Scene>; 2]) {
    let text = SCENE.replacen("braking = 0.3", "braking = 1.0", 1);
    let (mut c, scenes) = crash_case::parse_case_with_scenes(&text, crash_case::Format::Toml).unwrap();
    let inf = f64::INFINITY;
    for i in 0..2 {
        let t = Target::Friction(i);
        let d = common::normal(&c, t, 0.05, 0.1, 1.5);
        common::give(&mut c, t, d);
    }
    let t = Target::SpinAngle(0);
    let d = common::normal(&c, t, 10.0 * DEGREE, -inf, inf);
    common::give(&mut c, t, d);
    let t = Target::SpinDistance(0);
    let d = common::normal(&c, t, FOOT, 0.0, inf);
    common::give(&mut c, t, d);
    (c, scenes)
}

/// Σ (difference/σ)² of the simulation pair of `case` (a fresh inverse).
fn chi2(rows: &[SimulationPair]) -> f64 {
    rows.iter().map(|p| (p.difference / p.sigma).powi(2)).sum()
}

fn pairs(case: &Case, scenes: &[Option<Scene>; 2]) -> Vec<SimulationPair> {
    simulation_pairs(case, &reconstruct(case), scenes).pairs
}

#[test]
fn refine_moves_a_disagreeing_simulation_pair_toward_agreement() {
    let (case, scenes) = disagreeing();
    let before = pairs(&case, &scenes);
    assert_eq!(before.len(), 4, "U_s and ψ̇_s of both vehicles");
    assert!(
        before.iter().any(|p| p.disagrees),
        "the case must start disagreeing: {before:#?}"
    );

    let surveyed = refine_surveyed(&case, &scenes).unwrap();
    let plain = refine(&case).unwrap();
    assert_eq!(surveyed.simulation_pairs.len(), 4);
    assert!(plain.simulation_pairs.is_empty());

    // Re-simulated at the refined inputs (a fresh inverse, not the
    // refinement's first-order move).
    let after = pairs(&surveyed.refined_case(&case).unwrap(), &scenes);
    let after_plain = pairs(&plain.refined_case(&case).unwrap(), &scenes);
    let (b, a, p) = (chi2(&before), chi2(&after), chi2(&after_plain));
    assert!(a < 0.7 * b, "Σ (d/σ)²: before {b}, after {a}");
    assert!(a < p, "with the pair as evidence {a}, without {p}");
    assert!(after.iter().all(|p| !p.disagrees), "{after:#?}");

    // The refinement's first-order simulation against the fresh inverse: to
    // a tenth of the pair's σ.
    for (row, fresh) in surveyed.simulation_pairs.iter().zip(&after) {
        let si = |v: f64| case.units.to_si(v, fresh.quantity.dimension(), LengthKind::Vehicle);
        let off = (si(row.after.simulation) - fresh.simulation).abs();
        assert!(
            off < 0.1 * fresh.sigma,
            "{}: first order off by {off} (σ {})",
            row.nominal.quantity,
            fresh.sigma
        );
        let d = si(row.after.difference.unwrap());
        assert!(
            (d - fresh.difference).abs() < 0.1 * fresh.sigma,
            "{}",
            row.nominal.quantity
        );
    }
    // The spin angle, which only the spin analysis reads, moved down (the
    // sedan's 1.6b yaw rate is above the simulation's).
    let moved = |r: &crash_mc::Refinement| {
        r.inputs
            .iter()
            .find(|m| m.path == "vehicle[1].trajectory.spin_angle")
            .unwrap()
            .moved_sd
    };
    assert!(
        moved(&surveyed) < moved(&plain) - 0.2,
        "{} vs {}",
        moved(&surveyed),
        moved(&plain)
    );
}

#[test]
fn without_scene_data_the_refinement_is_unchanged() {
    // No scene: refine_surveyed is refine, every number bit for bit.
    let case = common::intersection_ten_inputs();
    let plain = refine(&case).unwrap();
    let surveyed = refine_surveyed(&case, &[None, None]).unwrap();
    assert_eq!(plain, surveyed);
    assert_eq!(plain.refined_si, surveyed.refined_si);
    assert!(surveyed.simulation_pairs.is_empty());
    // A scene case read without its scenes has no simulation rows either.
    let (case, _) = disagreeing();
    let a = refine(&case).unwrap();
    assert_eq!(a, refine_surveyed(&case, &[None, None]).unwrap());
}
