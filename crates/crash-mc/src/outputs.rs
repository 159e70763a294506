//! The outputs an analysis tracks: every quantity of
//! [`crash_outputs::quantities::VEHICLE`] for each vehicle, then every
//! quantity of [`crash_outputs::quantities::CASE`], with the names, labels,
//! equations and units those lists give, read through their getter fn
//! pointers. Values go to case units as [`crash_outputs::Out`]
//! converts them: v / factor(dimension, vehicle length).

use crash_core::reconstruct::Reconstruction;
use crash_core::units::{Dimension, LengthKind, UnitSystem};
use crash_outputs::quantities::{CaseGet, VehicleGet, CASE, VEHICLE};

/// How to read an output from a result (SI).
#[derive(Clone, Copy)]
enum Source {
    Vehicle(usize, VehicleGet),
    Case(CaseGet),
}

/// One tracked output.
#[derive(Clone)]
pub struct Output {
    /// A path naming it, 1-based like the case's field paths:
    /// `vehicle[1].impact_speed`, `vehicle[2].spin.post_spin_speed`,
    /// `restitution.site`, `closing_speed`.
    pub name: String,
    /// 0 or 1 for a vehicle's quantity.
    pub vehicle: Option<usize>,
    /// The JSON object it sits in, as in `crash run --json` (`spin`).
    pub group: Option<&'static str>,
    /// The key in the JSON result of `crash run --json`.
    pub key: &'static str,
    /// The report's label, with the paper's symbol.
    pub label: &'static str,
    pub equation: &'static str,
    pub dimension: Dimension,
    /// SI value of one case unit.
    pub factor: f64,
    /// The case unit ("mph", "deg", "" for a pure number).
    pub unit: &'static str,
    source: Source,
}

impl std::fmt::Debug for Output {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Output")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl Output {
    /// The value in SI, `None` where the result has none.
    #[inline]
    pub fn get(&self, rec: &Reconstruction) -> Option<f64> {
        match self.source {
            Source::Vehicle(i, get) => get(rec, i),
            Source::Case(get) => get(rec),
        }
    }

    /// The report's label with the vehicle: "U_o, impact speed (vehicle 1)".
    pub fn title(&self) -> String {
        match self.vehicle {
            Some(i) => format!("{} (vehicle {})", self.label.trim(), i + 1),
            None => self.label.trim().to_string(),
        }
    }
}

fn name(vehicle: Option<usize>, group: Option<&str>, key: &str) -> String {
    let mut s = String::new();
    if let Some(i) = vehicle {
        s.push_str(&format!("vehicle[{}].", i + 1));
    }
    if let Some(g) = group {
        s.push_str(g);
        s.push('.');
    }
    s.push_str(key);
    s
}

/// Every output, in the report's order: vehicle 1's quantities, vehicle
/// 2's, then the whole case's; values converted to `units` by
/// [`crash_outputs::Out`].
pub fn outputs(units: UnitSystem) -> Vec<Output> {
    let factor = |dim| units.factor(dim, LengthKind::Vehicle);
    let symbol = |dim| units.symbol(dim, LengthKind::Vehicle);
    let mut list = Vec::with_capacity(2 * VEHICLE.len() + CASE.len());
    for i in 0..2 {
        for f in VEHICLE {
            list.push(Output {
                name: name(Some(i), f.group, f.key),
                vehicle: Some(i),
                group: f.group,
                key: f.key,
                label: f.label,
                equation: f.eq,
                dimension: f.dim,
                factor: factor(f.dim),
                unit: symbol(f.dim),
                source: Source::Vehicle(i, f.get),
            });
        }
    }
    for f in CASE {
        list.push(Output {
            name: name(None, f.group, f.key),
            vehicle: None,
            group: f.group,
            key: f.key,
            label: f.label,
            equation: f.eq,
            dimension: f.dim,
            factor: factor(f.dim),
            unit: symbol(f.dim),
            source: Source::Case(f.get),
        });
    }
    list
}

/// Which outputs a Monte Carlo run tracks.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Selection {
    /// [`DEFAULT_KEYS`] for each vehicle and [`DEFAULT_CASE_NAMES`]: the
    /// paired outputs, impact speeds, ΔV, PDOF, energies, restitution.
    #[default]
    Default,
    /// Every output of [`outputs`].
    All,
    /// These names (`vehicle[1].impact_speed`, `restitution.site`), in
    /// the order of [`outputs`].
    Named(Vec<String>),
}

/// The per-vehicle keys tracked by default (both vehicles).
pub const DEFAULT_KEYS: [&str; 15] = [
    "separation_speed",
    "separation_yaw_rate",
    "impact_speed",
    "delta_v",
    "pdof",
    "force_angle_from_normal",
    "peak_force",
    "crush_energy",
    "energy_equivalent_speed",
    "crush_force",
    "delta_v_damage",
    "pdof_damage",
    "force_angle_estimated",
    "yaw_rate_damage",
    "impact_speed_damage",
];

/// The whole-case outputs tracked by default.
pub const DEFAULT_CASE_NAMES: [&str; 7] = [
    "closing_speed",
    "closing_speed_damage",
    "separation_speed_at_centroid.site",
    "separation_speed_at_centroid.damage",
    "restitution.site",
    "restitution.damage",
    "equivalent_energy",
];

/// The outputs of `selection`, in the order of [`outputs`]; an unknown
/// name is refused with the closest known one.
pub fn select(units: UnitSystem, selection: &Selection) -> Result<Vec<Output>, crate::Error> {
    let all = outputs(units);
    match selection {
        Selection::All => Ok(all),
        Selection::Default => Ok(all
            .into_iter()
            .filter(|o| match o.vehicle {
                Some(_) if o.group.is_none() => DEFAULT_KEYS.contains(&o.key),
                Some(_) => false,
                None => DEFAULT_CASE_NAMES.contains(&o.name.as_str()),
            })
            .collect()),
        Selection::Named(names) => {
            if let Some(unknown) = names.iter().find(|n| !all.iter().any(|o| &o.name == *n)) {
                let closest = all
                    .iter()
                    .map(|o| (strsim::levenshtein(unknown, &o.name), o.name.as_str()))
                    .min()
                    .map(|(_, n)| n.to_string());
                return Err(crate::Error::UnknownOutput {
                    name: unknown.clone(),
                    closest,
                });
            }
            Ok(all.into_iter().filter(|o| names.contains(&o.name)).collect())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_selection_is_every_listed_name() {
        let list = select(UnitSystem::Us, &Selection::Default).unwrap();
        assert_eq!(list.len(), 2 * DEFAULT_KEYS.len() + DEFAULT_CASE_NAMES.len());
        assert!(list.iter().any(|o| o.name == "vehicle[2].impact_speed_damage"));
        assert!(!list.iter().any(|o| o.name == "vehicle[1].spin.rho_star"));
    }

    #[test]
    fn unknown_names_are_refused_with_the_closest() {
        let e = select(UnitSystem::Us, &Selection::Named(vec!["vehicle[1].impact_sped".into()])).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("vehicle[1].impact_sped") && text.contains("vehicle[1].impact_speed"),
            "{text}"
        );
        let two = select(
            UnitSystem::Us,
            &Selection::Named(vec!["restitution.site".into(), "vehicle[1].delta_v".into()]),
        )
        .unwrap();
        // The catalogue's order, not the request's.
        assert_eq!(two[0].name, "vehicle[1].delta_v");
    }

    #[test]
    fn names_are_unique() {
        let list = outputs(UnitSystem::Us);
        let mut names: Vec<&str> = list.iter().map(|o| o.name.as_str()).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n);
        assert!(names.contains(&"vehicle[2].spin.post_spin_speed"));
        assert!(names.contains(&"restitution.site"));
    }
}
