//! The JSON result of `crash run CASE --json` (CONTRACT.md), in case units.

use crate::quantities::{CaseGet, Field, VehicleGet, CASE, VEHICLE};
use crash_core::case::{Case, Mode};
use crash_core::reconstruct::Reconstruction;
use crash_core::units::Dimension;
use crash_outputs::Out;
use serde_json::{json, Map, Value};

/// A number, or null for a missing or non-finite value.
fn num(v: Option<f64>) -> Value {
    match v {
        Some(x) if x.is_finite() => json!(x),
        _ => Value::Null,
    }
}

/// The flat fields of `list`, each read by `value`, in list order.
fn flat<G>(list: &[Field<G>], value: impl Fn(&Field<G>) -> Option<f64>, out: Out, into: &mut Map<String, Value>) {
    for field in list.iter().filter(|f| f.group.is_none()) {
        into.insert(field.key.into(), num(out.field(field, value(field))));
    }
}

/// The fields of `list` that the JSON writes in the nested object `group`.
fn nested<G>(list: &[Field<G>], value: impl Fn(&Field<G>) -> Option<f64>, out: Out, group: &str) -> Value {
    let mut m = Map::new();
    for field in list.iter().filter(|f| f.group == Some(group)) {
        m.insert(field.key.into(), num(out.field(field, value(field))));
    }
    Value::Object(m)
}

fn vehicle(case: &Case, rec: &Reconstruction, i: usize, out: Out) -> Value {
    let v = &rec.damage.vehicles[i];
    let of = |f: &Field<VehicleGet>| f.value(rec, i);
    let mut m = Map::new();
    m.insert("name".into(), json!(case.vehicles[i].name));
    flat(VEHICLE, of, out, &mut m);
    // Issue 12: a missing separation speed solved from a recorded impact speed.
    let solved = &crash_outputs::recorder::SEPARATION_FROM_MOMENTUM;
    m.insert(solved.key.into(), num(out.field(solved, solved.value(rec, i))));
    m.insert("pdof_source".into(), json!(v.pdof_source));
    let rebuilt = v
        .reconstructed_crush
        .as_ref()
        .map(|c| c.iter().map(|x| out.dim(*x, Dimension::Length)).collect::<Vec<_>>());
    m.insert("reconstructed_crush".into(), json!(rebuilt));
    m.insert(
        "crush_centroid".into(),
        if v.crush_centroid.is_some() {
            nested(VEHICLE, of, out, "crush_centroid")
        } else {
            Value::Null
        },
    );
    let spin = rec.separation[i].runout.map(|r| {
        let mut s = nested(VEHICLE, of, out, "spin");
        s["method"] = json!(r.method);
        s["iterations"] = json!(r.iterations);
        s["converged"] = json!(r.converged);
        s
    });
    m.insert("spin".into(), spin.unwrap_or(Value::Null));
    Value::Object(m)
}

/// The result as one JSON object, keys as CONTRACT.md names them (and more).
pub fn result(case: &Case, rec: &Reconstruction) -> Value {
    let out = Out(case.units);
    let pairs: Vec<Value> = rec
        .pairs()
        .into_iter()
        .map(|p| {
            let conv = |x: Option<f64>| num(x.map(|x| out.dim(x, p.dimension)));
            json!({
                "quantity": crash_outputs::pair_quantity(p.kind, p.vehicle),
                "site": conv(p.site),
                "damage": conv(p.damage),
                "difference": conv(p.difference()),
                "unit": out.symbol(p.dimension),
                "site_equation": p.site_equation,
                "damage_equation": p.damage_equation,
            })
        })
        .collect();
    let mut units = Map::new();
    for (k, d) in [
        ("speed", Dimension::Speed),
        ("length", Dimension::Length),
        ("energy", Dimension::Energy),
        ("force", Dimension::Force),
        ("angle", Dimension::Angle),
        ("yaw_rate", Dimension::YawRate),
        ("mass", Dimension::Mass),
        ("time", Dimension::Time),
    ] {
        units.insert(k.into(), json!(out.symbol(d)));
    }
    units.insert("distance".into(), json!(out.distance_symbol()));
    let mut m = Map::new();
    m.insert("title".into(), json!(case.title));
    m.insert("mode".into(), json!(rec.mode.name()));
    m.insert("units".into(), Value::Object(units));
    m.insert(
        "vehicles".into(),
        json!([vehicle(case, rec, 0, out), vehicle(case, rec, 1, out)]),
    );
    let of = |f: &Field<CaseGet>| f.value(rec);
    flat(CASE, of, out, &mut m);
    m.insert("restitution".into(), nested(CASE, of, out, "restitution"));
    m.insert(
        "separation_speed_at_centroid".into(),
        nested(CASE, of, out, "separation_speed_at_centroid"),
    );
    m.insert("pairs".into(), json!(pairs));
    m.insert("warnings".into(), json!(rec.warnings));
    m.insert("momentum_rejected".into(), json!(rec.site.momentum_rejected));
    let crash3 = rec.mode == Mode::Crash3;
    m.insert(
        "options".into(),
        json!({
            "rebound_factor": case.options.rebound_factor,
            "oblique": if crash3 { json!("factor") } else { json!(case.options.oblique) },
            "lever_arm": case.options.lever_arm,
            "vehicle_friction": case.options.vehicle_friction,
            "rho_cap": if crash3 { crash_core::spin::CRASH3_RHO_LOCK } else { case.options.rho_cap },
            "restitution": num(case.options.restitution),
        }),
    );
    Value::Object(m)
}

/// [`result`] for a case read with its surveyed scenes, with the pair
/// "spin analysis vs simulation" (issue 18) under `simulation_pairs` and
/// the vehicles with a surveyed rest but no judged row under
/// `simulation_not_judged`: new keys beside the contract's (whose `pairs`
/// are site against damage); both empty when no vehicle has a surveyed rest.
/// The recorders' triples (issue 12) under `recorder_checks` and the
/// momentum surplus of a recorded impact speed under `recorder_surplus`:
/// both empty when no vehicle has a recorder.
pub fn result_surveyed(case: &Case, rec: &Reconstruction, surveyed: &crate::svg::Surveyed) -> Value {
    let mut m = result(case, rec);
    let check = if surveyed.iter().any(Option::is_some) {
        crash_core::simulate::case::simulation_pairs(case, rec, surveyed)
    } else {
        Default::default()
    };
    let (rows, not_judged) = crash_outputs::simulation::rows(Out(case.units), &check);
    m["simulation_pairs"] = serde_json::to_value(rows).unwrap_or(Value::Null);
    m["simulation_not_judged"] = serde_json::to_value(not_judged).unwrap_or(Value::Null);
    // The event data recorders' triples (issue 12): empty without a recorder.
    let (rows, surplus) = crash_outputs::recorder::rows(Out(case.units), &crash_core::edr::checks(case, rec));
    m["recorder_checks"] = serde_json::to_value(rows).unwrap_or(Value::Null);
    m["recorder_surplus"] = serde_json::to_value(surplus).unwrap_or(Value::Null);
    m
}
