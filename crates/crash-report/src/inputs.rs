//! The inputs of a case as the readable and the HTML report list them: one
//! row a quantity, a value a vehicle, in the case's units, so that the two
//! reports cannot echo an input two ways.

use crate::quantities::input;
use crate::text::{decimals, show, FIXED_OBJECT};
use crash_core::case::{Case, Damage, DamagePart, Derived, Trajectory, Vehicle};
use crash_core::units::Dimension::{self, Angle, Force, ForcePerArea, ForcePerLength, Length, Mass, Speed};
use crash_outputs::Out;

/// One input, both vehicles' values.
pub(crate) struct Row {
    pub label: &'static str,
    /// The paper's equation, or "".
    pub eq: &'static str,
    pub values: [String; 2],
}

/// How lists of crush depths are written.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lists {
    /// The readable report's: the number of points, then the depths cut to
    /// the width of its column.
    Short,
    /// The HTML report's: every depth, with its unit.
    Full,
}

fn row(label: &'static str, eq: &'static str, case: &Case, f: impl Fn(&Vehicle) -> String) -> Row {
    Row {
        label,
        eq,
        values: [f(&case.vehicles[0]), f(&case.vehicles[1])],
    }
}

/// A value in case units with its unit, as the reports print it.
fn val(o: Out, si: f64, dim: Dimension) -> String {
    show(Some(o.dim(si, dim)), decimals(dim, o.0), o.display(dim))
}

fn opt(o: Out, si: Option<f64>, dim: Dimension) -> String {
    si.map_or("—".to_string(), |x| val(o, x, dim))
}

/// A ground distance (ft or m).
fn ground(o: Out, si: f64) -> String {
    show(Some(o.distance(si)), 1, o.distance_symbol())
}

/// Mass and geometry: a fixed object has none of its own (issue 9, finding 8).
pub(crate) fn vehicle(case: &Case, o: Out) -> Vec<Row> {
    let geometry = |x: &Vehicle, si: f64| if x.fixed { "—".to_string() } else { val(o, si, Length) };
    vec![
        row(input::MASS, "", case, |x| {
            if x.fixed {
                FIXED_OBJECT.into()
            } else {
                val(o, x.body.mass, Mass)
            }
        }),
        row(input::FRONT_AXLE, "", case, |x| geometry(x, x.body.front_axle)),
        row(input::REAR_AXLE, "", case, |x| geometry(x, x.body.rear_axle)),
        row(input::YAW_RADIUS, "", case, |x| geometry(x, x.body.yaw_radius)),
    ]
}

/// The courses at impact and at separation, and a separation speed given.
pub(crate) fn motion(case: &Case, o: Out) -> Vec<Row> {
    vec![
        row(input::APPROACH_COURSE, "", case, |x| val(o, x.approach_course, Angle)),
        row(input::APPROACH_SIDESLIP, "", case, |x| {
            val(o, x.approach_sideslip, Angle)
        }),
        row(input::SEPARATION_COURSE, "", case, |x| {
            opt(o, x.separation_course, Angle)
        }),
        row(input::SEPARATION_SPEED, "", case, |x| opt(o, x.separation_speed, Speed)),
    ]
}

/// The run-out of each vehicle.
pub(crate) fn runout(case: &Case, o: Out) -> Vec<Row> {
    let run = |label, f: fn(Out, &Trajectory) -> String| {
        row(label, "", case, |x| {
            x.trajectory.as_ref().map_or("—".into(), |t| f(o, t))
        })
    };
    vec![
        run(input::SPIN_ANGLE, |o, t| val(o, t.spin_angle, Angle)),
        run(input::SPIN_DISTANCE, |o, t| ground(o, t.spin_distance)),
        run(input::FINAL_DISTANCE, |o, t| ground(o, t.final_distance)),
        run(input::FRICTION, |_, t| format!("{:.2}", t.friction)),
        run(input::BRAKING, |_, t| format!("{:.2}", t.braking)),
    ]
}

/// The damage of each vehicle: where, how deep, and the stiffness.
pub(crate) fn damage(case: &Case, o: Out, lists: Lists) -> Vec<Row> {
    let dm =
        |label, eq, f: &dyn Fn(&Damage) -> String| row(label, eq, case, |x| x.damage.as_ref().map_or("—".into(), f));
    let mut rows = vec![
        dm(input::FACE, "", &|d| d.face.name().to_string()),
        dm(input::DAMAGE_WIDTH, "", &|d| val(o, d.width(), Length)),
    ];
    if lists == Lists::Short {
        rows.push(dm(input::CRUSH_POINTS, "", &|d| format!("{}", d.crush().len())));
    }
    rows.extend([
        dm(input::CRUSH, "", &|d| match lists {
            Lists::Short => short_list(o, d.crush()),
            Lists::Full if d.crush().is_empty() => "none measured".to_string(),
            Lists::Full => format!("{} {}", full_list(o, d.crush()), o.display(Length)),
        }),
        dm(input::OFFSET, "", &|d| val(o, d.offset, Length)),
        dm(input::PDOF, "", &|d| opt(o, d.pdof, Angle)),
        dm(input::STIFFNESS_A, "3.1c", &|d| val(o, d.stiffness.A, ForcePerLength)),
        dm(input::STIFFNESS_B, "3.1d", &|d| {
            show(Some(o.dim(d.stiffness.B, ForcePerArea)), 2, o.display(ForcePerArea))
        }),
        dm(input::STIFFNESS_G, "3.1b", &|d| val(o, d.stiffness.G, Force)),
        dm(input::SCRAPE, "", &|d| val(o, d.scrape, Length)),
    ]);
    rows
}

/// The corner part of a damage (the paper's Figure 2c), when a vehicle has one.
pub(crate) fn corner(case: &Case, o: Out, lists: Lists) -> Vec<Row> {
    if !case
        .vehicles
        .iter()
        .any(|v| v.damage.as_ref().is_some_and(|d| d.corner.is_some()))
    {
        return Vec::new();
    }
    let cr = |label, eq, f: &dyn Fn(&DamagePart) -> String| {
        row(label, eq, case, |x| {
            x.damage
                .as_ref()
                .map_or("—".into(), |d| d.corner.as_ref().map_or("—".into(), f))
        })
    };
    let mut rows = vec![
        cr(input::CORNER_FACE, "Fig. 2c", &|c| c.face.name().to_string()),
        cr("  width", "", &|c| val(o, c.width(), Length)),
        cr("  crush depths", "", &|c| match lists {
            Lists::Short => short_list(o, c.crush()),
            Lists::Full => full_list(o, c.crush()),
        }),
    ];
    let (a, b, g) = (ForcePerLength, ForcePerArea, Force);
    rows.extend(match lists {
        Lists::Short => vec![
            cr("  offset", "", &|c| val(o, c.offset, Length)),
            cr("  A, B", "", &|c| {
                format!("{:.0}, {:.1}", o.dim(c.stiffness.A, a), o.dim(c.stiffness.B, b))
            }),
        ],
        Lists::Full => vec![cr("  A, B, G", "", &|c| {
            let s = c.stiffness;
            format!("{:.0}, {:.1}, {:.0}", o.dim(s.A, a), o.dim(s.B, b), o.dim(s.G, g))
        })],
    });
    rows
}

/// A derived input's value, in case units.
pub(crate) fn derived_value(o: Out, d: &Derived) -> String {
    if d.ground {
        ground(o, d.value)
    } else {
        val(o, d.value, d.dimension)
    }
}

/// Depths (m) in case lengths, one decimal fewer than the report's lengths,
/// cut to the readable report's column.
pub(crate) fn short_list(o: Out, depths: &[f64]) -> String {
    let decimals = decimals(Length, o.0).saturating_sub(1);
    let joined = depths
        .iter()
        .map(|v| format!("{:.decimals$}", o.dim(*v, Length)))
        .collect::<Vec<_>>()
        .join(",");
    let width = crate::text::COL;
    if joined.chars().count() < width {
        joined
    } else {
        format!("{}…", joined.chars().take(width - 2).collect::<String>())
    }
}

/// Depths (m) in case lengths to one decimal, all of them.
fn full_list(o: Out, depths: &[f64]) -> String {
    depths
        .iter()
        .map(|c| format!("{:.1}", o.dim(*c, Length)))
        .collect::<Vec<_>>()
        .join(", ")
}
