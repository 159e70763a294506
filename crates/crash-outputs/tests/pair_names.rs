//! The `pairs_disagree` warning is written inside crash-core; the
//! catalogue's `pair_quantity` is the public label (it calls the core's
//! `row_name`). They must say the same for every row of the paired outputs.

use crash_core::agreement::{warning, AgreementOptions, Verdict, PAIR_ROWS};
use crash_core::units::UnitSystem;
use crash_outputs::pair_quantity;

/// The name the core's warning gives a single disagreeing row.
fn core_name(v: Verdict) -> String {
    let w = warning(UnitSystem::Us, &AgreementOptions::default(), &[Some(v)]).expect("a disagreeing pair warns");
    let (_, list) = w
        .message
        .split_once("model error: ")
        .unwrap_or_else(|| panic!("unexpected message: {}", w.message));
    let (name, _) = list.split_once(": ").expect("name: values");
    name.to_string()
}

#[test]
fn the_core_warning_names_every_pair_as_the_catalogue_does() {
    for (kind, vehicle) in PAIR_ROWS {
        let v = Verdict {
            kind,
            vehicle,
            site: 1.0,
            damage: 3.0,
            difference: 2.0,
            model_sigma: 0.5,
            input_sigma: None,
            sigma: 0.5,
            limit: 1.0,
            disagrees: true,
        };
        assert_eq!(core_name(v), pair_quantity(kind, vehicle), "{kind:?} {vehicle:?}");
    }
}
