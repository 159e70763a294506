//! The verdict's test alone (`crash_mc::refine::test`, no refinement) on
//! the first N cases of seed 1, clean and with each plant (separation
//! course ±30/60/90°, crush × 2/3/4): how often the global test (T²) and
//! the single-input w-tests fire, their quantiles, and the plants against
//! their minimal detectable bias — how docs/validation.md's table "How the
//! rule was reached" was measured.
//!
//! cargo run --release -p crash-validate --example verdict_explore [-- N [GAUSS_NEWTON_STEPS]]
use crash_core::units::DEGREE;
use crash_validate::generate::generate;
use crash_validate::measure::{measure, measured_case, planted, Plant};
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
    let opts = StudyOptions::default();
    let iters: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(10);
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
                        let mut rng = case_rng(opts.seed, i);
                        let truth = generate(&mut rng, &opts.generate);
                        let m = measure(&truth, &opts.errors, &mut rng);
                        let case = measured_case(&truth, &m, &opts.errors, format!("c{i}"));
                        let v1 = (rng.next_u64() & 1) as usize;
                        let sign = if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
                        let v2 = (rng.next_u64() & 1) as usize;
                        let mut scen: Vec<(String, Option<Plant>)> = vec![("clean".into(), None)];
                        for deg in [30.0, 60.0, 90.0] {
                            scen.push((
                                format!("course {deg}"),
                                Some(Plant::SeparationCourse {
                                    vehicle: v1,
                                    offset: sign * deg * DEGREE,
                                }),
                            ));
                        }
                        for f in [2.0, 3.0, 4.0] {
                            scen.push((format!("crush x{f}"), Some(Plant::Crush { vehicle: v2, factor: f })));
                        }
                        let mut recs = Vec::new();
                        for (name, p) in scen {
                            let c = match p {
                                Some(p) => planted(&case, p),
                                None => case.clone(),
                            };
                            let r = crash_mc::refine::test(&c, iters);
                            let rec = match r {
                                Ok(t) => {
                                    let top = t.suspects.first().map(|s| s.path.clone()).unwrap_or_default();
                                    let pw = p.map_or(0.0, |p| {
                                        t.suspects
                                            .iter()
                                            .filter(|s| match p {
                                                Plant::SeparationCourse { .. } => p.moved(&s.path, c.units),
                                                Plant::Crush { vehicle, .. } => {
                                                    s.path == format!("vehicle[{}].damage.crush", vehicle + 1)
                                                }
                                            })
                                            .map(|s| s.w.abs())
                                            .fold(0.0, f64::max)
                                    });
                                    let mdb = p.map_or(f64::NAN, |p| {
                                        t.suspects
                                            .iter()
                                            .filter(|s| match p {
                                                Plant::SeparationCourse { .. } => p.moved(&s.path, c.units),
                                                Plant::Crush { vehicle, .. } => {
                                                    s.path == format!("vehicle[{}].damage.crush", vehicle + 1)
                                                }
                                            })
                                            .map(|s| s.detectable)
                                            .fold(f64::NAN, f64::min)
                                    });
                                    Rec {
                                        mdb,
                                        name,
                                        t2: t.statistic,
                                        limit: t.limit,
                                        dof: t.degrees_of_freedom,
                                        maxw: t.suspects.first().map_or(0.0, |s| s.w.abs()),
                                        top,
                                        planted_w: pw,
                                        ok: true,
                                    }
                                }
                                Err(_) => Rec {
                                    name,
                                    t2: 0.0,
                                    limit: 0.0,
                                    dof: 0,
                                    maxw: 0.0,
                                    top: String::new(),
                                    planted_w: 0.0,
                                    mdb: f64::NAN,
                                    ok: false,
                                },
                            };
                            recs.push(rec);
                        }
                        out.push((i, recs));
                    }
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    all.sort_by_key(|x| x.0);
    let ns = all[0].1.len();
    let wl = crash_mc::refine::W_LIMIT;
    for k in 0..ns {
        let recs: Vec<&Rec> = all.iter().map(|(_, r)| &r[k]).filter(|r| r.ok).collect();
        let nn = recs.len() as f64;
        let g = recs.iter().filter(|r| r.t2 > r.limit).count() as f64 / nn;
        let w = recs.iter().filter(|r| r.maxw > wl).count() as f64 / nn;
        let u = recs.iter().filter(|r| r.maxw > wl || r.t2 > r.limit).count() as f64 / nn;
        let pw = recs.iter().filter(|r| r.planted_w > wl).count() as f64 / nn;
        let mut t2r: Vec<f64> = recs.iter().map(|r| r.t2 / r.limit).collect();
        t2r.sort_by(f64::total_cmp);
        let mut mw: Vec<f64> = recs.iter().map(|r| r.maxw).collect();
        mw.sort_by(f64::total_cmp);
        let q = |v: &Vec<f64>, p: f64| v[((v.len() - 1) as f64 * p) as usize];
        let dof: f64 = recs.iter().map(|r| r.dof as f64).sum::<f64>() / nn;
        println!(
            "{:<12} n={} dof={:.1} global {:.1}% w {:.1}% union {:.1}% planted-w {:.1}% | T2/lim q50 {:.2} q90 {:.2} q99 {:.2} | maxw q50 {:.2} q90 {:.2} q99 {:.2}",
            recs[0].name, nn, dof, 100.0 * g, 100.0 * w, 100.0 * u, 100.0 * pw,
            q(&t2r, 0.5), q(&t2r, 0.9), q(&t2r, 0.99), q(&mw, 0.5), q(&mw, 0.9), q(&mw, 0.99)
        );
        if k > 0 {
            let mut md: Vec<f64> = recs.iter().map(|r| r.mdb).filter(|x| x.is_finite()).collect();
            md.sort_by(f64::total_cmp);
            if !md.is_empty() {
                let size = if recs[0].name.starts_with("course") {
                    recs[0].name[7..].parse::<f64>().unwrap() / 5.0
                } else {
                    let f: f64 = recs[0].name[7..].parse().unwrap();
                    1.0 - 1.0 / f
                };
                let det: Vec<&&Rec> = recs.iter().filter(|r| r.mdb < size).collect();
                let fl = det.iter().filter(|r| r.maxw > wl || r.t2 > r.limit).count();
                println!(
                    "  planted MDB q10 {:.2} q50 {:.2} q90 {:.2} (plant {:.2}); plant > MDB in {} cases, flagged {}",
                    q(&md, 0.1),
                    q(&md, 0.5),
                    q(&md, 0.9),
                    size,
                    det.len(),
                    fl
                );
            }
        }
        if k == 0 {
            let mut tops: std::collections::BTreeMap<String, usize> = Default::default();
            for r in recs.iter().filter(|r| r.maxw > wl || r.t2 > r.limit) {
                *tops.entry(r.top.clone()).or_default() += 1;
            }
            println!("  clean alarms by top suspect: {tops:?}");
            let idx: Vec<usize> = all
                .iter()
                .filter(|(_, r)| r[0].maxw > wl || r[0].t2 > r[0].limit)
                .map(|(i, _)| *i)
                .collect();
            println!("  clean alarm cases: {idx:?}");
        }
    }
}
