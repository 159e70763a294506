//! The four streams in lanes (`crash_mc::streams`) against the scalar
//! generator: each lane's 64-bit draws are `rand_xoshiro`'s, and four
//! samples' inputs and model-error draws drawn in lanes
//! (`Inputs::sample_with_draws_x4`) are, lane by lane, what
//! `Inputs::sample_with_draws_into` draws from that stream alone (every
//! kind of input distribution, on random bounds), bit for bit.

mod common;

use crash_core::case::Case;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind, DEGREE};
use crash_mc::inputs::Inputs;
use crash_mc::model_error::{Draws, DrawsX4};
use crash_mc::streams::Streams;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn generators(seed: u64) -> [Xoshiro256PlusPlus; 4] {
    std::array::from_fn(|l| crash_mc::mc::stream_rng(seed, 0, l))
}

#[test]
fn each_lane_draws_its_stream() {
    for seed in [0, 1, 7, u64::MAX] {
        let mut scalar = generators(seed);
        let mut lanes = Streams::new([&scalar[0], &scalar[1], &scalar[2], &scalar[3]]);
        for step in 0..10_000 {
            let bits = lanes.next_u64().to_array();
            for (l, g) in scalar.iter_mut().enumerate() {
                assert_eq!(bits[l], g.next_u64(), "seed {seed}, step {step}, lane {l}");
            }
        }
        for (l, g) in scalar.iter().enumerate() {
            assert_eq!(lanes.lane(l).state(), g.state());
        }
    }
}

#[test]
fn streams_are_the_chunks_jumps() {
    // Stream l of chunk c is the (4c + l)-th jump of 2^128 draws.
    let mut g = Xoshiro256PlusPlus::seed_from_u64(9);
    for k in 0..10u64 {
        let (c, l) = (k / 4, (k % 4) as usize);
        assert_eq!(
            crash_mc::mc::stream_rng(9, c, l).state(),
            g.state(),
            "chunk {c} stream {l}"
        );
        g.jump();
    }
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// `case` with each of its inputs (up to 24) given a distribution of a kind
/// chosen in turn, on random bounds: uniform, triangular, plain normal,
/// normal bounded below, above, on both sides (by rejection), and narrowly
/// (by the inverse CDF).
fn every_kind(case: &Case, seed: u64) -> Case {
    let mut case = case.clone();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let targets: Vec<Target> = {
        let mut t = vec![Target::VehicleFriction];
        for i in 0..2 {
            t.extend(crash_mc::agreement::vehicle_inputs(&case, i));
        }
        t.retain(|t| t.get(&case).is_some());
        t
    };
    case.uncertain.clear();
    for (k, t) in targets.into_iter().enumerate() {
        let nominal = t.get(&case).unwrap();
        let sd = 0.05 * nominal.abs() + 0.5 * DEGREE;
        let u = uniform(&mut rng);
        let distribution = match k % 7 {
            0 => Distribution::Uniform {
                min: nominal - sd * (0.1 + 3.0 * u),
                max: nominal + sd * (0.1 + 2.0 * uniform(&mut rng)),
            },
            1 => Distribution::Triangular {
                min: nominal - sd,
                mode: nominal + sd * (u - 0.5),
                max: nominal + sd,
            },
            2 => Distribution::Normal {
                mean: nominal,
                sd,
                min: f64::NEG_INFINITY,
                max: f64::INFINITY,
            },
            3 => Distribution::Normal {
                mean: nominal,
                sd,
                min: nominal - sd * u,
                max: f64::INFINITY,
            },
            4 => Distribution::Normal {
                mean: nominal,
                sd,
                min: f64::NEG_INFINITY,
                max: nominal + sd * u,
            },
            5 => Distribution::Normal {
                mean: nominal,
                sd,
                min: nominal - sd * (0.5 + u),
                max: nominal + sd * (0.5 + uniform(&mut rng)),
            },
            _ => Distribution::Normal {
                mean: nominal,
                sd,
                min: nominal + sd * u,
                max: nominal + sd * (u + 0.2),
            },
        };
        case.uncertain.push(Uncertain {
            path: format!("{t:?}"),
            target: t,
            distribution,
            nominal,
            dimension: Dimension::Ratio,
            kind: LengthKind::Vehicle,
        });
    }
    case
}

/// `quads` groups of four samples of `case` in lanes against each stream alone.
fn compare(case: &Case, seed: u64, quads: usize) {
    let inputs = Inputs::new(case).expect("valid inputs");
    let mut scalar = generators(seed);
    let mut lanes = Streams::new([&scalar[0], &scalar[1], &scalar[2], &scalar[3]]);
    let mut four = [case.clone(), case.clone(), case.clone(), case.clone()];
    let mut alone = case.clone();
    let (mut draws, mut draw) = (DrawsX4::default(), Draws::default());
    for q in 0..quads {
        let [a, b, c, d] = &mut four;
        inputs.sample_with_draws_x4(&mut lanes, [a, b, c, d], Some(&mut draws));
        for l in 0..4 {
            inputs.sample_with_draws_into(&mut scalar[l], &mut alone, Some(&mut draw));
            assert_eq!(
                format!("{:?}", four[l]),
                format!("{alone:?}"),
                "quad {q}, lane {l}: the case"
            );
            assert_eq!(
                format!("{:?}", draws.lane(l)),
                format!("{draw:?}"),
                "quad {q}, lane {l}: the draws"
            );
            assert_eq!(
                lanes.lane(l).state(),
                scalar[l].state(),
                "quad {q}, lane {l}: the stream"
            );
        }
    }
}

#[test]
fn four_samples_in_lanes_are_each_streams_own() {
    let examples = common::examples();
    let example = |name: &str| {
        let text = &examples.iter().find(|(n, _)| n == name).expect("the example").1;
        crash_case::parse_case(text, crash_case::Format::Toml).expect("parses")
    };
    compare(&example("uncertain-intersection"), 1, 3000);
    compare(&common::intersection_ten_inputs(), 2, 3000);
    for seed in 0..6 {
        compare(&every_kind(&example("intersection"), seed), 10 + seed, 800);
    }
}
