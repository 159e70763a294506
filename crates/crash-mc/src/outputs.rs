//! The outputs an analysis tracks: every quantity of
//! [`crash_outputs::quantities::VEHICLE`] for each vehicle, then every
//! quantity of [`crash_outputs::quantities::CASE`], with the names, labels,
//! equations and units those lists give, read through their getter fn
//! pointers. Values go to case units as [`crash_outputs::Out`]
//! converts them: v / factor(dimension, vehicle length).
//!
//! The getters are the definition of every output. For reading many
//! results (the Monte Carlo's gathering) each output also carries the
//! plain field of [`Reconstruction`] its getter returns, when probing the
//! getter shows there is one (`Field`). The default selection is then read
//! in straight-line code (`read_default`, used only when the selection's
//! probed fields are its fields in order: [`reads_default`]); any other
//! selection from one copy of the result's fields ([`Fields`],
//! [`Output::read_from`]). An output whose getter computes anything (the
//! PDOF clock, a spin value, a centroid coordinate) keeps its getter.

use crash_core::reconstruct::fast::Quad;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::{Dimension, LengthKind, UnitSystem};
use crash_outputs::quantities::{CaseGet, VehicleGet, CASE, VEHICLE};
use wide::f64x4 as F;

/// How to read an output from a result (SI).
#[derive(Clone, Copy)]
enum Source {
    Vehicle(usize, VehicleGet),
    Case(CaseGet),
}

/// Every plain `Option<f64>` field of a [`Reconstruction`], by name: a
/// fast path's direct read of it (`read`) and its slot (`slot`, for
/// probing). `$name (path)` reads `rec.path`.
macro_rules! fields {
    // The list written as `[root] { name_0 name_1: field, … }` for the
    // fields every vehicle has (`$name_i (root[i].field)`, vehicle 0's
    // first, then vehicle 1's, in order) and `$name (path),` for the others;
    // gathered into the plain list, in order, for the `@plain` arm.
    (@gather [$($done:tt)*]) => {
        fields!(@plain $($done)*);
    };
    (@gather [$($done:tt)*] [$a:ident] { $($n0:ident $n1:ident: $f:ident),* $(,)? } $($rest:tt)*) => {
        fields!(@gather [$($done)* $($n0 ($a[0].$f),)* $($n1 ($a[1].$f),)*] $($rest)*);
    };
    (@gather [$($done:tt)*] [$a:ident . $b:ident] { $($n0:ident $n1:ident: $f:ident),* $(,)? } $($rest:tt)*) => {
        fields!(@gather [$($done)* $($n0 ($a.$b[0].$f),)* $($n1 ($a.$b[1].$f),)*] $($rest)*);
    };
    (@gather [$($done:tt)*] $name:ident ($($path:tt)+), $($rest:tt)*) => {
        fields!(@gather [$($done)* $name ($($path)+),] $($rest)*);
    };
    (@plain $($name:ident ($($path:tt)+)),* $(,)?) => {
        /// A field an output's getter returns as it is, found by probing
        /// (`Field::of`); `Getter` where there is none.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[allow(non_camel_case_types)]
        enum Field {
            Getter,
            $($name,)*
        }

        impl Field {
            /// Every field but `Getter`, in declaration order.
            const ALL: &'static [Field] = &[$(Field::$name,)*];

            /// The field's value; `None` for `Getter` (never read).
            #[inline(always)]
            fn read(self, rec: &Reconstruction) -> Option<f64> {
                match self {
                    Field::Getter => None,
                    $(Field::$name => rec.$($path)+,)*
                }
            }

            /// Every field's value, in the order of `ALL`.
            #[inline(always)]
            fn read_all(rec: &Reconstruction) -> [Option<f64>; FIELDS] {
                [$(rec.$($path)+,)*]
            }

            /// The field's slot, for probing (`None` for `Getter`).
            fn slot(self, rec: &mut Reconstruction) -> Option<&mut Option<f64>> {
                match self {
                    Field::Getter => None,
                    $(Field::$name => Some(&mut rec.$($path)+),)*
                }
            }
        }
    };
    ($($list:tt)*) => {
        fields!(@gather [] $($list)*);
    };
}

fields! {
    [separation] {
        separation_0_speed separation_1_speed: speed,
        separation_0_yaw_rate separation_1_yaw_rate: yaw_rate,
        separation_0_course separation_1_course: course,
    }
    [site.vehicles] {
        site_0_impact_speed site_1_impact_speed: impact_speed,
        site_0_delta_v site_1_delta_v: delta_v,
        site_0_delta_v_direction site_1_delta_v_direction: delta_v_direction,
        site_0_pdof site_1_pdof: pdof,
        site_0_force_angle_from_normal site_1_force_angle_from_normal: force_angle_from_normal,
        site_0_lever_arm site_1_lever_arm: lever_arm,
        site_0_peak_force site_1_peak_force: peak_force,
    }
    site_closing_speed(site.closing_speed),
    site_closing_direction(site.closing_direction),
    site_restitution(site.restitution),
    site_separation_speed_at_centroid(site.separation_speed_at_centroid),
    site_common_velocity_check(site.common_velocity_check),
    [damage.vehicles] {
        damage_0_pdof damage_1_pdof: pdof,
        damage_0_delta_v_direction damage_1_delta_v_direction: delta_v_direction,
        damage_0_force_angle_estimated damage_1_force_angle_estimated: force_angle_estimated,
        damage_0_crush_angle damage_1_crush_angle: crush_angle,
        damage_0_crush_energy damage_1_crush_energy: crush_energy,
        damage_0_oblique_factor damage_1_oblique_factor: oblique_factor,
        damage_0_energy_equivalent_speed damage_1_energy_equivalent_speed: energy_equivalent_speed,
        damage_0_mean_crush damage_1_mean_crush: mean_crush,
        damage_0_lever_arm damage_1_lever_arm: lever_arm,
        damage_0_effective_mass_factor damage_1_effective_mass_factor: effective_mass_factor,
        damage_0_delta_v damage_1_delta_v: delta_v,
        damage_0_yaw_rate damage_1_yaw_rate: yaw_rate,
        damage_0_impact_speed damage_1_impact_speed: impact_speed,
        damage_0_crosswise_residual damage_1_crosswise_residual: crosswise_residual,
        damage_0_crush_force damage_1_crush_force: crush_force,
    }
    damage_closing_speed(damage.closing_speed),
    damage_closing_direction(damage.closing_direction),
    damage_equivalent_energy(damage.equivalent_energy),
    damage_scraping_factor(damage.scraping_factor),
    damage_rebound_factor(damage.rebound_factor),
    damage_restitution(damage.restitution),
    damage_separation_speed_at_centroid(damage.separation_speed_at_centroid),
    damage_closing_speed_at_centroid(damage.closing_speed_at_centroid),
    separation_speed_from_momentum_0(separation_speed_from_momentum[0]),
    separation_speed_from_momentum_1(separation_speed_from_momentum[1]),
}

/// The default selection's outputs as the fields their getters return, in
/// the selection's order: `DEFAULT_FIELDS`, and `read_default`, which
/// reads them in straight-line code (no dispatch a value). Used only for
/// outputs whose probed fields are exactly these ([`reads_default`]); a
/// getter changed to return something else makes the Monte Carlo read
/// through [`Output::read`] instead (and a test fail).
macro_rules! straight {
    ($($name:ident),* $(,)?) => {
        const DEFAULT_FIELDS: &[Field] = &[$(Field::$name,)*];

        /// `put(k, value)` for the k-th default output, k = 0, 1, …, in order.
        #[inline(always)]
        pub(crate) fn read_default(rec: &Reconstruction, mut put: impl FnMut(usize, Option<f64>)) {
            let mut k = 0;
            $(
                put(k, Field::$name.read(rec));
                k += 1;
            )*
            let _ = k;
        }
    };
}

straight! {
    separation_0_speed, separation_0_yaw_rate, site_0_impact_speed, site_0_delta_v,
    site_0_force_angle_from_normal, site_0_peak_force, damage_0_crush_energy,
    damage_0_energy_equivalent_speed, damage_0_crush_force, damage_0_delta_v, damage_0_yaw_rate,
    damage_0_impact_speed, site_0_pdof, damage_0_pdof, damage_0_force_angle_estimated,
    separation_1_speed, separation_1_yaw_rate, site_1_impact_speed, site_1_delta_v,
    site_1_force_angle_from_normal, site_1_peak_force, damage_1_crush_energy,
    damage_1_energy_equivalent_speed, damage_1_crush_force, damage_1_delta_v, damage_1_yaw_rate,
    damage_1_impact_speed, site_1_pdof, damage_1_pdof, damage_1_force_angle_estimated,
    site_closing_speed, site_separation_speed_at_centroid, site_restitution, damage_restitution,
    damage_equivalent_energy, damage_separation_speed_at_centroid, damage_closing_speed,
}

/// The default outputs of four samples in lanes (the kernel's [`Quad`],
/// after the model error's move), in `read_default`'s order: `put(k, x)`
/// with output k of each lane, lane l being what `read_default` gives as
/// its k-th value for the result lane l stands for (tested:
/// `default_x4_reads_what_read_default_reads`). `false`, nothing put,
/// where a damage has no estimated PDOF (its force angle then has no
/// value: the samples go one by one).
#[inline(always)]
pub(crate) fn read_default_x4(q: &Quad, mut put: impl FnMut(usize, F)) -> bool {
    if q.damage.iter().any(|w| w.force_angle_estimated.is_none()) {
        return false;
    }
    let (s, t) = (&q.site, &q.totals);
    let mut k = 0;
    for i in 0..2 {
        let w = &q.damage[i];
        for x in [
            q.separation_speed[i],
            q.separation_yaw_rate[i],
            s.u_o[i],
            s.dv[i],
            s.force_angle[i],
            s.peak_force[i],
            w.energy,
            w.ees,
            w.force,
            w.delta_v,
            w.yaw_rate,
            w.impact_speed,
            s.pdof[i],
            w.pdof,
            w.force_angle_estimated.unwrap_or(F::splat(0.0)),
        ] {
            put(k, x);
            k += 1;
        }
    }
    for x in [
        s.closing,
        s.separation_at_centroid,
        s.restitution,
        t.eps,
        t.e_star,
        t.separation_at_centroid,
        t.closing,
    ] {
        put(k, x);
        k += 1;
    }
    debug_assert_eq!(k, DEFAULT_LEN);
    true
}

/// Outputs `read_default` reads: as many as the default selection.
pub(crate) const DEFAULT_LEN: usize = DEFAULT_FIELDS.len();

/// Whether `outputs` read, in order, the fields `read_default` reads (the
/// default selection does): then `read_default`'s k-th value is
/// `outputs[k].get(rec)`, bit for bit.
pub fn reads_default(outputs: &[Output]) -> bool {
    outputs.len() == DEFAULT_LEN && outputs.iter().zip(DEFAULT_FIELDS).all(|(o, f)| o.field == *f)
}

/// Number of plain fields (`Field::ALL`).
const FIELDS: usize = Field::ALL.len();

/// Every plain field of one result, read once for the outputs that read
/// them ([`Output::read_from`]): one copy of the fields instead of a call
/// or a dispatch an output.
pub struct Fields([Option<f64>; FIELDS]);

impl Fields {
    /// The fields of `rec`.
    #[inline(always)]
    pub fn of(rec: &Reconstruction) -> Fields {
        Fields(Field::read_all(rec))
    }
}

/// Results probed to find each getter's field: [`PROBES`] of them.
const PROBES: usize = 64;

/// Whether field `d` of probe `p` has a value: every field in probe 0,
/// none in probe 1, a fixed pseudo-random half in the others.
fn probe_has(p: usize, d: usize) -> bool {
    match p {
        0 => true,
        1 => false,
        _ => {
            // SplitMix64's finaliser of (p, d).
            let mut z = ((p as u64) << 32 | d as u64).wrapping_add(0x9e37_79b9_7f4a_7c15);
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) & 1 == 1
        }
    }
}

/// The probes: field d of probe p, where it has a value, holds
/// p · 1024 + d + 0.5 (a value naming both); everything else is blank.
fn probes() -> Vec<Reconstruction> {
    (0..PROBES)
        .map(|p| {
            let mut rec = Reconstruction::blank(crash_core::case::Mode::Revised);
            for (d, field) in Field::ALL.iter().enumerate() {
                if let Some(slot) = field.slot(&mut rec) {
                    *slot = probe_has(p, d).then_some((p * 1024 + d) as f64 + 0.5);
                }
            }
            rec
        })
        .collect()
}

impl Field {
    /// The field `get` returns as it is on every probe (the same bits, or
    /// none where the field has none), else `Getter`.
    fn of(get: impl Fn(&Reconstruction) -> Option<f64>, probes: &[Reconstruction]) -> Field {
        // Probe 0 has every field: a getter's value there names its field.
        let Some(x) = get(&probes[0]) else {
            return Field::Getter;
        };
        let d = x.floor().max(0.0) as usize;
        let Some(&field) = Field::ALL.get(d).filter(|_| x.to_bits() == (d as f64 + 0.5).to_bits()) else {
            return Field::Getter;
        };
        let same = |a: Option<f64>, b: Option<f64>| a.map(f64::to_bits) == b.map(f64::to_bits);
        if probes.iter().all(|rec| same(get(rec), field.read(rec))) {
            field
        } else {
            Field::Getter
        }
    }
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
    /// The field the getter returns as it is, or `Field::Getter`.
    field: Field,
    /// Its position in [`Fields`] (`usize::MAX` for `Field::Getter`).
    index: usize,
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

    /// [`Output::get`]'s value, bit for bit, from `fields`, the fields of
    /// `rec`, when the getter returns one of them as it is (found by
    /// probing the getter when the output was made); else by the getter.
    #[inline(always)]
    pub fn read_from(&self, fields: &Fields, rec: &Reconstruction) -> Option<f64> {
        match fields.0.get(self.index) {
            Some(x) => *x,
            None => self.get(rec),
        }
    }

    /// Whether [`Output::read`] reads a field directly (else it calls the getter).
    pub fn is_direct(&self) -> bool {
        self.field != Field::Getter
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

/// The output of quantity `f` (of vehicle `vehicle`, or the case's),
/// read through `source`, its probed `field`; its position in [`Fields`]
/// is set by [`outputs`].
fn output<G>(
    f: &crash_outputs::quantities::Field<G>,
    vehicle: Option<usize>,
    units: UnitSystem,
    source: Source,
    field: Field,
) -> Output {
    Output {
        name: name(vehicle, f.group, f.key),
        vehicle,
        group: f.group,
        key: f.key,
        label: f.label,
        equation: f.eq,
        dimension: f.dim,
        factor: units.factor(f.dim, LengthKind::Vehicle),
        unit: units.symbol(f.dim, LengthKind::Vehicle),
        source,
        field,
        index: usize::MAX,
    }
}

/// Every output, in the report's order: vehicle 1's quantities, vehicle
/// 2's, then the whole case's; values converted to `units` by
/// [`crash_outputs::Out`].
pub fn outputs(units: UnitSystem) -> Vec<Output> {
    let probes = probes();
    let mut list = Vec::with_capacity(2 * VEHICLE.len() + CASE.len());
    for i in 0..2 {
        for f in VEHICLE {
            let get = f.get;
            let field = Field::of(|r| get(r, i), &probes);
            list.push(output(f, Some(i), units, Source::Vehicle(i, get), field));
        }
    }
    for f in CASE {
        list.push(output(f, None, units, Source::Case(f.get), Field::of(f.get, &probes)));
    }
    for out in &mut list {
        out.index = Field::ALL.iter().position(|f| *f == out.field).unwrap_or(usize::MAX);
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

    /// A result with every plain field, the run-outs and the centroids
    /// given a value or none at random (finite values, NaN, ±∞, ±0).
    fn random_result(rng: &mut rand_xoshiro::Xoshiro256PlusPlus) -> Reconstruction {
        use rand_core::Rng;
        let value = |rng: &mut rand_xoshiro::Xoshiro256PlusPlus| -> Option<f64> {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            match rng.next_u64() % 16 {
                0..=3 => None,
                4 => Some([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 0.0][(rng.next_u64() % 5) as usize]),
                _ => Some((u - 0.5) * 200.0),
            }
        };
        let mut rec = Reconstruction::blank(crash_core::case::Mode::Revised);
        for field in Field::ALL {
            *field.slot(&mut rec).expect("a field") = value(rng);
        }
        for i in 0..2 {
            rec.separation[i].runout = value(rng).map(|x| crash_core::spin::Runout {
                method: [
                    crash_core::spin::RunoutMethod::Slide,
                    crash_core::spin::RunoutMethod::Spin,
                    crash_core::spin::RunoutMethod::Skid,
                ][(rng.next_u64() % 3) as usize],
                separation_speed: x,
                yaw_rate: x * 0.5,
                spin_time: x + 1.0,
                post_spin_speed: x * 2.0,
                post_spin_time: x - 1.0,
                rho_star: value(rng).unwrap_or(f64::INFINITY),
                endwise_time: x,
                iterations: 3,
                converged: true,
            });
            rec.damage.vehicles[i].crush_centroid = value(rng).zip(value(rng));
        }
        rec
    }

    #[test]
    fn the_direct_reads_equal_the_getters_on_random_results() {
        use rand_core::SeedableRng;
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(17);
        for units in [UnitSystem::Us, UnitSystem::Metric] {
            let list = outputs(units);
            for _ in 0..20_000 {
                let rec = random_result(&mut rng);
                let fields = Fields::of(&rec);
                for out in &list {
                    if out.is_direct() {
                        assert_eq!(
                            out.field.read(&rec).map(f64::to_bits),
                            out.get(&rec).map(f64::to_bits),
                            "{}",
                            out.name
                        );
                    }
                    assert_eq!(
                        out.read_from(&fields, &rec).map(f64::to_bits),
                        out.get(&rec).map(f64::to_bits),
                        "{}",
                        out.name
                    );
                }
            }
        }
    }

    #[test]
    fn plain_fields_are_read_directly_and_computed_ones_through_their_getters() {
        let list = outputs(UnitSystem::Us);
        // Every default output is a plain field: the Monte Carlo reads it
        // without a call.
        for out in select(UnitSystem::Us, &Selection::Default).unwrap() {
            assert!(out.is_direct(), "{}", out.name);
        }
        for out in &list {
            let computed = out.group.is_some_and(|g| g == "spin" || g == "crush_centroid") || out.key == "pdof_clock";
            assert_eq!(out.is_direct(), !computed, "{}", out.name);
        }
        // Each direct output reads a field of its own.
        let fields: Vec<Field> = list.iter().map(|o| o.field).filter(|f| *f != Field::Getter).collect();
        for f in &fields {
            assert_eq!(fields.iter().filter(|g| *g == f).count(), 1, "{f:?}");
        }
    }

    #[test]
    fn the_default_selection_is_read_in_straight_line_code_with_its_getters_values() {
        use rand_core::SeedableRng;
        let list = select(UnitSystem::Us, &Selection::Default).unwrap();
        assert!(reads_default(&list));
        assert!(!reads_default(&outputs(UnitSystem::Us)));
        assert!(!reads_default(&list[1..]));
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        for _ in 0..20_000 {
            let rec = random_result(&mut rng);
            let mut seen = 0;
            read_default(&rec, |k, x| {
                assert_eq!(k, seen);
                assert_eq!(
                    x.map(f64::to_bits),
                    list[k].get(&rec).map(f64::to_bits),
                    "{}",
                    list[k].name
                );
                seen += 1;
            });
            assert_eq!(seen, list.len());
        }
    }

    #[test]
    fn a_block_gathered_in_straight_line_code_gives_the_statistics_of_the_getters() {
        // The run's path (Block::for_outputs, gather, mark_missing,
        // push_block) against Stats::push, which reads the getters.
        use crate::stats::{Block, Pilot, Stats, BLOCK};
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(23);
        let list = select(UnitSystem::Us, &Selection::Default).unwrap();
        let mut pilot = Pilot::new(list.len());
        for _ in 0..200 {
            pilot.push(&list, &random_result(&mut rng));
        }
        let layout = pilot.layout();
        let mut block = Block::for_outputs(&list);
        let (mut fast, mut plain) = (Stats::new(list.len()), Stats::new(list.len()));
        for _ in 0..5 * BLOCK + 17 {
            let mut rec = random_result(&mut rng);
            if rng.next_u64() % 4 == 0 {
                rec.warnings.push(crash_core::warning::Warning {
                    code: crash_core::warning::Code::AxialImpact,
                    message: String::new(),
                });
            }
            let all = list.iter().all(|o| o.get(&rec).is_some());
            assert_eq!(block.gather(&list, &rec), all);
            if !all {
                fast.mark_missing(&mut block, &list, &rec);
            }
            block.advance();
            if block.is_full() {
                fast.push_block(&layout, &mut block);
            }
            plain.push(&layout, &list, &rec);
        }
        fast.push_block(&layout, &mut block);
        assert_eq!(format!("{fast:?}"), format!("{plain:?}"));
        assert_eq!(fast, plain);
    }

    #[test]
    fn a_getter_that_computes_is_not_taken_for_a_field() {
        let probes = probes();
        // Two fields, a transformed one, a constant, a field of another vehicle.
        let or: CaseGet = |r| r.site.vehicles[0].pdof.or(r.damage.vehicles[0].pdof);
        let scaled: CaseGet = |r| r.site.closing_speed.map(|x| x * 1.0000001);
        let constant: CaseGet = |_| Some(0.5);
        let plain: CaseGet = |r| r.damage.vehicles[1].crush_force;
        assert_eq!(Field::of(or, &probes), Field::Getter);
        assert_eq!(Field::of(scaled, &probes), Field::Getter);
        assert_eq!(Field::of(constant, &probes), Field::Getter);
        assert_eq!(Field::of(plain, &probes), Field::damage_1_crush_force);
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
