//! Exploration (temporary): one case's verdict test in detail.
use crash_core::units::DEGREE;
use crash_validate::generate::generate;
use crash_validate::measure::{measure, measured_case, planted, Plant};
use crash_validate::study::case_rng;
use crash_validate::StudyOptions;
use rand_core::Rng;

fn main() {
    let i: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(0);
    let which: String = std::env::args().nth(2).unwrap_or_else(|| "clean".into());
    let opts = StudyOptions::default();
    let mut rng = case_rng(opts.seed, i);
    let truth = generate(&mut rng, &opts.generate);
    let m = measure(&truth, &opts.errors, &mut rng);
    let case = measured_case(&truth, &m, &opts.errors, format!("c{i}"));
    let v1 = (rng.next_u64() & 1) as usize;
    let sign = if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
    let v2 = (rng.next_u64() & 1) as usize;
    let c = match which.as_str() {
        "course" => planted(&case, Plant::SeparationCourse { vehicle: v1, offset: sign * 30.0 * DEGREE }),
        "crush" => planted(&case, Plant::Crush { vehicle: v2, factor: std::env::var("F").ok().and_then(|f| f.parse().ok()).unwrap_or(2.0) }),
        _ => case.clone(),
    };
    let t = crash_mc::refine::test(&c, std::env::var("IT").ok().and_then(|f| f.parse().ok()).unwrap_or(0)).unwrap();
    println!("T2 {:.2} limit {:.2} dof {}", t.statistic, t.limit, t.degrees_of_freedom);
    for s in t.suspects.iter().take(8) {
        println!("  {:<40} w {:+.2} moved {:+.2}", s.path, s.w, s.moved);
    }
    for (d, sd, si) in &t.differences { println!("  d {d:+.3} sd {sd:.3} inputs {si:.3} z {:+.2}", d / sd); }
    let rec = crash_core::reconstruct::reconstruct(&c);
    for p in rec.pairs() {
        println!("  {:?} {:?} site {:?} damage {:?}", p.kind, p.vehicle, p.site, p.damage);
    }
    println!("truth {:#?}", truth.vehicles.iter().map(|v| (v.impact_speed, v.delta_v)).collect::<Vec<_>>());
    for u in &c.uncertain { println!("  {} {}", u.path, u.nominal); }
}
