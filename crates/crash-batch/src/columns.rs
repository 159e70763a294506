//! The input columns: which quantity each header names, in which unit.
//!
//! A column name is `v1_` or `v2_` (the vehicle), a quantity, and for a
//! dimensioned quantity its unit: `v1_weight_lb`, `v2_c3_cm`,
//! `v1_separation_speed_kmh`. Names ignore letter case and surrounding
//! blanks. Columns that name no vehicle and no known case column (`id`,
//! `notes`, …) are carried through to the output untouched; an unknown name
//! that starts with `v1_` or `v2_` is an error (a typing error would
//! otherwise drop a value silently), with the nearest known name.

use std::collections::HashMap;

use crash_case::source::Key;
use crash_core::units::{UnitSystem, DEGREE, FOOT, INCH, KMH, MPH, POUND_FORCE, POUND_MASS};

/// What a column holds and which units it may carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Class {
    Mass,
    /// A vehicle dimension, crush depth, offset.
    Length,
    /// A distance on the ground.
    Ground,
    Speed,
    Angle,
    YawRate,
    /// Stiffness A, force per unit width.
    StiffnessA,
    /// Stiffness B, force per unit width per unit crush.
    StiffnessB,
    /// Stiffness G, force.
    StiffnessG,
    /// A time (an event data recorder's).
    Time,
    /// A pure number (friction, braking fraction).
    Number,
    /// Text (name, face, class, vehicle query, mode).
    Text,
}

/// One unit a column name may end with.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Unit {
    /// The name's ending after the last quantity word, e.g. `lb_in2`.
    pub(crate) suffix: &'static str,
    /// SI value of one unit.
    pub(crate) factor: f64,
    /// The unit system it belongs to (`None`: both, like degrees).
    pub(crate) system: Option<UnitSystem>,
}

const fn unit(suffix: &'static str, factor: f64, system: Option<UnitSystem>) -> Unit {
    Unit { suffix, factor, system }
}

const US: Option<UnitSystem> = Some(UnitSystem::Us);
const SI: Option<UnitSystem> = Some(UnitSystem::Metric);

const MASS_UNITS: &[Unit] = &[unit("lb", POUND_MASS, US), unit("kg", 1.0, SI)];
const LENGTH_UNITS: &[Unit] = &[
    unit("in", INCH, US),
    unit("cm", 0.01, SI),
    unit("mm", 1e-3, SI),
    unit("m", 1.0, SI),
];
const GROUND_UNITS: &[Unit] = &[unit("ft", FOOT, US), unit("m", 1.0, SI)];
const SPEED_UNITS: &[Unit] = &[unit("mph", MPH, US), unit("kmh", KMH, SI)];
const ANGLE_UNITS: &[Unit] = &[unit("deg", DEGREE, None)];
const YAW_RATE_UNITS: &[Unit] = &[unit("deg_s", DEGREE, None)];
const A_UNITS: &[Unit] = &[
    unit("lb_in", POUND_FORCE / INCH, US),
    unit("n_m", 1.0, SI),
    unit("kn_m", 1e3, SI),
];
const B_UNITS: &[Unit] = &[
    unit("lb_in2", POUND_FORCE / (INCH * INCH), US),
    unit("n_m2", 1.0, SI),
    unit("kn_m2", 1e3, SI),
];
const G_UNITS: &[Unit] = &[unit("lb", POUND_FORCE, US), unit("n", 1.0, SI), unit("kn", 1e3, SI)];
const TIME_UNITS: &[Unit] = &[unit("s", 1.0, None), unit("ms", 1e-3, None)];

impl Class {
    /// The units a column of this class may end with; empty for unitless.
    pub(crate) fn units(self) -> &'static [Unit] {
        match self {
            Class::Mass => MASS_UNITS,
            Class::Length => LENGTH_UNITS,
            Class::Ground => GROUND_UNITS,
            Class::Speed => SPEED_UNITS,
            Class::Angle => ANGLE_UNITS,
            Class::YawRate => YAW_RATE_UNITS,
            Class::StiffnessA => A_UNITS,
            Class::StiffnessB => B_UNITS,
            Class::StiffnessG => G_UNITS,
            Class::Time => TIME_UNITS,
            Class::Number | Class::Text => &[],
        }
    }
}

/// A per-vehicle input quantity: crash-case's key of the field, whose
/// [`Key::column`] is its index among a vehicle's [`SLOTS`].
pub(crate) type Slot = Key;

/// Number of [`Slot`]s: the keys that are columns.
pub(crate) const SLOTS: usize = crash_case::source::COLUMNS;

/// The index of a column's key among a vehicle's slots (past them for a
/// key that is no column: indexing with it fails).
#[inline(always)]
pub(crate) fn slot_index(slot: Slot) -> usize {
    slot.column().unwrap_or(SLOTS)
}

/// One per-vehicle column kind: its base names (alternatives), slot, class
/// and a description for the docs.
pub(crate) struct Quantity {
    pub(crate) names: &'static [&'static str],
    pub(crate) slot: Slot,
    pub(crate) class: Class,
    pub(crate) describe: &'static str,
}

const fn q(names: &'static [&'static str], slot: Slot, class: Class, describe: &'static str) -> Quantity {
    Quantity {
        names,
        slot,
        class,
        describe,
    }
}

/// Every per-vehicle quantity, in the order of the docs.
pub(crate) const QUANTITIES: &[Quantity] = &[
    q(&["name"], Key::Name, Class::Text, "free text (default \"Vehicle 1\")"),
    q(
        &["weight", "mass"],
        Key::Mass,
        Class::Mass,
        "weight or mass (one of the two), > 0",
    ),
    q(
        &["front_axle"],
        Key::FrontAxle,
        Class::Length,
        "a, mass centre to front axle, > 0",
    ),
    q(
        &["rear_axle"],
        Key::RearAxle,
        Class::Length,
        "b, mass centre to rear axle, > 0",
    ),
    q(
        &["yaw_radius"],
        Key::YawRadius,
        Class::Length,
        "k, yaw radius of gyration, > 0",
    ),
    q(
        &["length"],
        Key::Length,
        Class::Length,
        "overall length, > front_overhang + a + b (needed with damage)",
    ),
    q(
        &["width"],
        Key::Width,
        Class::Length,
        "overall width, > 0 (needed with damage)",
    ),
    q(
        &["front_overhang"],
        Key::FrontOverhang,
        Class::Length,
        "front axle to front face, ≥ 0 (needed with damage)",
    ),
    q(
        &["approach_course"],
        Key::ApproachCourse,
        Class::Angle,
        "ν_o, course at impact (site data; see below for damage-only rows)",
    ),
    q(
        &["approach_sideslip"],
        Key::ApproachSideslip,
        Class::Angle,
        "β_o, sideslip at impact (default 0)",
    ),
    q(
        &["separation_course"],
        Key::SeparationCourse,
        Class::Angle,
        "ν_s, course at separation",
    ),
    q(
        &["separation_speed"],
        Key::SeparationSpeed,
        Class::Speed,
        "U_s, given directly, ≥ 0 (overrides the run-out)",
    ),
    q(
        &["separation_yaw_rate"],
        Key::SeparationYawRate,
        Class::YawRate,
        "ψ̇_s, given directly (overrides the run-out)",
    ),
    q(
        &["spin_angle"],
        Key::SpinAngle,
        Class::Angle,
        "ψ_s, run-out rotation, signed (default 0)",
    ),
    q(
        &["spin_distance"],
        Key::SpinDistance,
        Class::Ground,
        "s_s, travel while spinning, ≥ 0 (required with a run-out)",
    ),
    q(
        &["final_distance"],
        Key::FinalDistance,
        Class::Ground,
        "s_f, translation after rotation, ≥ 0 (default 0)",
    ),
    q(
        &["friction"],
        Key::Friction,
        Class::Number,
        "μ, tyre–road friction, > 0 and ≤ 2 (required with a run-out)",
    ),
    q(
        &["braking"],
        Key::Braking,
        Class::Number,
        "θ, braking fraction 0–1 (default 1)",
    ),
    q(&["face"], Key::Face, Class::Text, "front, rear, left or right"),
    q(
        &["damage_width"],
        Key::DamageWidth,
        Class::Length,
        "L, damage width, > 0",
    ),
    q(
        &["offset"],
        Key::Offset,
        Class::Length,
        "D, damage centre from the centre of the face (default 0)",
    ),
    q(
        &["pdof"],
        Key::Pdof,
        Class::Angle,
        "estimated PDOF, 0 = from dead ahead, 90 = from the right (default: the face normal)",
    ),
    q(
        &["scrape"],
        Key::Scrape,
        Class::Length,
        "s_v, intervehicle sliding on this vehicle, ≥ 0 (default 0)",
    ),
    q(&["c1"], Key::Crush(0), Class::Length, "crush depth C1, ≥ 0"),
    q(&["c2"], Key::Crush(1), Class::Length, "crush depth C2"),
    q(&["c3"], Key::Crush(2), Class::Length, "crush depth C3"),
    q(&["c4"], Key::Crush(3), Class::Length, "crush depth C4"),
    q(&["c5"], Key::Crush(4), Class::Length, "crush depth C5"),
    q(&["c6"], Key::Crush(5), Class::Length, "crush depth C6"),
    q(&["a"], Key::StiffnessA, Class::StiffnessA, "stiffness A, > 0"),
    q(&["b"], Key::StiffnessB, Class::StiffnessB, "stiffness B, > 0"),
    q(
        &["g"],
        Key::StiffnessG,
        Class::StiffnessG,
        "stiffness G, ≥ 0 (default A²/2B)",
    ),
    q(
        &["class"],
        Key::Class,
        Class::Text,
        "CRASH3 size class 1–5 (Table 1 line of the face, this vehicle's mass and width)",
    ),
    q(
        &["nhtsa_vehicle"],
        Key::TestsVehicle,
        Class::Text,
        "make model year of the bundled NHTSA tests, e.g. \"honda civic 2003\" (front face only)",
    ),
    q(
        &["nhtsa_intercept"],
        Key::TestsIntercept,
        Class::Speed,
        "assumed intercept V_o for nhtsa_vehicle, ≥ 0 and < 30 mph (default 5 mph)",
    ),
    q(
        &["edr_speed"],
        Key::EdrSpeed,
        Class::Speed,
        "event data recorder: pre-crash speed, ≥ 0 (with edr_time_before_impact)",
    ),
    q(
        &["edr_time_before_impact"],
        Key::EdrTime,
        Class::Time,
        "how long before impact edr_speed was recorded, ≥ 0",
    ),
    q(
        &["edr_deceleration"],
        Key::EdrDeceleration,
        Class::Number,
        "braking between edr_speed and impact, in g, 0–2 (default 0)",
    ),
    q(
        &["edr_impact_speed"],
        Key::EdrImpactSpeed,
        Class::Speed,
        "the recorder's speed at impact, ≥ 0 (instead of edr_speed)",
    ),
    q(
        &["edr_delta_v_longitudinal"],
        Key::EdrLongitudinal,
        Class::Speed,
        "maximum longitudinal delta-V, forward + (a frontal impact is −)",
    ),
    q(
        &["edr_delta_v_lateral"],
        Key::EdrLateral,
        Class::Speed,
        "maximum lateral delta-V, to the right + (an impact on the right is −)",
    ),
    q(
        &["edr_window"],
        Key::EdrWindow,
        Class::Time,
        "delta-V recording window, > 0 (default 250 ms)",
    ),
    q(
        &["edr_records_lateral"],
        Key::EdrRecordsLateral,
        Class::Text,
        "true or false (yes, no): the recorder records a lateral delta-V (default true)",
    ),
    q(
        &["edr_complete"],
        Key::EdrComplete,
        Class::Text,
        "true or false (yes, no): the event was recorded complete (default true)",
    ),
];

/// A whole-case text column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CaseColumn {
    /// `revised` or `crash3`.
    Mode,
    /// Free text.
    Title,
}

/// Names of the whole-case columns.
pub(crate) const CASE_COLUMNS: &[(&str, CaseColumn)] = &[("mode", CaseColumn::Mode), ("title", CaseColumn::Title)];

/// What one input column is.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Role {
    /// A per-vehicle value: vehicle 0 or 1, its slot, and the SI value of
    /// one unit of the column (1 for unitless and text).
    Value {
        vehicle: usize,
        slot: Slot,
        class: Class,
        factor: f64,
    },
    /// A whole-case column.
    Case(CaseColumn),
    /// Any other column: carried through.
    Through,
}

/// A column whose fields a row reads (a vehicle's value, or the mode),
/// resolved once per file: the row's loop goes over these alone.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Step {
    /// The column.
    pub(crate) col: u32,
    /// Its vehicle (0 or 1) and slot ([`slot_index`]), or [`MODE`].
    pub(crate) cell: (usize, usize),
    /// Its class, and the SI value of one unit of the column (1 for
    /// unitless and text).
    pub(crate) unit: (Class, f64),
}

/// [`Step::cell`] of the row's mode: past both vehicles'.
pub(crate) const MODE: (usize, usize) = (2, 0);

/// The header, resolved.
#[derive(Debug)]
pub(crate) struct Schema {
    /// Column names as written (trimmed, without a byte-order mark).
    pub(crate) names: Vec<String>,
    pub(crate) roles: Vec<Role>,
    /// The columns read, in header order (from `roles`).
    pub(crate) steps: Vec<Step>,
    /// Whether some quantity has more than one column (`v1_weight_lb` and
    /// `v1_mass_kg`): only then can a row give it twice.
    pub(crate) twice: bool,
    /// Columns of each (vehicle, slot): `slots[vehicle * SLOTS + slot]`.
    slots: Vec<Vec<usize>>,
    /// The unit system of the results: metric when every column with a
    /// unit is metric, else US.
    pub(crate) system: UnitSystem,
    /// Column index by lower-case name (JSON Lines keys).
    pub(crate) by_name: HashMap<String, usize>,
}

impl Schema {
    /// The columns that give (vehicle, slot), in header order.
    pub(crate) fn columns(&self, vehicle: usize, slot: Slot) -> &[usize] {
        &self.slots[vehicle * SLOTS + slot_index(slot)]
    }

    /// The name a message uses for a quantity: its column if the header has
    /// one, else the canonical name in the results' unit system.
    pub(crate) fn name_of(&self, vehicle: usize, slot: Slot) -> String {
        match self.columns(vehicle, slot).first() {
            Some(&c) => self.names[c].clone(),
            None => canonical_name(vehicle, slot, self.system),
        }
    }
}

/// The canonical column name of a quantity in a unit system:
/// `v1_weight_lb`, `v2_c3_m`.
pub(crate) fn canonical_name(vehicle: usize, slot: Slot, system: UnitSystem) -> String {
    let quantity = QUANTITIES
        .iter()
        .find(|q| q.slot == slot)
        .expect("every slot has a quantity");
    let base = match (slot, system) {
        (Key::Mass, UnitSystem::Metric) => "mass",
        _ => quantity.names[0],
    };
    let units = quantity.class.units();
    let unit = units
        .iter()
        .find(|u| u.system.is_none_or(|s| s == system))
        .or(units.first());
    match unit {
        Some(u) => format!("v{}_{base}_{}", vehicle + 1, u.suffix),
        None => format!("v{}_{base}", vehicle + 1),
    }
}

/// Every name a per-vehicle column may have, without the `vN_` prefix.
fn all_bases() -> Vec<String> {
    let mut out = Vec::new();
    for quantity in QUANTITIES {
        for base in quantity.names {
            let units = quantity.class.units();
            if units.is_empty() {
                out.push(base.to_string());
            }
            for u in units {
                out.push(format!("{base}_{}", u.suffix));
            }
        }
    }
    out
}

/// The quantity, class and unit of a name without its vehicle prefix, or
/// why it is not one.
fn resolve(rest: &str) -> Result<(&'static Quantity, Option<&'static Unit>), String> {
    for quantity in QUANTITIES {
        for base in quantity.names {
            let units = quantity.class.units();
            if units.is_empty() {
                if rest == *base {
                    return Ok((quantity, None));
                }
                continue;
            }
            if rest == *base {
                let list: Vec<&str> = units.iter().map(|u| u.suffix).collect();
                return Err(format!(
                    "needs its unit in the name: {}",
                    list.iter()
                        .map(|s| format!("{base}_{s}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            if let Some(suffix) = rest.strip_prefix(base).and_then(|s| s.strip_prefix('_')) {
                if let Some(u) = units.iter().find(|u| u.suffix == suffix) {
                    return Ok((quantity, Some(u)));
                }
                // `c1_in` must not read as quantity `c` — only whole bases count.
                let longer = QUANTITIES
                    .iter()
                    .flat_map(|q| q.names.iter())
                    .any(|b| b.len() > base.len() && rest.starts_with(b));
                if !longer {
                    let list: Vec<&str> = units.iter().map(|u| u.suffix).collect();
                    return Err(format!("unit '{suffix}' is not one of {base}'s: {}", list.join(", ")));
                }
            }
        }
    }
    let bases = all_bases();
    let nearest = bases
        .iter()
        .map(|b| (strsim::jaro_winkler(rest, b), b))
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .filter(|(score, _)| *score > 0.8)
        .map(|(_, b)| b.clone());
    Err(match nearest {
        Some(b) => format!("unknown quantity '{rest}'; did you mean '{b}'?"),
        None => format!("unknown quantity '{rest}' (docs/batch.md lists the columns)"),
    })
}

/// Whether the values of a column are read (see `crate::reads_column`).
pub(crate) fn reads(name: &str) -> bool {
    let lower = name.trim().to_ascii_lowercase();
    (lower.starts_with("v1_") || lower.starts_with("v2_") || lower == "mode") && !crate::output::is_result_name(&lower)
}

/// Resolve a header. `reserved` tells result column names (refused as
/// input: an output file fed back in). Every problem of the header is
/// returned together.
pub(crate) fn schema(
    names: Vec<String>,
    forced: Option<UnitSystem>,
    reserved: impl Fn(&str) -> bool,
) -> Result<Schema, Vec<String>> {
    let mut problems = Vec::new();
    let mut roles = Vec::with_capacity(names.len());
    let mut slots = vec![Vec::new(); 2 * SLOTS];
    let mut systems = Vec::new();
    let mut by_name = HashMap::new();
    for (i, raw) in names.iter().enumerate() {
        let lower = raw.trim().to_ascii_lowercase();
        let at = format!("column {} '{raw}'", i + 1);
        if lower.is_empty() {
            problems.push(format!("{at}: a column without a name"));
        }
        if let Some(j) = by_name.insert(lower.clone(), i) {
            problems.push(format!("{at}: the same name as column {}", j + 1));
        }
        let vehicle = if lower.starts_with("v1_") {
            Some(0)
        } else if lower.starts_with("v2_") {
            Some(1)
        } else {
            None
        };
        if reserved(&lower) {
            problems.push(format!(
                "{at}: a result column of crash batch (is this an output file? remove the result columns to run it again)"
            ));
            roles.push(Role::Through);
            continue;
        }
        let Some(vehicle) = vehicle else {
            match CASE_COLUMNS.iter().find(|(n, _)| *n == lower) {
                Some((_, c)) => roles.push(Role::Case(*c)),
                None => roles.push(Role::Through),
            }
            continue;
        };
        match resolve(&lower[3..]) {
            Ok((quantity, unit)) => {
                if let Some(u) = unit {
                    systems.push(u.system);
                }
                slots[vehicle * SLOTS + slot_index(quantity.slot)].push(i);
                roles.push(Role::Value {
                    vehicle,
                    slot: quantity.slot,
                    class: quantity.class,
                    factor: unit.map_or(1.0, |u| u.factor),
                });
            }
            Err(why) => {
                problems.push(format!("{at}: {why}"));
                roles.push(Role::Through);
            }
        }
    }
    // The quantities every case needs: without a column for them no row
    // can be computed.
    for vehicle in 0..2 {
        for slot in [Key::Mass, Key::FrontAxle, Key::RearAxle, Key::YawRadius] {
            if slots[vehicle * SLOTS + slot_index(slot)].is_empty() {
                let system = forced.unwrap_or(UnitSystem::Us);
                let mut want = canonical_name(vehicle, slot, system);
                if slot == Key::Mass {
                    want = format!("{want} (or v{}_mass_kg)", vehicle + 1);
                }
                problems.push(format!("no column {want}: every case needs it"));
            }
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let metric = !systems.is_empty()
        && systems.iter().all(|s| s.is_none_or(|s| s == UnitSystem::Metric))
        && systems.iter().any(Option::is_some);
    let system = forced.unwrap_or(if metric { UnitSystem::Metric } else { UnitSystem::Us });
    let steps = roles
        .iter()
        .enumerate()
        .filter_map(|(i, role)| {
            let (cell, unit) = match *role {
                Role::Through | Role::Case(CaseColumn::Title) => return None,
                Role::Case(CaseColumn::Mode) => (MODE, (Class::Text, 1.0)),
                Role::Value {
                    vehicle,
                    slot,
                    class,
                    factor,
                } => ((vehicle, slot_index(slot)), (class, factor)),
            };
            Some(Step {
                col: i as u32,
                cell,
                unit,
            })
        })
        .collect();
    // (The mode has one name: a second column of it is refused above.)
    let twice = slots.iter().any(|columns| columns.len() > 1);
    Ok(Schema {
        names,
        roles,
        steps,
        twice,
        slots,
        system,
        by_name,
    })
}

/// The columns of the docs: one line per quantity with its names and units.
pub(crate) fn reference_table() -> String {
    let mut out = String::from("| column (after `v1_` / `v2_`) | units | meaning |\n|---|---|---|\n");
    for quantity in QUANTITIES {
        let units = quantity.class.units();
        let names: Vec<String> = quantity
            .names
            .iter()
            .map(|n| {
                if units.is_empty() {
                    format!("`{n}`")
                } else {
                    format!("`{n}_…`")
                }
            })
            .collect();
        let list = if units.is_empty() {
            match quantity.class {
                Class::Text => "text".to_string(),
                _ => "number".to_string(),
            }
        } else {
            units
                .iter()
                .map(|u| format!("`{}`", u.suffix))
                .collect::<Vec<_>>()
                .join(", ")
        };
        out.push_str(&format!(
            "| {} | {list} | {} |\n",
            names.join(" or "),
            quantity.describe
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every column quantity has a slot of its own, and every slot is one's.
    #[test]
    fn the_quantities_fill_the_slots() {
        let mut seen = [0; SLOTS];
        for q in QUANTITIES {
            seen[slot_index(q.slot)] += 1;
        }
        assert_eq!(seen, [1; SLOTS]);
        for key in [Key::Stiffness, Key::Edr, Key::Mode, Key::Crush(6)] {
            assert_eq!(key.column(), None, "{key:?}");
        }
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    const BASE: &[&str] = &[
        "v1_weight_lb",
        "v1_front_axle_in",
        "v1_rear_axle_in",
        "v1_yaw_radius_in",
        "v2_mass_kg",
        "v2_front_axle_m",
        "v2_rear_axle_m",
        "v2_yaw_radius_m",
    ];

    #[test]
    fn names_resolve_with_their_units() {
        let mut list = BASE.to_vec();
        list.extend(["id", "V1_C1_in", "v2_a_kn_m", "v2_b_n_m2", "v1_nhtsa_vehicle", "mode"]);
        let s = schema(names(&list), None, |_| false).unwrap();
        assert_eq!(s.columns(0, Key::Crush(0)), &[9]);
        assert!(matches!(s.roles[8], Role::Through));
        match s.roles[10] {
            Role::Value {
                vehicle, slot, factor, ..
            } => {
                assert_eq!((vehicle, slot), (1, Key::StiffnessA));
                assert!((factor - 1e3).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(s.roles[13], Role::Case(CaseColumn::Mode)));
        // Mixed units: the results are in US units.
        assert_eq!(s.system, UnitSystem::Us);
    }

    #[test]
    fn all_metric_columns_give_metric_results() {
        let list = [
            "v1_mass_kg",
            "v1_front_axle_m",
            "v1_rear_axle_m",
            "v1_yaw_radius_m",
            "v1_pdof_deg",
            "v2_mass_kg",
            "v2_front_axle_m",
            "v2_rear_axle_m",
            "v2_yaw_radius_cm",
        ];
        let s = schema(names(&list), None, |_| false).unwrap();
        assert_eq!(s.system, UnitSystem::Metric);
        let s = schema(names(&list), Some(UnitSystem::Us), |_| false).unwrap();
        assert_eq!(s.system, UnitSystem::Us);
    }

    #[test]
    fn header_problems_are_all_named() {
        let mut list = BASE.to_vec();
        list.extend([
            "v1_wieght_lb",
            "v1_c1_ft",
            "v1_width",
            "v1_front_axle_in",
            "closing_speed_mph",
        ]);
        let problems = schema(names(&list), None, |n| n == "closing_speed_mph").unwrap_err();
        assert_eq!(problems.len(), 5, "{problems:#?}");
        assert!(problems[0].contains("did you mean 'weight_lb'"), "{}", problems[0]);
        assert!(
            problems[1].contains("unit 'ft' is not one of c1's: in, cm, mm, m"),
            "{}",
            problems[1]
        );
        assert!(
            problems[2].contains("needs its unit in the name: width_in"),
            "{}",
            problems[2]
        );
        assert!(problems[3].contains("the same name as column 2"), "{}", problems[3]);
        assert!(problems[4].contains("a result column"), "{}", problems[4]);
        let problems = schema(names(&["v1_weight_lb"]), None, |_| false).unwrap_err();
        assert!(problems
            .iter()
            .any(|p| p.contains("no column v2_weight_lb (or v2_mass_kg)")));
        assert!(problems.iter().any(|p| p.contains("no column v1_front_axle_in")));
    }

    #[test]
    fn canonical_names() {
        assert_eq!(canonical_name(0, Key::Mass, UnitSystem::Us), "v1_weight_lb");
        assert_eq!(canonical_name(1, Key::Mass, UnitSystem::Metric), "v2_mass_kg");
        assert_eq!(canonical_name(1, Key::Crush(2), UnitSystem::Metric), "v2_c3_cm");
        assert_eq!(
            canonical_name(0, Key::SpinDistance, UnitSystem::Metric),
            "v1_spin_distance_m"
        );
        assert_eq!(canonical_name(0, Key::Pdof, UnitSystem::Metric), "v1_pdof_deg");
        assert_eq!(canonical_name(0, Key::Face, UnitSystem::Us), "v1_face");
    }
}
