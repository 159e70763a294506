//! One run-out simulated to rest (issue 18: "tens of microseconds, so that
//! Monte Carlo can sample it"): the sedan of examples/intersection.toml
//! spinning out at 11 m/s and 150°/s with θ = 0.3 on μ = 0.75 (about 2 s,
//! some 370 RK4 steps at 10 ms), without the path and with it; and one
//! inverse solution from its rest pose.

use crash_core::scene::{Point, Pose};
use crash_core::simulate::{
    simulate, simulate_end, solve_separation, Body, Ground, InverseOptions, Options, State, Tyres,
};
use crash_core::units::{INCH, POUND_MASS};

fn main() {
    divan::main();
}

fn sedan() -> Body {
    let m = 3000.0 * POUND_MASS;
    Body {
        mass: m,
        yaw_inertia: m * (50.0 * INCH) * (50.0 * INCH),
        front_axle: 42.0 * INCH,
        rear_axle: 62.0 * INCH,
        track: 60.0 * INCH,
    }
}

fn start() -> State {
    let pose = Pose {
        at: Point::new(0.0, 0.0),
        heading: 0.0,
    };
    State::at_separation(pose, 11.0, -0.85, 150f64.to_radians())
}

#[divan::bench]
fn run_out_to_rest(bencher: divan::Bencher) {
    let (body, tyres, ground, o) = (sedan(), Tyres::uniform(0.3), Ground::level(0.75), Options::default());
    bencher.bench(|| simulate_end(&body, &tyres, &ground, divan::black_box(start()), &o).unwrap());
}

#[divan::bench]
fn run_out_with_path(bencher: divan::Bencher) {
    let (body, tyres, ground, o) = (sedan(), Tyres::uniform(0.3), Ground::level(0.75), Options::default());
    bencher.bench(|| simulate(&body, &tyres, &ground, divan::black_box(start()), &o).unwrap());
}

#[divan::bench(sample_count = 20)]
fn inverse_from_rest(bencher: divan::Bencher) {
    let (body, tyres, ground) = (sedan(), Tyres::uniform(0.3), Ground::level(0.75));
    let end = simulate_end(&body, &tyres, &ground, start(), &Options::default()).unwrap();
    let from = start().pose();
    let o = InverseOptions::default();
    bencher.bench(|| {
        solve_separation(
            &body,
            &tyres,
            &ground,
            from,
            divan::black_box(end.rest.pose()),
            None,
            &o,
        )
        .unwrap()
    });
}
