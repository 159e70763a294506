//! The generator's truth obeys the program's physics: with the true inputs
//! (true stiffness, crush, masses, separation, restitution) both branches
//! reproduce every true value.

use crash_core::reconstruct::reconstruct;
use crash_validate::generate::{generate, GenOptions};
use crash_validate::measure::true_case;
use crash_validate::study::case_rng;

#[test]
fn both_branches_reproduce_the_truth_from_the_true_inputs() {
    let options = GenOptions {
        near_axial_share: 0.0,
        ..Default::default()
    };
    for index in 0..200 {
        let mut rng = case_rng(7, index);
        let truth = generate(&mut rng, &options);
        let case = true_case(&truth);
        let rec = reconstruct(&case);
        for i in 0..2 {
            let t = &truth.vehicles[i];
            let (v, d) = (&rec.site.vehicles[i], &rec.damage.vehicles[i]);
            let close = |what: &str, x: Option<f64>, y: f64| {
                let x = x.unwrap_or_else(|| panic!("case {index}, vehicle {}: no {what}: {:?}", i + 1, rec.warnings));
                assert!(
                    (x - y).abs() <= 1e-9 * y.abs().max(1.0),
                    "case {index}, vehicle {}: {what} {x} against the truth {y}; {:?}",
                    i + 1,
                    rec.warnings
                );
            };
            close("impact speed (2.1)", v.impact_speed, t.impact_speed);
            close("impact speed (5.1)", d.impact_speed, t.impact_speed);
            close("delta-V (2.3)", v.delta_v, t.delta_v);
            close("delta-V (4.6)", d.delta_v, t.delta_v);
            close("PDOF (2.3)", v.pdof, t.pdof);
            close("PDOF used by the damage branch", d.pdof, t.pdof);
            close("crush energy (3.2b)", d.crush_energy, t.crush_energy);
            close("yaw rate (4.6c)", d.yaw_rate, t.separation_yaw_rate);
        }
        let eps = truth.restitution;
        let r = rec.site.restitution.unwrap();
        assert!(
            (r - eps).abs() < 1e-9,
            "case {index}: restitution 2.7 {r} against {eps}"
        );
        assert!(
            (rec.damage.equivalent_energy.unwrap() - truth.equivalent_energy).abs() < 1e-6 * truth.equivalent_energy
        );
    }
}
