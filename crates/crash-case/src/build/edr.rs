//! `[vehicle.edr]`: what the vehicle's event data recorder reported (issue
//! 12). The rules are the shared ones (`source::recorder`); here the
//! table, its true/false keys and the recorder's default uncertainties
//! (49 CFR § 563.8's accuracy, unless the case states one).

use crash_core::edr::{Recorder, DELTA_V, SPEED_INDICATED};
use crash_core::units::Dimension;

use crate::fields::{Checked, Ctx, TreeFields};
use crate::source;
use crate::tree::Node;

/// Keys of a `[vehicle.edr]` table.
pub(crate) const EDR_KEYS: &[&str] = &[
    "speed",
    "time_before_impact",
    "deceleration",
    "impact_speed",
    "delta_v_longitudinal",
    "delta_v_lateral",
    "records_lateral",
    "window",
    "complete",
];

/// The recorder of the vehicle at `path` (`vehicle[1].edr`), with the
/// default uncertainty of each value the case gave none.
pub(crate) fn recorder(ctx: &mut Ctx, path: &str, node: &Node) -> Checked<Recorder> {
    let s = ctx.section(path, node, EDR_KEYS, &[])?;
    let lateral = ctx.opt_bool(&s, "records_lateral").map(|b| b.unwrap_or(true));
    let complete = ctx.opt_bool(&s, "complete").map(|b| b.unwrap_or(true));
    let (lateral, complete) = (lateral?, complete?);
    let r = source::recorder(&mut TreeFields { ctx, section: &s }, lateral, complete)?;
    let speed_key = if r.at_impact { "impact_speed" } else { "speed" };
    if let Some(v) = r.speed {
        let sd = SPEED_INDICATED.standard_uncertainty(v);
        crate::uncertainty::by_default(ctx, s.path_of(speed_key), v, sd, Dimension::Speed);
    }
    for (key, value) in [
        ("delta_v_longitudinal", r.delta_v_longitudinal),
        ("delta_v_lateral", r.delta_v_lateral),
    ] {
        if let Some(x) = value {
            let sd = DELTA_V.standard_uncertainty(x);
            crate::uncertainty::by_default(ctx, s.path_of(key), x, sd, Dimension::Speed);
        }
    }
    Ok(r)
}
