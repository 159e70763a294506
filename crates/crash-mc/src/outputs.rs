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

#[cfg(test)]
mod tests {
    use super::*;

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
