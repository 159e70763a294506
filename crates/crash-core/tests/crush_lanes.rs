//! The two vehicles' oblique crush conversions in the two lanes of one
//! loop (`crush::pair_oblique_crush_energy_from_trig`, the Monte Carlo
//! kernel's) against the scalar conversion of each vehicle alone
//! (`crush::oblique_crush_energy_from_trig`, itself held to a plain
//! reference in tests/differential.rs), over random profiles, stiffnesses
//! and crush angles across their accepted ranges: the pair gives each
//! vehicle's bits, or `None` exactly when a scalar conversion fails.

use crash_core::case::Stiffness;
use crash_core::{crush, trig};
use proptest::prelude::*;

/// A profile of `n` crush depths (m, 0–0.9) over `n − 1` widths (m, 0.05–0.6).
fn profile(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (
        proptest::collection::vec(0.05f64..0.6, n - 1),
        proptest::collection::vec(0.0f64..0.9, n),
    )
}

/// Campbell A (N/m), B (N/m²), G = A²/2B (N), in ranges wider than
/// any vehicle's (about 11–860 lb/in and 3–435 lb/in²).
fn stiffness() -> impl Strategy<Value = Stiffness> {
    (2_000.0f64..150_000.0, 20_000.0f64..3_000_000.0).prop_map(|(a, b)| Stiffness {
        A: a,
        B: b,
        G: a * a / (2.0 * b),
    })
}

fn bits(r: Result<f64, usize>) -> Option<u64> {
    r.ok().map(f64::to_bits)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn a_pair_is_each_vehicle_alone_bit_for_bit(
        n in 2usize..=10,
        seed_profiles in (profile(10), profile(10)),
        k in [stiffness(), stiffness()],
        angles in [-89.9f64..89.9, -89.9f64..89.9],
    ) {
        // Both vehicles with n points (the pair takes equal lengths only).
        let cut = |(w, c): &(Vec<f64>, Vec<f64>)| (w[..n - 1].to_vec(), c[..n].to_vec());
        let ((w0, c0), (w1, c1)) = (cut(&seed_profiles.0), cut(&seed_profiles.1));
        let t = angles.map(|d| trig::sin_cos(d.to_radians()));
        let each = [
            crush::oblique_crush_energy_from_trig(k[0], &w0, &c0, t[0]),
            crush::oblique_crush_energy_from_trig(k[1], &w1, &c1, t[1]),
        ];
        let both = crush::pair_oblique_crush_energy_from_trig(k, [&w0, &w1], [&c0, &c1], t);
        match (each, both) {
            ([Ok(a), Ok(b)], Some([x, y])) => {
                prop_assert_eq!((a.to_bits(), b.to_bits()), (x.to_bits(), y.to_bits()));
            }
            ([Ok(_), Ok(_)], None) => prop_assert!(false, "both convert, the pair did not"),
            (each, both) => prop_assert!(
                both.is_none(),
                "a conversion failed ({:?}, {:?}) but the pair gave {:?}",
                bits(each[0]),
                bits(each[1]),
                both
            ),
        }
    }
}

#[test]
fn profiles_of_different_lengths_are_left_to_the_scalar() {
    let k = Stiffness {
        A: 30_000.0,
        B: 400_000.0,
        G: 1_125.0,
    };
    let (w6, c6) = ([0.3; 5], [0.1, 0.2, 0.3, 0.3, 0.2, 0.1]);
    let (w5, c5) = ([0.3; 4], [0.1, 0.2, 0.3, 0.2, 0.1]);
    let t = [trig::sin_cos(0.2), trig::sin_cos(-0.3)];
    assert_eq!(
        crush::pair_oblique_crush_energy_from_trig([k, k], [&w6, &w5], [&c6, &c5], t),
        None
    );
}
