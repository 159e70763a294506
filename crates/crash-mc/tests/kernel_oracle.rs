//! The oracle of the samplers' fast path (`crash_core::reconstruct::fast`):
//! on random variations of every example case, in both modes and both
//! oblique treatments, the kernel's result equals the full reconstruction's
//! in every value, bit for bit (compared through `{:?}`, which writes each
//! f64's shortest round-trip digits and tells −0 from 0), whenever the
//! kernel gives one; and the Monte Carlo statistics with the kernel equal
//! those without it. The table it prints shows which cases the kernel
//! supports and how many samples it handed back to the full path.

mod common;

use crash_core::case::{Case, Mode, Oblique};
use crash_core::reconstruct::fast::{Kernel, Skip, Unsupported};
use crash_core::reconstruct::{reconstruct, reconstruct_codes_into, Reconstruction};
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind, DEGREE};
use crash_mc::mc::{chunks, Plan, CHUNK};
use crash_mc::McOptions;
use rand_core::SeedableRng;
use rand_distr::{Distribution as _, StandardUniform};
use rand_xoshiro::Xoshiro256PlusPlus;

fn parse(text: &str) -> Case {
    crash_case::parse_case(text, crash_case::Format::Toml).expect("the example parses")
}

/// Every input of either vehicle (and the case) that `case` has.
fn targets(case: &Case) -> Vec<Target> {
    use Target::*;
    let mut list = vec![VehicleFriction, Restitution];
    for i in 0..2 {
        list.extend(crash_mc::agreement::vehicle_inputs(case, i));
    }
    list.retain(|t| t.get(case).is_some());
    list
}

fn is_angle(t: Target) -> bool {
    use Target::*;
    matches!(
        t,
        ApproachCourse(_) | ApproachSideslip(_) | SeparationCourse(_) | Pdof(_)
    )
}

/// `nominal` moved at random: angles by up to ±20°, other values by up to
/// ±20 % of themselves (zero stays zero, a sign stays), braking and the
/// restitution kept in [0, 1].
fn vary(t: Target, nominal: f64, rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u = 2.0 * uniform(rng) - 1.0;
    let x = if is_angle(t) {
        nominal + 20.0 * DEGREE * u
    } else {
        nominal * (1.0 + 0.2 * u)
    };
    match t {
        Target::Braking(_) | Target::Restitution => x.clamp(0.0, 1.0),
        _ => x,
    }
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    StandardUniform.sample(rng)
}

/// The values of a result, every f64 at its shortest round-trip digits.
fn values(rec: &Reconstruction) -> String {
    format!("{:?}\n{:?}\n{:?}\n{:?}", rec.mode, rec.separation, rec.site, rec.damage)
}

/// The full path gave the values the kernel's path always gives.
fn complete(rec: &Reconstruction) -> bool {
    let site = &rec.site;
    let damage = &rec.damage;
    rec.separation.iter().all(|s| s.speed.is_some())
        && site.vehicles.iter().all(|v| v.impact_speed.is_some())
        && site.restitution.is_some()
        && damage.vehicles.iter().all(|v| v.impact_speed.is_some())
}

#[derive(Default)]
struct Tally {
    fast: u64,
    declined: u64,
    /// Samples whose pairs disagree (the codes-only check raised it too).
    disagree: u64,
}

/// Vary `varying` of `base` `n` times; each time run the kernel compiled
/// for `varying` (leaving out `skip`) against the full reconstruction.
fn compare(name: &str, base: &Case, varying: &[Target], skip: Skip, n: usize, seed: u64) -> Result<Tally, Unsupported> {
    let kernel = Kernel::new(base, varying)?.skipping(skip);
    let nominals: Vec<f64> = varying.iter().map(|t| t.get(base).unwrap()).collect();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut case = base.clone();
    let mut rec = Reconstruction::blank(base.mode);
    let mut tally = Tally::default();
    // Every four samples, and the scalar kernel's results of each, for the
    // four-lane kernel.
    let mut group: Vec<(Case, Option<String>, Option<String>)> = Vec::new();
    let mut lanes = [0; 4].map(|_| Reconstruction::blank(base.mode));
    for s in 0..n {
        // The first sample is the case as given.
        for (t, &x) in varying.iter().zip(&nominals) {
            let value = if s == 0 { x } else { vary(*t, x, &mut rng) };
            t.set(&mut case, value);
        }
        let mut full = reconstruct(&case);
        // The samplers' and the batch's path: the same values and the same
        // warning codes, the pairs judged by `any_disagree` instead of the
        // table of verdicts.
        let mut coded = Reconstruction::blank(base.mode);
        reconstruct_codes_into(&case, &mut coded);
        let codes = |r: &Reconstruction| r.warnings.iter().map(|w| w.code).collect::<Vec<_>>();
        assert_eq!(codes(&coded), codes(&full), "{name}, sample {s}: the codes differ");
        tally.disagree += u64::from(codes(&full).contains(&crash_core::agreement::CODE));
        let scalar = kernel.reconstruct_into(&case, &mut rec);
        group.push((
            case.clone(),
            scalar.map(|e| format!("{e:?}")),
            scalar.map(|_| values(&rec)),
        ));
        if group.len() == 4 {
            four_lanes(name, s, &kernel, &group, &mut lanes);
            group.clear();
        }
        if let Some(extras) = scalar {
            tally.fast += 1;
            for i in 0..2 {
                let xi = full.damage.vehicles[i].delta_v_direction.unwrap();
                assert_eq!(
                    format!("{:?}", extras.damage_direction_trig[i]),
                    format!("{:?}", crash_core::trig::sin_cos(xi))
                );
            }
            if skip.closing_directions {
                full.site.closing_direction = None;
                full.damage.closing_direction = None;
            }
            if skip.common_velocity_check {
                full.site.common_velocity_check = None;
            }
            assert_eq!(values(&rec), values(&full), "{name}, sample {s}: the kernel differs");
            assert!(rec.warnings.is_empty());
        } else {
            // Declined only where the full path has a value missing.
            assert!(!complete(&full), "{name}, sample {s}: declined a complete sample");
            tally.declined += 1;
        }
    }
    Ok(tally)
}

/// The four-lane kernel (`Kernel::reconstruct_x4_into`) on four samples
/// against the scalar kernel's results of each (its extras and values,
/// `None` where it declined): the same lanes declined, every other value
/// the same, bit for bit.
fn four_lanes(
    name: &str,
    s: usize,
    kernel: &Kernel,
    group: &[(Case, Option<String>, Option<String>)],
    lanes: &mut [Reconstruction; 4],
) {
    let cases: [&Case; 4] = std::array::from_fn(|k| &group[k].0);
    let runouts = cases.map(crash_core::reconstruct::fast::runouts);
    let [a, b, c, d] = lanes;
    let out = kernel.reconstruct_x4_into(cases, runouts, [a, b, c, d]);
    for k in 0..4 {
        let (_, extras, values_scalar) = &group[k];
        let sample = s + 1 + k - 4;
        assert_eq!(
            out[k].map(|e| format!("{e:?}")),
            *extras,
            "{name}, sample {sample}: the four-lane kernel's extras differ"
        );
        if out[k].is_some() {
            assert_eq!(
                Some(values(&lanes[k])),
                *values_scalar,
                "{name}, sample {sample}: the four-lane kernel differs"
            );
            assert!(lanes[k].warnings.is_empty());
        }
    }
}

/// The example in each mode and oblique treatment.
fn variants(name: &str, text: &str) -> Vec<(String, Case)> {
    let mut out = Vec::new();
    for mode in [Mode::Revised, Mode::Crash3] {
        for oblique in [Oblique::Convert, Oblique::Factor] {
            if mode == Mode::Crash3 && oblique == Oblique::Factor {
                continue; // CRASH3 always takes the factor
            }
            let mut case = parse(text);
            case.mode = mode;
            case.options.oblique = oblique;
            out.push((format!("{name} {mode:?} {oblique:?}"), case));
        }
    }
    out
}

#[test]
fn the_kernel_equals_the_full_reconstruction_on_random_cases() {
    let mut table = Vec::new();
    let mut supported = Vec::new();
    for (k, (name, text)) in common::examples().iter().enumerate() {
        for (j, (label, case)) in variants(name, text).into_iter().enumerate() {
            let all = targets(&case);
            // Everything varies; then all but the courses and μ_v, so that
            // the kernel's once-per-case stages are used, with the outputs
            // a sampler may skip left out.
            let some: Vec<Target> = all
                .iter()
                .copied()
                .filter(|t| !matches!(t, Target::ApproachCourse(_) | Target::VehicleFriction))
                .collect();
            let none = Skip::default();
            let every = Skip {
                closing_directions: true,
                common_velocity_check: true,
            };
            for (what, varying, skip) in [("all inputs", &all, none), ("fixed courses", &some, every)] {
                let seed = (100 * k + 10 * j) as u64 + (what.len() as u64);
                match compare(&label, &case, varying, skip, 3000, seed) {
                    Ok(t) => {
                        table.push(format!(
                            "{label:<45} {what:<14} fast {:>5}  full {:>5}",
                            t.fast, t.declined
                        ));
                        supported.push((label.clone(), t));
                    }
                    Err(why) => table.push(format!("{label:<45} {what:<14} not supported: {why}")),
                }
            }
        }
    }
    eprintln!("{}", table.join("\n"));
    // The kernel does the work for the common shape: most samples of the
    // intersection cases, in both modes.
    // (CRASH3 rejects the momentum solution of about half of these
    // variations by its common-velocity check: those go to the full path.)
    for (name, least) in [
        ("intersection Revised Convert", 5000),
        ("uncertain-intersection Revised Factor", 5000),
        ("intersection Crash3 Convert", 2000),
    ] {
        let fast: u64 = supported.iter().filter(|(l, _)| l == name).map(|(_, t)| t.fast).sum();
        assert!(fast > least, "{name}: only {fast} of 6000 samples on the fast path");
    }
    // The codes-only pair check was met with disagreeing pairs.
    let disagree: u64 = supported.iter().map(|(_, t)| t.disagree).sum();
    assert!(disagree > 100, "only {disagree} samples with pairs that disagree");
}

#[test]
fn the_special_impacts_fall_back_for_their_reason() {
    let reason = |text: &str| Kernel::new(&parse(text), &[]).err();
    let examples = common::examples();
    let example = |name: &str| &examples.iter().find(|(n, _)| n == name).unwrap().1;
    assert_eq!(reason(example("stopped")), Some(Unsupported::Stopped));
    assert_eq!(reason(example("together")), Some(Unsupported::Together));
    assert_eq!(reason(example("corner-impact")), Some(Unsupported::Corner));
    assert_eq!(reason(example("no-crush-data")), Some(Unsupported::NoCrush));
    assert_eq!(reason(example("intersection")), None);
}

/// A plain run of the chunks of `plan` (one thread, in chunk order).
fn run_plain(plan: &Plan, case: &Case, options: &McOptions) -> String {
    let (seed, samples) = (options.seed, options.samples);
    let mut work = case.clone();
    work.options.agreement = crash_core::agreement::AgreementOptions::off();
    let mut total = plan.stats();
    for c in 0..chunks(samples) {
        let mut chunk = plan.stats();
        plan.run_chunk(seed, c, samples, &mut work, &mut chunk);
        total.merge(&chunk);
    }
    serde_json::to_string(&plan.result(&total, options)).unwrap()
}

/// The examples given uncertain inputs at random, with every output
/// tracked and with the default outputs (the kernel then skips some): the
/// Monte Carlo report with the kernel is the one without it.
#[test]
fn monte_carlo_with_the_kernel_equals_it_without() {
    let samples = 2 * CHUNK + 123;
    let mut used = 0;
    for (k, (name, text)) in common::examples().iter().enumerate() {
        for (label, mut case) in variants(name, text) {
            let all = targets(&case);
            // A few inputs each, normal around the nominal.
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(k as u64);
            case.uncertain.clear();
            for t in all.iter().filter(|_| uniform(&mut rng) < 0.3) {
                let nominal = t.get(&case).unwrap();
                let sd = if is_angle(*t) {
                    5.0 * DEGREE
                } else {
                    0.05 * nominal.abs()
                };
                let (min, max) = match t {
                    Target::Braking(_) | Target::Restitution => (0.0, 1.0),
                    _ if is_angle(*t) => (f64::NEG_INFINITY, f64::INFINITY),
                    _ if nominal >= 0.0 => (0.0, f64::INFINITY),
                    _ => (f64::NEG_INFINITY, 0.0),
                };
                case.uncertain.push(Uncertain {
                    path: format!("{t:?}"),
                    target: *t,
                    distribution: Distribution::Normal {
                        mean: nominal,
                        sd,
                        min,
                        max,
                    },
                    nominal,
                    dimension: Dimension::Ratio,
                    kind: LengthKind::Vehicle,
                });
            }
            if case.uncertain.is_empty() {
                continue;
            }
            let selections = [crash_mc::outputs::Selection::All, crash_mc::outputs::Selection::Default];
            for (outputs, model_error) in selections.into_iter().flat_map(|s| [(s.clone(), true), (s, false)]) {
                let options = McOptions {
                    samples,
                    seed: 7 + k as u64,
                    threads: Some(1),
                    model_error,
                    outputs,
                };
                let Ok(mut with) = Plan::new(&case, &options) else {
                    continue;
                };
                used += with.kernel.is_some() as usize;
                let mut without = with.clone();
                without.kernel = None;
                // The kernel sample by sample, and four samples at a time
                // in its lanes (whatever the build's default).
                with.four_lanes = false;
                let mut lanes = with.clone();
                lanes.four_lanes = true;
                let plain = run_plain(&without, &case, &options);
                assert_eq!(run_plain(&with, &case, &options), plain, "{label}");
                assert_eq!(run_plain(&lanes, &case, &options), plain, "{label}, in lanes");
            }
        }
    }
    assert!(used >= 6, "the kernel ran on only {used} of the cases");
}
