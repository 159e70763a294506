//! The verdict's test alone (`crash_mc::refine::test`, no refinement) on
//! the first N cases of seed 1, clean and with each plant (separation
//! course ±30/60/90°, crush × 2/3/4): how often the global test (T²) and
//! the single-input w-tests fire, their quantiles, and the plants against
//! their minimal detectable bias — how docs/validation.md's table "How the
//! rule was reached" was measured.
//!
//! cargo run --release -p crash-validate --example verdict_explore [-- N [GAUSS_NEWTON_STEPS [SIGMA STATED]]]
//!
//! SIGMA and STATED set a world of better stiffness: the true stiffness
//! population's σ of each line factor (default 0.29, the class spread) and
//! the relative sd stated for A and B (default 0.15).
use crash_core::units::DEGREE;
use crash_validate::generate::generate;
use crash_validate::measure::{measure, measured_case, planted, Plant};
use crash_validate::population::StiffnessPopulation;
use crash_validate::study::case_rng;
use crash_validate::StudyOptions;
use rand_core::Rng;

#[derive(Clone, Debug)]
struct Rec {
    name: String,
    t2: f64,
    limit: f64,
    dof: usize,
    maxw: f64,
    top: String,
    planted_w: f64,
    mdb: f64,
    ok: bool,
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(120);
    let iters: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(10);
    let arg = |i: usize| std::env::args().nth(i).and_then(|a| a.parse::<f64>().ok());
    let mut opts = StudyOptions::default();
    if let (Some(sigma), Some(stated)) = (arg(3), arg(4)) {
        opts.generate.population = StiffnessPopulation::both(sigma);
        opts.errors.stiffness = stated;
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut all: Vec<(usize, Vec<Rec>)> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= n {
                            break out;
                        }
                        out.push((i, case_records(&opts, i, iters)));
                    }
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    all.sort_by_key(|x| x.0);
    for k in 0..all[0].1.len() {
        summarize(&all, k);
    }
}

/// Case `i` of the study, clean and with each plant: one record each.
fn case_records(opts: &StudyOptions, i: usize, iters: usize) -> Vec<Rec> {
    let mut rng = case_rng(opts.seed, i);
    let truth = generate(&mut rng, &opts.generate);
    let m = measure(&truth, &opts.errors, &mut rng);
    let case = measured_case(&truth, &m, &opts.errors, format!("c{i}"));
    let v1 = (rng.next_u64() & 1) as usize;
    let sign = if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
    let v2 = (rng.next_u64() & 1) as usize;
    let mut scen: Vec<(String, Option<Plant>)> = vec![("clean".into(), None)];
    for deg in [30.0, 60.0, 90.0] {
        let offset = sign * deg * DEGREE;
        scen.push((
            format!("course {deg}"),
            Some(Plant::SeparationCourse { vehicle: v1, offset }),
        ));
    }
    for f in [2.0, 3.0, 4.0] {
        scen.push((format!("crush x{f}"), Some(Plant::Crush { vehicle: v2, factor: f })));
    }
    scen.into_iter()
        .map(|(name, p)| {
            let c = match p {
                Some(p) => planted(&case, p),
                None => case.clone(),
            };
            record(name, &c, p, iters)
        })
        .collect()
}

/// The verdict's test on one case, and how the planted input fared in it.
fn record(name: String, c: &crash_core::case::Case, p: Option<Plant>, iters: usize) -> Rec {
    let Ok(t) = crash_mc::refine::test(c, iters) else {
        return Rec {
            name,
            t2: 0.0,
            limit: 0.0,
            dof: 0,
            maxw: 0.0,
            top: String::new(),
            planted_w: 0.0,
            mdb: f64::NAN,
            ok: false,
        };
    };
    // The suspects that are the planted input (or a depth of the planted profile).
    let planted_suspects = || {
        t.suspects.iter().filter(move |s| match p {
            Some(p @ Plant::SeparationCourse { .. }) => p.moved(&s.path, c.units),
            Some(Plant::Crush { vehicle, .. }) => s.path == format!("vehicle[{}].damage.crush", vehicle + 1),
            None => false,
        })
    };
    Rec {
        mdb: planted_suspects().map(|s| s.detectable).fold(f64::NAN, f64::min),
        planted_w: planted_suspects().map(|s| s.w.abs()).fold(0.0, f64::max),
        name,
        t2: t.statistic,
        limit: t.limit,
        dof: t.degrees_of_freedom,
        maxw: t.suspects.first().map_or(0.0, |s| s.w.abs()),
        top: t.suspects.first().map(|s| s.path.clone()).unwrap_or_default(),
        ok: true,
    }
}

fn quantile(v: &[f64], p: f64) -> f64 {
    v[((v.len() - 1) as f64 * p) as usize]
}

fn sorted(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Print scenario `k`'s rates over every case.
fn summarize(all: &[(usize, Vec<Rec>)], k: usize) {
    let wl = crash_mc::refine::W_LIMIT;
    let flagged = |r: &Rec| r.maxw > wl || r.t2 > r.limit;
    let recs: Vec<&Rec> = all.iter().map(|(_, r)| &r[k]).filter(|r| r.ok).collect();
    let nn = recs.len() as f64;
    let share = |f: &dyn Fn(&Rec) -> bool| 100.0 * recs.iter().filter(|r| f(r)).count() as f64 / nn;
    let t2r = sorted(recs.iter().map(|r| r.t2 / r.limit));
    let mw = sorted(recs.iter().map(|r| r.maxw));
    let dof: f64 = recs.iter().map(|r| r.dof as f64).sum::<f64>() / nn;
    println!(
        "{:<12} n={} dof={:.1} global {:.1}% w {:.1}% union {:.1}% planted-w {:.1}% | T2/lim q50 {:.2} q90 {:.2} q99 {:.2} | maxw q50 {:.2} q90 {:.2} q99 {:.2}",
        recs[0].name, nn, dof,
        share(&|r| r.t2 > r.limit), share(&|r| r.maxw > wl), share(&flagged), share(&|r| r.planted_w > wl),
        quantile(&t2r, 0.5), quantile(&t2r, 0.9), quantile(&t2r, 0.99),
        quantile(&mw, 0.5), quantile(&mw, 0.9), quantile(&mw, 0.99)
    );
    if k == 0 {
        let mut tops: std::collections::BTreeMap<String, usize> = Default::default();
        for r in recs.iter().filter(|r| flagged(r)) {
            *tops.entry(r.top.clone()).or_default() += 1;
        }
        println!("  clean alarms by top suspect: {tops:?}");
        let idx: Vec<usize> = all.iter().filter(|(_, r)| flagged(&r[0])).map(|(i, _)| *i).collect();
        println!("  clean alarm cases: {idx:?}");
        return;
    }
    let md = sorted(recs.iter().map(|r| r.mdb).filter(|x| x.is_finite()));
    if md.is_empty() {
        return;
    }
    // The plant's size in the units of its minimal detectable bias.
    let size = if recs[0].name.starts_with("course") {
        recs[0].name[7..].parse::<f64>().unwrap() / 5.0
    } else {
        let f: f64 = recs[0].name[7..].parse().unwrap();
        1.0 - 1.0 / f
    };
    let det: Vec<&&Rec> = recs.iter().filter(|r| r.mdb < size).collect();
    let fl = det.iter().filter(|r| flagged(r)).count();
    println!(
        "  planted MDB q10 {:.2} q50 {:.2} q90 {:.2} (plant {:.2}); plant > MDB in {} cases, flagged {}",
        quantile(&md, 0.1),
        quantile(&md, 0.5),
        quantile(&md, 0.9),
        size,
        det.len(),
        fl
    );
}
