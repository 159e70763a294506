//! Cases with uncertain inputs built in code (the case-file syntax for
//! uncertainties is read by crash-case; these tests do not depend on it).
//! Shared by the tests, the throughput benchmark and the `mc_run` example.
#![allow(dead_code)]

use crash_core::case::Case;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{DEGREE, FOOT, INCH, POUND_FORCE, POUND_MASS};
use crash_mc::agreement::{path_of, typical};

pub const INTERSECTION: &str = include_str!("../../../../examples/intersection.toml");

/// Every example case of the repository's `examples/` directory: (file
/// name without `.toml`, text), by name.
pub fn examples() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|entry| {
            let path = entry.unwrap().path();
            let name = path.file_name()?.to_str()?.strip_suffix(".toml")?.to_string();
            Some((name, std::fs::read_to_string(&path).unwrap()))
        })
        .collect();
    out.sort();
    out
}

/// examples/intersection.toml, both run-outs spinning, both vehicles damaged.
pub fn intersection() -> Case {
    crash_case::parse_case(INTERSECTION, crash_case::Format::Toml).expect("the example parses")
}

/// Give `target` of `case` the distribution, at its current value, under
/// the case-file path, dimension and length kind crash-mc gives that input
/// (`crash_mc::agreement::path_of`, `typical`).
pub fn give(case: &mut Case, target: Target, distribution: Distribution) {
    let nominal = target.get(case).expect("the case has the input");
    let (_, _, dimension, kind) = typical(target, nominal).expect("an input crash-mc varies");
    case.uncertain.push(Uncertain {
        path: path_of(target, case.units),
        target,
        distribution,
        nominal,
        dimension,
        kind,
    });
}

/// A normal around the case's current value.
pub fn normal(case: &Case, target: Target, sd: f64, min: f64, max: f64) -> Distribution {
    Distribution::Normal {
        mean: target.get(case).unwrap(),
        sd,
        min,
        max,
    }
}

/// examples/intersection.toml with ten uncertain inputs: both frictions,
/// both spin distances, both weights, both PDOFs, the sedan's B and one
/// crush depth of the SUV.
pub fn intersection_ten_inputs() -> Case {
    let mut c = intersection();
    let inf = f64::INFINITY;
    for i in 0..2 {
        let t = Target::Friction(i);
        let d = normal(&c, t, 0.05, 0.1, 1.5);
        give(&mut c, t, d);
        let t = Target::SpinDistance(i);
        let d = normal(&c, t, 1.0 * FOOT, 0.0, inf);
        give(&mut c, t, d);
    }
    for (i, w) in [(0, 3000.0), (1, 4200.0)] {
        let t = Target::Mass(i);
        let d = Distribution::Uniform {
            min: (w - 100.0) * POUND_MASS,
            max: (w + 100.0) * POUND_MASS,
        };
        give(&mut c, t, d);
    }
    for i in 0..2 {
        let t = Target::Pdof(i);
        let d = normal(&c, t, 5.0 * DEGREE, -inf, inf);
        give(&mut c, t, d);
    }
    let psi = POUND_FORCE / (INCH * INCH);
    give(
        &mut c,
        Target::StiffnessB(0),
        Distribution::Triangular {
            min: 45.0 * psi,
            mode: 50.0 * psi,
            max: 55.0 * psi,
        },
    );
    let t = Target::Crush(1, 2);
    let d = normal(&c, t, 1.0 * INCH, 0.0, inf);
    give(&mut c, t, d);
    c
}
