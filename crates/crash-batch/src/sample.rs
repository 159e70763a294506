//! Generated inputs for benchmarks and tests: plausible damage-only rows
//! (US units) of every face, 2, 4 and 6 crush points, offsets, oblique
//! PDOFs, A/B/G and class stiffness; deterministic for a seed.

use std::fmt::Write;

/// A small deterministic generator (xorshift64*), enough for test data.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// One of `n`.
    pub fn pick(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// The header of [`damage_only_rows`].
pub const DAMAGE_ONLY_HEADER: &str = "id,\
v1_weight_lb,v1_front_axle_in,v1_rear_axle_in,v1_yaw_radius_in,v1_length_in,v1_width_in,v1_front_overhang_in,\
v1_face,v1_damage_width_in,v1_offset_in,v1_c1_in,v1_c2_in,v1_c3_in,v1_c4_in,v1_c5_in,v1_c6_in,v1_pdof_deg,\
v1_a_lb_in,v1_b_lb_in2,v1_class,\
v2_weight_lb,v2_front_axle_in,v2_rear_axle_in,v2_yaw_radius_in,v2_length_in,v2_width_in,v2_front_overhang_in,\
v2_face,v2_damage_width_in,v2_offset_in,v2_c1_in,v2_c2_in,v2_c3_in,v2_c4_in,v2_c5_in,v2_c6_in,v2_pdof_deg,\
v2_a_lb_in,v2_b_lb_in2,v2_class";

/// One vehicle's fields of a damage-only row.
fn vehicle(rng: &mut Rng, face: &str, out: &mut String) {
    let weight = rng.range(2000.0, 5200.0).round();
    let a = rng.range(36.0, 50.0).round();
    let b = rng.range(54.0, 70.0).round();
    let k = ((a * b).sqrt() * rng.range(0.95, 1.15)).round();
    let overhang = rng.range(30.0, 40.0).round();
    let length = (a + b + overhang + rng.range(35.0, 55.0)).round();
    let width = rng.range(66.0, 78.0).round();
    let size = if matches!(face, "front" | "rear") {
        width
    } else {
        length
    };
    let damage_width = (size * rng.range(0.4, 0.95)).round();
    let room = (size - damage_width) / 2.0;
    let offset = (rng.range(-room, room) * 0.9).round();
    let points = [2, 4, 6][rng.pick(3)];
    let _ = write!(
        out,
        ",{weight},{a},{b},{k},{length},{width},{overhang},{face},{damage_width},{offset}"
    );
    let peak = rng.range(2.0, 22.0);
    for j in 0..6 {
        if j < points {
            let x = j as f64 / (points - 1) as f64;
            let shape = 1.0 - (2.0 * x - 1.0).powi(2) * rng.range(0.2, 0.8);
            let _ = write!(out, ",{:.1}", peak * shape);
        } else {
            out.push(',');
        }
    }
    let normal: f64 = match face {
        "front" => 0.0,
        "right" => 90.0,
        "rear" => 180.0,
        _ => -90.0,
    };
    let pdof = (normal + rng.range(-25.0, 25.0)).round();
    let _ = write!(out, ",{pdof}");
    if rng.pick(4) == 0 {
        let _ = write!(out, ",,,{}", 1 + rng.pick(5));
    } else {
        let (a, b) = if matches!(face, "front" | "rear") {
            (rng.range(200.0, 450.0), rng.range(30.0, 120.0))
        } else {
            (rng.range(80.0, 200.0), rng.range(30.0, 80.0))
        };
        let _ = write!(out, ",{a:.1},{b:.1},");
    }
}

/// `n` damage-only rows with [`DAMAGE_ONLY_HEADER`] (no trailing header
/// line is repeated), `\n`-terminated.
pub fn damage_only_rows(n: usize, seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let mut out = String::with_capacity(n * 260 + 1024);
    out.push_str(DAMAGE_ONLY_HEADER);
    out.push('\n');
    const PAIRS: [(&str, &str); 6] = [
        ("front", "front"),
        ("front", "rear"),
        ("right", "front"),
        ("left", "front"),
        ("front", "left"),
        ("rear", "front"),
    ];
    for i in 0..n {
        let (f1, f2) = PAIRS[rng.pick(PAIRS.len())];
        let _ = write!(out, "{}", i + 1);
        vehicle(&mut rng, f1, &mut out);
        vehicle(&mut rng, f2, &mut out);
        out.push('\n');
    }
    out
}

/// The header of [`full_rows`].
pub const FULL_HEADER: &str = "id,\
v1_weight_lb,v1_front_axle_in,v1_rear_axle_in,v1_yaw_radius_in,v1_length_in,v1_width_in,v1_front_overhang_in,\
v1_approach_course_deg,v1_separation_course_deg,v1_spin_angle_deg,v1_spin_distance_ft,v1_final_distance_ft,\
v1_friction,v1_braking,v1_face,v1_damage_width_in,v1_offset_in,v1_c1_in,v1_c2_in,v1_c3_in,v1_c4_in,v1_c5_in,v1_c6_in,\
v1_pdof_deg,v1_a_lb_in,v1_b_lb_in2,v1_g_lb,\
v2_weight_lb,v2_front_axle_in,v2_rear_axle_in,v2_yaw_radius_in,v2_length_in,v2_width_in,v2_front_overhang_in,\
v2_approach_course_deg,v2_separation_course_deg,v2_spin_angle_deg,v2_spin_distance_ft,v2_final_distance_ft,\
v2_friction,v2_braking,v2_face,v2_damage_width_in,v2_offset_in,v2_c1_in,v2_c2_in,v2_c3_in,v2_c4_in,v2_c5_in,v2_c6_in,\
v2_pdof_deg,v2_a_lb_in,v2_b_lb_in2,v2_g_lb";

/// `n` full rows (site data and damage, both vehicles spinning out) with
/// [`FULL_HEADER`]: examples/intersection.toml with every measurement
/// moved by a few per cent, `\n`-terminated.
pub fn full_rows(n: usize, seed: u64) -> String {
    // (weight, a, b, k, length, width, overhang, approach, separation course,
    //  spin angle, spin distance, final distance, friction, braking, face,
    //  damage width, offset, crush, pdof, A, B, G) of examples/intersection.toml.
    type Vehicle = ([f64; 14], &'static str, f64, f64, [f64; 6], f64, [f64; 3]);
    const VEHICLES: [Vehicle; 2] = [
        (
            [
                3000.0, 42.0, 62.0, 50.0, 188.0, 70.0, 38.0, 0.0, -49.0, 61.0, 33.0, 4.0, 0.75, 0.3,
            ],
            "right",
            70.0,
            20.0,
            [4.0, 10.0, 15.0, 16.0, 11.0, 5.0],
            65.0,
            [143.0, 50.0, 203.0],
        ),
        (
            [
                4200.0, 50.0, 64.0, 56.0, 192.0, 76.0, 36.0, -90.0, -69.0, 138.0, 27.0, 6.0, 0.75, 0.25,
            ],
            "front",
            60.0,
            0.0,
            [9.0, 11.0, 12.0, 12.0, 11.0, 9.0],
            -25.0,
            [356.0, 34.0, 1874.0],
        ),
    ];
    let mut rng = Rng::new(seed);
    let mut out = String::with_capacity(n * 330 + 1024);
    out.push_str(FULL_HEADER);
    out.push('\n');
    for i in 0..n {
        let _ = write!(out, "{}", i + 1);
        for (site, face, width, offset, crush, pdof, stiffness) in &VEHICLES {
            for (j, x) in site.iter().enumerate() {
                // Dimensions a few per cent; angles a few degrees.
                let moved = match j {
                    7..=9 => x + rng.range(-5.0, 5.0),
                    12 | 13 => x * rng.range(0.93, 1.07),
                    _ => x * rng.range(0.95, 1.05),
                };
                let _ = write!(out, ",{moved:.1}");
            }
            let _ = write!(out, ",{face},{width},{offset}");
            let depth = rng.range(0.8, 1.2);
            for c in crush {
                let _ = write!(out, ",{:.1}", c * depth * rng.range(0.95, 1.05));
            }
            let _ = write!(out, ",{:.0}", pdof + rng.range(-5.0, 5.0));
            for s in stiffness {
                let _ = write!(out, ",{s}");
            }
        }
        out.push('\n');
    }
    out
}
