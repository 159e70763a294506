//! The samplers' kernel (`reconstruct::fast::Kernel`) against the full
//! reconstruction when only some inputs vary: the stages the kernel
//! computes once per case from the inputs that do not vary (the crush
//! centroids, the profiles' sums, the surface normals, the courses'
//! trigonometry, Coulomb's angle) must give every value bit for bit, as
//! the full path computes them from the case each time. crash-mc's oracle
//! varies every input, or all but the courses and μ_v, so it never leaves a
//! profile fixed; this test draws the set of varying inputs at random.

use crash_core::case::*;
use crash_core::reconstruct::fast::Kernel;
use crash_core::reconstruct::{reconstruct, Reconstruction};
use crash_core::stiffness::us;
use crash_core::uncertain::Target;
use crash_core::units::{DEGREE, FOOT, INCH, POUND_MASS};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn inches(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x * INCH).collect()
}

/// A car of the intersection example (examples/uncertain-intersection.toml
/// at its nominal values) in the example's units (lb, in, deg, ft):
/// weight; front and rear axle; yaw radius; length, width and front
/// overhang; approach and separation course; spin angle, spin and final
/// distance, friction μ and braking θ.
type Car = (
    f64,
    (f64, f64),
    f64,
    (f64, f64, f64),
    f64,
    f64,
    (f64, f64, f64, f64, f64),
);

/// A car's damage: face; width; crush depths; offset; PDOF; stiffness A,
/// B, G (lb/in, lb/in², lb).
type Crush = (Face, f64, [f64; 6], f64, Option<f64>, (f64, f64, f64));

/// The sedan, struck on its right side, and the SUV, striking with its
/// front, each with its damage.
#[rustfmt::skip]
const CARS: [(Car, Crush); 2] = [
    ((3000.0, (42.0, 62.0), 50.0, (188.0, 70.0, 38.0), 0.0, -49.0, (61.0, 33.0, 4.0, 0.75, 0.3)),
     (Face::Right, 70.0, [4.0, 10.0, 15.0, 16.0, 11.0, 5.0], 20.0, Some(65.0), (143.0, 50.0, 203.0))),
    ((4200.0, (50.0, 64.0), 56.0, (192.0, 76.0, 36.0), -90.0, -69.0, (138.0, 27.0, 6.0, 0.75, 0.25)),
     (Face::Front, 60.0, [9.0, 11.0, 12.0, 12.0, 11.0, 9.0], 0.0, Some(-25.0), (356.0, 34.0, 1874.0))),
];

fn vehicle((car, crush): (Car, Crush)) -> Vehicle {
    let (weight, axles, yaw_radius, size, course, separation, spin) = car;
    let body = Body {
        mass: weight * POUND_MASS,
        front_axle: axles.0 * INCH,
        rear_axle: axles.1 * INCH,
        yaw_radius: yaw_radius * INCH,
        length: size.0 * INCH,
        width: size.1 * INCH,
        front_overhang: size.2 * INCH,
    };
    let mut v = Vehicle::new("", body, course * DEGREE);
    v.separation_course = Some(separation * DEGREE);
    v.trajectory = Some(Trajectory {
        spin_angle: spin.0 * DEGREE,
        spin_distance: spin.1 * FOOT,
        final_distance: spin.2 * FOOT,
        friction: spin.3,
        braking: spin.4,
        final_drag: None,
    });
    v.damage = Some(damage(crush));
    v
}

fn damage((face, width, crush, offset, pdof, k): Crush) -> Damage {
    let n = crush.len() - 1;
    Damage {
        face,
        profile: CrushProfile::new(vec![width * INCH / n as f64; n], inches(&crush)).unwrap(),
        offset: offset * INCH,
        pdof: pdof.map(|p| p * DEGREE),
        stiffness: Stiffness {
            A: us::a(k.0),
            B: us::b(k.1),
            G: us::g(k.2),
        },
        scrape: 0.0,
        corner: None,
        stiffness_source: Default::default(),
    }
}

fn intersection() -> Case {
    Case::new(CARS.map(vehicle), Mode::Revised)
}

/// Every input the case has (the recorder's excepted).
fn targets(case: &Case) -> Vec<Target> {
    let mut list = vec![Target::VehicleFriction, Target::Restitution];
    for i in 0..2 {
        list.extend(Target::vehicle_inputs(case, i));
    }
    list.retain(|t| t.get(case).is_some());
    list
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// `nominal` moved at random: angles by up to ±15°, other values by up
/// to ±15 % (a zero sideslip or yaw rate by up to ±3° or ±0.3 rad/s, so
/// that the kernel's β ≠ 0 branches run too).
fn vary(t: Target, nominal: f64, rng: &mut Xoshiro256PlusPlus) -> f64 {
    use Target::*;
    let u = 2.0 * uniform(rng) - 1.0;
    match t {
        ApproachCourse(_) | SeparationCourse(_) | Pdof(_) => nominal + 15.0 * DEGREE * u,
        ApproachSideslip(_) => nominal + 3.0 * DEGREE * u,
        ApproachYawRate(_) => nominal + 0.3 * u,
        Braking(_) => (nominal * (1.0 + 0.15 * u)).clamp(0.0, 1.0),
        _ => nominal * (1.0 + 0.15 * u),
    }
}

fn values(rec: &Reconstruction) -> String {
    format!("{:?}\n{:?}\n{:?}", rec.separation, rec.site, rec.damage)
}

#[test]
fn the_kernel_with_some_inputs_fixed_equals_the_full_reconstruction() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2026);
    let mut variants = Vec::new();
    for (mode, oblique) in [
        (Mode::Revised, Oblique::Convert),
        (Mode::Revised, Oblique::Factor),
        (Mode::Crash3, Oblique::Factor),
    ] {
        let mut case = intersection();
        case.mode = mode;
        case.options.oblique = oblique;
        variants.push(case.clone());
        // A sideslip given (β ≠ 0): the lever arms' angles differ from ξ_Δ.
        case.vehicles[1].approach_sideslip = 2.0 * DEGREE;
        variants.push(case);
    }
    let (mut fast, mut with_fixed_profile) = (0u64, 0u64);
    for base in &variants {
        let all = targets(base);
        for _ in 0..60 {
            // Each input varies with probability ½, and each vehicle's
            // profile (its width and depths) as a whole with probability
            // ½; the rest keep the base's values, which the kernel may
            // compute with once.
            let profile_varies = [uniform(&mut rng) < 0.5, uniform(&mut rng) < 0.5];
            let varying: Vec<Target> = all
                .iter()
                .copied()
                .filter(|t| match *t {
                    Target::DamageWidth(i) | Target::Crush(i, _) => profile_varies[i],
                    _ => true,
                })
                .filter(|_| uniform(&mut rng) < 0.5)
                .collect();
            let Ok(kernel) = Kernel::new(base, &varying) else {
                continue;
            };
            let profile_fixed = (0..2).any(|i| {
                !varying
                    .iter()
                    .any(|t| matches!(*t, Target::DamageWidth(j) | Target::Crush(j, _) if j == i))
            });
            let nominals: Vec<f64> = varying.iter().map(|t| t.get(base).unwrap()).collect();
            let mut case = base.clone();
            let mut rec = Reconstruction::blank(base.mode);
            for _ in 0..50 {
                for (t, &x) in varying.iter().zip(&nominals) {
                    t.set(&mut case, vary(*t, x, &mut rng));
                }
                let full = reconstruct(&case);
                let Some(extras) = kernel.reconstruct_into(&case, &mut rec) else {
                    continue;
                };
                fast += 1;
                with_fixed_profile += u64::from(profile_fixed);
                assert_eq!(values(&rec), values(&full), "varying {varying:?}");
                for i in 0..2 {
                    let xi = full.damage.vehicles[i].delta_v_direction.unwrap();
                    let trig = crash_core::angle::sin_cos(xi);
                    assert_eq!(
                        (
                            extras.damage_direction_trig[i].0.to_bits(),
                            extras.damage_direction_trig[i].1.to_bits()
                        ),
                        (trig.0.to_bits(), trig.1.to_bits())
                    );
                }
            }
        }
    }
    // Not vacuous: most samples ran on the kernel, many with a fixed profile.
    assert!(fast > 10_000, "only {fast} samples on the kernel");
    assert!(
        with_fixed_profile > 5_000,
        "only {with_fixed_profile} with a profile fixed"
    );
}

/// The equation forms the kernel calls with its trigonometry or sums
/// given equal the angle forms the full path calls, bit for bit.
#[test]
fn the_given_forms_equal_the_angle_forms_bit_for_bit() {
    use crash_core::{crush, damage, momentum, trig};
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(45);
    let mut r = |lo: f64, hi: f64| lo + (hi - lo) * uniform(&mut rng);
    for _ in 0..100_000 {
        let centroid = (r(-3.0, 3.0), r(-1.2, 1.2));
        let phi = r(-7.0, 7.0);
        assert_eq!(
            damage::lever_arm(centroid, phi).to_bits(),
            damage::lever_arm_from_trig(centroid, trig::sin_cos(phi)).to_bits(),
            "{centroid:?} {phi}"
        );
        let (u_o, xi, h, yaw) = (r(0.0, 40.0), r(-4.0, 4.0), r(-2.0, 2.0), r(-1.0, 1.0));
        assert_eq!(
            momentum::centroid_approach_term(u_o, xi, h, yaw).to_bits(),
            momentum::centroid_approach_term_from_cos(u_o, trig::sin_cos(xi).1, h, yaw).to_bits()
        );
        let n = 1 + (r(0.0, 8.0) as usize);
        let widths: Vec<f64> = (0..n).map(|_| r(0.01, 0.6)).collect();
        let depths: Vec<f64> = (0..=n).map(|_| r(0.0, 0.5)).collect();
        let k = Stiffness {
            A: r(1e4, 1e5),
            B: r(1e5, 2e6),
            G: r(1e3, 1e4),
        };
        // The oblique energy with each point's C/cos and square taken once
        // equals segment-by-segment 3.2b–d (as it was written), the
        // failing segment included.
        let angle = r(-1.6, 1.6);
        let (s, c) = trig::sin_cos(angle);
        let segment_by_segment = || -> Result<f64, usize> {
            if c <= 1e-9 {
                return Err(1);
            }
            let mut energy = 0.0;
            for (j, (&w, pair)) in widths.iter().zip(depths.windows(2)).enumerate() {
                let w_new = w * c + (pair[0] - pair[1]) * s;
                if w_new <= 0.0 {
                    return Err(j + 1);
                }
                let (c0, c1) = (pair[0] / c, pair[1] / c);
                energy += w_new * (k.G + 0.5 * k.A * (c0 + c1) + k.B / 6.0 * (c0 * c0 + c0 * c1 + c1 * c1));
            }
            Ok(energy)
        };
        assert_eq!(
            crush::oblique_crush_energy_from_trig(k, &widths, &depths, (s, c)).map(f64::to_bits),
            segment_by_segment().map(f64::to_bits)
        );
        let cos = trig::cos(r(-1.5, 1.5));
        let width: f64 = widths.iter().sum();
        assert_eq!(
            crush::crush_force_from_cos(k, &widths, &depths, cos).to_bits(),
            crush::crush_force_from_sums(k, width, crush::mean_crush_measured(&widths, &depths), cos).to_bits()
        );
    }
}
