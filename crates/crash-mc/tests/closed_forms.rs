//! Monte Carlo statistics against closed forms, within the sampling error
//! each test states (4 standard errors: a false failure about once in
//! 16 000 runs; the seed is fixed, so the runs are repeatable anyway).

mod common;

use crash_core::case::{Case, CrushProfile, Trajectory};
use crash_core::uncertain::{Distribution, Target};
use crash_core::units::{FOOT, FOOT_POUND, G, INCH, MPH};
use crash_mc::{run, McOptions};

const SAMPLES: u64 = 40_000;

fn options() -> McOptions {
    McOptions {
        samples: SAMPLES,
        seed: 42,
        threads: None,
        // The closed forms are of the inputs' spread alone.
        model_error: false,
        outputs: crash_mc::outputs::Selection::All,
    }
}

/// E[μ^r] for μ ~ U(a, b): (b^{r+1} − a^{r+1}) / ((r + 1)(b − a)).
fn uniform_moment(a: f64, b: f64, r: f64) -> f64 {
    (b.powf(r + 1.0) - a.powf(r + 1.0)) / ((r + 1.0) * (b - a))
}

#[test]
fn skid_speed_with_uniform_friction() {
    // Vehicle 1 slides without rotating (ψ_s = 0, revised mode), with
    // locked wheels (θ = 1) and no final translation: U_s = √(2 μ g s)
    // (1.1; the decision in docs/decisions.md, "Pure slide").
    let (a, b) = (0.6, 0.9);
    let s = 33.0 * FOOT;
    let mut case: Case = common::intersection();
    case.vehicles[0].trajectory = Some(Trajectory {
        spin_angle: 0.0,
        spin_distance: s,
        final_distance: 0.0,
        friction: 0.75,
        braking: 1.0,
        final_drag: None,
    });
    common::give(&mut case, Target::Friction(0), Distribution::Uniform { min: a, max: b });
    let mc = run(&case, &options()).unwrap();
    let o = mc.output("vehicle[1].separation_speed").unwrap();
    assert_eq!(o.count, SAMPLES);

    // By hand: with k = 2gs, U = √(kμ), E[U^n] = k^{n/2} E[μ^{n/2}] and
    // E[√μ] = (2/3)(b^{3/2} − a^{3/2})/(b − a). For a = 0.6, b = 0.9,
    // s = 33 ft = 10.0584 m: k = 197.278 m²/s²; b^{3/2} = 0.853815,
    // a^{3/2} = 0.464758, E[√μ] = 0.864571, E[U] = 14.0456 × 0.864571 =
    // 12.1435 m/s = 27.164 mph; Var U = k (E[μ] − E[√μ]²) =
    // 197.278 × (0.75 − 0.747483) = 0.4966 m²/s², sd 0.7047 m/s = 1.576 mph.
    let k = 2.0 * G * s;
    let m1 = k.sqrt() * uniform_moment(a, b, 0.5);
    let m2 = k * uniform_moment(a, b, 1.0);
    let m3 = k.powf(1.5) * uniform_moment(a, b, 1.5);
    let m4 = k * k * uniform_moment(a, b, 2.0);
    let var = m2 - m1 * m1;
    approx::assert_relative_eq!(m1 / MPH, 27.164, max_relative = 1e-4);
    approx::assert_relative_eq!(var.sqrt() / MPH, 1.576, max_relative = 1e-3);

    let n = SAMPLES as f64;
    let se_mean = var.sqrt() / n.sqrt();
    let mean = o.mean.unwrap() * MPH;
    assert!(
        (mean - m1).abs() < 4.0 * se_mean,
        "mean {mean} vs {m1} (4 se = {})",
        4.0 * se_mean
    );
    // The sample variance's standard error: √((μ4 − σ⁴)/n), μ4 the fourth
    // central moment from the raw ones.
    let mu4 = m4 - 4.0 * m1 * m3 + 6.0 * m1 * m1 * m2 - 3.0 * m1.powi(4);
    let se_var = ((mu4 - var * var) / n).sqrt();
    let sd = o.sd.unwrap() * MPH;
    assert!(
        (sd * sd - var).abs() < 4.0 * se_var,
        "variance {} vs {var} (4 se = {})",
        sd * sd,
        4.0 * se_var
    );
    // Percentiles: U is increasing in μ, so q_p = √(k (a + p (b − a))); a
    // sample quantile's standard error is √(p(1 − p)/n) / f(q_p), with the
    // density f(u) = u / (g s (b − a)); the histogram adds its stated error.
    for p in [2.5, 5.0, 50.0, 95.0, 97.5] {
        let q = p / 100.0;
        let exact = (k * (a + q * (b - a))).sqrt();
        let density = exact / (G * s * (b - a));
        let se_q = (q * (1.0 - q) / n).sqrt() / density;
        let got = o.percentile(p).unwrap();
        let err = (got.value * MPH - exact).abs();
        assert!(
            err < got.error * MPH + 4.0 * se_q,
            "p{p}: {} vs {} mph (bin {}, 4 se {})",
            got.value,
            exact / MPH,
            got.error,
            4.0 * se_q / MPH
        );
    }
}

#[test]
fn crush_energy_with_normal_crush_depths() {
    // examples/barrier.toml with vehicle 1's profile replaced by two crush
    // points C1, C2 ~ N(c, s²), independent, over the damage width L (a
    // uniform profile on average). The PDOF is along the normal, so the
    // crush is not converted (ξ_c = 0) and 3.2b reads
    //   E = L [G + (A/2)(C1 + C2) + (B/6)(C1² + C1 C2 + C2²)].
    // By hand, with E[C²] = c² + s², E[C1 C2] = c²:
    //   mean E = L [G + A c + B c²/2 + B s²/3];
    // for the quadratic form xᵀMx + aᵀx with x ~ N(μ, s² I),
    // Var = s² |a + 2Mμ|² + 2 s⁴ tr(M²), with a = (LA/2)(1, 1),
    // M = (LB/6)[[1, ½], [½, 1]]: |a + 2Mμ|² = L² (A + Bc)²/2,
    // tr(M²) = 2.5 (LB/6)², so
    //   Var E = s² L² (A + Bc)²/2 + 5 s⁴ L² B²/36.
    let text = include_str!("../../../examples/barrier.toml");
    let mut case = crash_case::parse_case(text, crash_case::Format::Toml).unwrap();
    let (c, s) = (14.0 * INCH, 1.5 * INCH);
    let d = case.vehicles[0].damage.as_mut().unwrap();
    d.profile = CrushProfile::even(d.width(), vec![c, c]).unwrap();
    let (l, st) = (d.width(), d.stiffness);
    for k in 0..2 {
        let t = Target::Crush(0, k);
        common::give(
            &mut case,
            t,
            Distribution::Normal {
                mean: c,
                sd: s,
                min: 0.0,
                max: f64::INFINITY,
            },
        );
    }
    let mc = run(&case, &options()).unwrap();
    let angle = mc.output("vehicle[1].crush_angle").unwrap();
    assert!(angle.max.unwrap().abs() < 1e-9, "crush along the normal");
    let o = mc.output("vehicle[1].crush_energy").unwrap();
    assert_eq!(o.count, SAMPLES);
    let mean = l * (st.G + st.A * c + st.B * c * c / 2.0 + st.B * s * s / 3.0);
    let var = s * s * l * l * (st.A + st.B * c).powi(2) / 2.0 + 5.0 * s.powi(4) * l * l * st.B * st.B / 36.0;
    // Truncation at C = 0 is 9 sd away: its effect is below 1e-18.
    let n = SAMPLES as f64;
    let got_mean = o.mean.unwrap() * FOOT_POUND;
    let se = var.sqrt() / n.sqrt();
    assert!(
        (got_mean - mean).abs() < 4.0 * se,
        "mean {got_mean} J vs {mean} J (4 se {})",
        4.0 * se
    );
    // E is nearly normal here (the quadratic part is small): the sample
    // variance's standard error is close to Var √(2/(n − 1)).
    let got_var = (o.sd.unwrap() * FOOT_POUND).powi(2);
    let se_var = var * (2.0 / (n - 1.0)).sqrt();
    assert!(
        (got_var - var).abs() < 4.0 * se_var,
        "variance {got_var} vs {var} (4 se {})",
        4.0 * se_var
    );
}

#[test]
fn truncated_normal_input_has_the_truncated_moments() {
    // A friction N(0.75, 0.2) cut to [0.7, 0.8] keeps 20 % of its mass:
    // sampled by the inverse CDF. Its mean and sd in the run equal the
    // truncated normal's (Johnson, Kotz & Balakrishnan §10.1).
    let mut case = common::intersection();
    let t = Target::Friction(1);
    common::give(
        &mut case,
        t,
        Distribution::Normal {
            mean: 0.75,
            sd: 0.2,
            min: 0.7,
            max: 0.8,
        },
    );
    // One more, one-sided and far in the tail (mass 2.3 %): N(0, 1) on [2, ∞).
    case.vehicles[0].separation_speed = Some(10.0);
    common::give(
        &mut case,
        Target::SeparationSpeed(0),
        Distribution::Normal {
            mean: 10.0,
            sd: 1.0,
            min: 12.0,
            max: f64::INFINITY,
        },
    );
    let mc = run(&case, &options()).unwrap();
    let n = SAMPLES as f64;
    for (name, mean, sd, lo, hi) in [
        ("vehicle[2].trajectory.friction", 0.75, 0.2, 0.7, 0.8),
        ("vehicle[1].separation_speed", 10.0, 1.0, 12.0, f64::INFINITY),
    ] {
        let (m, v) = crash_mc::normal::truncated_moments(mean, sd, lo, hi);
        // The input itself is not an output; read it back through an output
        // it fixes exactly: U_s of vehicle 1 is the given separation speed;
        // vehicle 2's friction only through the run-out, so draw it directly.
        if name == "vehicle[1].separation_speed" {
            let o = mc.output("vehicle[1].separation_speed").unwrap();
            let got = o.mean.unwrap() * MPH;
            assert!((got - m).abs() < 4.0 * v.sqrt() / n.sqrt(), "{name}: {got} vs {m}");
            assert!(o.min.unwrap() * MPH >= lo - 1e-12);
        } else {
            let inputs = crash_mc::inputs::Inputs::new(&case).unwrap();
            let input = &inputs.list[0];
            let mut rng = crash_mc::mc::chunk_rng(7, 0);
            let draws: Vec<f64> = (0..SAMPLES).map(|_| input.sample(&mut rng)).collect();
            let got = draws.iter().sum::<f64>() / n;
            let got_var = draws.iter().map(|x| (x - got).powi(2)).sum::<f64>() / (n - 1.0);
            assert!(draws.iter().all(|x| (lo..=hi).contains(x)));
            assert!((got - m).abs() < 4.0 * v.sqrt() / n.sqrt(), "{name}: {got} vs {m}");
            // Nearly uniform on a short interval: se of the variance ≈ v √(0.8/n) (kurtosis 1.8).
            assert!(
                (got_var - v).abs() < 4.0 * v * (0.8 / n).sqrt(),
                "{name}: {got_var} vs {v}"
            );
        }
    }
}

#[test]
fn sampled_model_error_adds_its_variance_to_the_inputs_spread() {
    // v' = v + σ(v)·z with z ~ N(0, 1) independent of the inputs and
    // σ(v) = r|v| (above the 1 mph floor): E[v'] = E[v] and
    // Var(v') = Var(v) + r² E[v²] = Var(v) + r² (Var(v) + E[v]²).
    let case = common::intersection_ten_inputs();
    let r = crash_core::agreement::priors_with_stated(&case)
        .tolerance(crash_core::agreement::PairKind::DeltaV)
        .damage
        .relative;
    let inputs_only = run(&case, &options()).unwrap();
    let with = run(
        &case,
        &McOptions {
            model_error: true,
            outputs: crash_mc::outputs::Selection::All,
            ..options()
        },
    )
    .unwrap();
    assert_eq!(inputs_only.spread, "inputs only");
    assert_eq!(with.spread, "inputs and model error");
    let name = "vehicle[2].delta_v_damage";
    let (a, b) = (inputs_only.output(name).unwrap(), with.output(name).unwrap());
    let (m, sd) = (a.mean.unwrap(), a.sd.unwrap());
    assert!(r * (m - 4.0 * sd) > 1.0, "above the 1 mph floor: {m} ± {sd} mph");
    let expected = (sd * sd + r * r * (sd * sd + m * m)).sqrt();
    let sd_with = b.sd.unwrap();
    // The sd of a sample sd is about sd/√(2n) for a near-normal output.
    let se = expected / (2.0 * SAMPLES as f64).sqrt();
    assert!(
        (sd_with - expected).abs() < 4.0 * se,
        "sd {sd_with} against {expected} ± {se} (inputs alone {sd}, r = {r})"
    );
    assert!((b.mean.unwrap() - m).abs() < 4.0 * sd_with / (SAMPLES as f64).sqrt());
}
