//! No input makes `parse_case` panic, and a case it accepts holds only
//! finite numbers.

use crash_case::{parse_case, CaseError, Format, TEMPLATE};
use crash_core::case::Case;
use proptest::prelude::*;

/// Every number of a validated case, for the finiteness check.
fn numbers(case: &Case) -> Vec<f64> {
    let o = &case.options;
    let mut out = vec![
        o.rebound_limit,
        o.common_velocity_limit,
        o.vehicle_friction,
        o.rho_cap,
        o.oblique_factor_cap,
        o.pdof_tolerance,
        o.colinearity_tolerance,
    ];
    out.extend(o.restitution);
    for v in &case.vehicles {
        out.extend([
            v.body.mass,
            v.body.front_axle,
            v.body.rear_axle,
            v.body.yaw_radius,
            v.body.length,
            v.body.width,
            v.body.front_overhang,
            v.approach_course,
            v.approach_sideslip,
            v.approach_yaw_rate,
        ]);
        out.extend(v.separation_course);
        out.extend(v.separation_speed);
        out.extend(v.separation_yaw_rate);
        if let Some(t) = &v.trajectory {
            out.extend([t.spin_angle, t.spin_distance, t.final_distance, t.friction, t.braking]);
        }
        if let Some(d) = &v.damage {
            out.extend([
                d.width(),
                d.offset,
                d.scrape,
                d.stiffness.A,
                d.stiffness.B,
                d.stiffness.G,
            ]);
            out.extend(d.pdof);
            out.extend(d.crush());
            out.extend(d.segment_widths());
        }
    }
    out
}

/// Parse in both formats; check what comes back.
fn check(text: &str) {
    for format in [Format::Toml, Format::Json] {
        match parse_case(text, format) {
            Ok(case) => {
                assert!(
                    numbers(&case).iter().all(|x| x.is_finite()),
                    "non-finite value accepted:\n{text}"
                );
                assert_eq!(case.vehicles.len(), 2);
            }
            Err(CaseError::Invalid(errors)) => {
                assert!(!errors.is_empty());
                assert!(errors.iter().all(|e| !e.path.is_empty() && !e.rule.is_empty()));
            }
            Err(CaseError::Syntax { message, .. }) => assert!(!message.is_empty()),
            Err(CaseError::Io { .. }) => panic!("no I/O in parse_case"),
        }
    }
}

/// Values a user might write, good and bad.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|i| i.to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}").replace("NaN", "nan")),
        (-1e3f64..1e3).prop_map(|x| x.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("[1]".to_string()),
        Just("{}".to_string()),
        Just("1979-05-27".to_string()),
        (
            (-1e3f64..1e3),
            prop::sample::select(vec![
                "mph",
                "km/h",
                "kg",
                "lb",
                "in",
                "ft",
                "m",
                "deg",
                "rad",
                "rpm",
                "lb/in",
                "lb/in^2",
                "N",
                "kN/m",
                "mph/in",
                "1/s",
                "lb·ft·s^2",
                "kg m²",
                "%",
                "o'clock",
                "furlongs",
                "",
                "KN",
                "ft-lb",
            ])
        )
            .prop_map(|(x, u)| format!("\"{x} {u}\"")),
        "\"[ -~]{0,12}\"",
        prop::collection::vec(-50i32..50, 0..8).prop_map(|v| format!("{v:?}")),
        "\\{ [A-Za-z_]{1,10} = [0-9.e-]{1,6} \\}",
    ]
}

/// A key: known ones (every key of a case file) and near misses.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(crash_case::keys()).prop_map(str::to_string),
        "[a-zA-Z_]{1,12}",
    ]
}

/// TOML-ish text: sections of `key = value` lines.
fn tomlish() -> impl Strategy<Value = String> {
    let header = prop::sample::select(vec![
        "[[vehicle]]",
        "[vehicle.trajectory]",
        "[vehicle.damage]",
        "[vehicle.damage.stiffness]",
        "[options]",
        "[[vehicle.damage]]",
        "[vehicle]",
        "",
    ]);
    let line = (key(), value()).prop_map(|(k, v)| format!("{k} = {v}"));
    prop::collection::vec((header, prop::collection::vec(line, 0..6)), 0..8).prop_map(|sections| {
        sections
            .into_iter()
            .map(|(h, lines)| format!("{h}\n{}\n", lines.join("\n")))
            .collect::<String>()
    })
}

/// The template with one `key = value` line's value replaced.
fn template_value_mutation() -> impl Strategy<Value = String> {
    let lines: Vec<usize> = TEMPLATE
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && l.contains(" = "))
        .map(|(i, _)| i)
        .collect();
    (prop::sample::select(lines), value(), any::<bool>()).prop_map(|(at, v, uncomment)| {
        TEMPLATE
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i == at {
                    format!("{} = {v}", l.split(" = ").next().unwrap_or(l))
                } else if uncomment && l.starts_with("# ") && l.contains(" = ") {
                    l[2..].to_string()
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    })
}

/// The template with a random edit of its characters.
fn template_char_mutation() -> impl Strategy<Value = String> {
    let n = TEMPLATE.chars().count();
    (0..n, 0..40usize, "[ -~\n\"\\[\\]{}=.,-]{0,12}").prop_map(move |(at, len, insert)| {
        let chars: Vec<char> = TEMPLATE.chars().collect();
        let end = (at + len).min(chars.len());
        let mut out: String = chars[..at].iter().collect();
        out.push_str(&insert);
        out.extend(&chars[end..]);
        out
    })
}

/// The template as JSON with a random edit.
fn json_mutation() -> impl Strategy<Value = String> {
    let json = {
        let value: toml::Value = toml::from_str(TEMPLATE).unwrap();
        serde_json::to_string(&value).unwrap()
    };
    let n = json.len();
    (0..n, 0..20usize, "[ -~]{0,8}").prop_map(move |(at, len, insert)| {
        let end = (at + len).min(n);
        format!("{}{insert}{}", &json[..at], &json[end..])
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_strings(text in any::<String>()) {
        check(&text);
    }

    #[test]
    fn random_tomlish_text(text in tomlish()) {
        check(&text);
    }

    #[test]
    fn template_values_replaced(text in template_value_mutation()) {
        check(&text);
    }

    #[test]
    fn template_characters_edited(text in template_char_mutation()) {
        check(&text);
    }

    #[test]
    fn template_json_edited(text in json_mutation()) {
        check(&text);
    }
}

#[test]
fn deep_nesting_does_not_overflow() {
    let deep = format!("x = {}{}", "[".repeat(5000), "]".repeat(5000));
    check(&deep);
    let deep_json = format!("{{\"x\": {}{}}}", "[".repeat(5000), "]".repeat(5000));
    check(&deep_json);
}
