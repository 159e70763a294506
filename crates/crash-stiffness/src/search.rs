//! Finding vehicles from a free query: "honda civic 2003", "CIVIC",
//! "chevy citation 80".
//!
//! Both the query and each vehicle's make and model are cut into words:
//! letter case, spacing and punctuation are ignored, and letters and digits
//! are separated ("F-150", "F150" and "f 150" are all F 150). A few make
//! nicknames are understood (chevy, vw, olds, benz, caddy).
//!
//! A word of the query that is a model year (four digits 1900–2100, or two
//! digits as the last word: 80 is 1980, 05 is 2005) may be a year or part of
//! the model name ("NISSAN 2000"): both readings are scored and the better
//! one kept.
//!
//! Score, 0 to 1: each query word takes its best likeness to a word of the
//! vehicle (1 exact; 0.9 a prefix of 3 letters or more; 1 − 0.15 per edit
//! for a small typo: one edit in words of 4–5 characters, two in longer
//! ones; numbers only exactly), and the score is
//! 0.85 × (mean likeness of the query words) + 0.15 × (share of the
//! vehicle's words matched), times a year factor when a year is asked for:
//! 0.7 + 0.3 × max(0, 1 − |Δ year|/10): 1 for the exact year, 0.03 less per
//! year away, 0.7 ten years away or more. Matches score at least
//! [`MIN_SCORE`] (a make alone, half of "chevy citation", is not a match).

use crate::records::VehicleKey;

/// One vehicle found, with how well it matches.
#[derive(Clone, Debug, PartialEq)]
pub struct Match {
    pub vehicle: VehicleKey,
    /// 0–1, higher is better.
    pub score: f64,
    /// The model year the query asked for, in the reading that scored best.
    pub year: Option<u16>,
    /// Every word of the query (but the year) matched a word of the vehicle.
    pub all_words_matched: bool,
}

impl Match {
    /// The query asked for a year and this is it (or asked for none).
    pub fn year_exact(&self) -> bool {
        match self.year {
            None => true,
            Some(y) => y == self.vehicle.year,
        }
    }
}

/// Make nicknames: (nickname, make as the NHTSA file writes it).
const NICKNAMES: &[(&str, &str)] = &[
    ("CHEVY", "CHEVROLET"),
    ("CHEV", "CHEVROLET"),
    ("VW", "VOLKSWAGEN"),
    ("OLDS", "OLDSMOBILE"),
    ("BENZ", "MERCEDES"),
    ("MB", "MERCEDES"),
    ("CADDY", "CADILLAC"),
];

/// Least likeness for a query word to count as matched.
const MATCHED: f64 = 0.85;
/// Weight of the query words' likeness; the rest is the vehicle's coverage.
const QUERY_WEIGHT: f64 = 0.85;

/// Words of a text: ASCII letters and digits upper-cased, letters and digits
/// apart, everything else a separator.
pub fn words(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut current = String::new();
    let mut last_digit = None;
    for ch in text.chars() {
        if ch.is_ascii_alphanumeric() {
            let digit = ch.is_ascii_digit();
            if last_digit.is_some_and(|d| d != digit) && !current.is_empty() {
                out.push(std::mem::take(&mut current));
            }
            current.push(ch.to_ascii_uppercase());
            last_digit = Some(digit);
        } else {
            if !current.is_empty() {
                out.push(std::mem::take(&mut current));
            }
            last_digit = None;
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out.into_iter()
        .map(|w| {
            NICKNAMES
                .iter()
                .find(|(n, _)| *n == w)
                .map_or(w, |(_, make)| (*make).to_string())
        })
        .collect()
}

/// The readings of a query: (text words, year asked for).
fn readings(query: &str) -> Vec<(Vec<String>, Option<u16>)> {
    let all = words(query);
    let mut out = vec![(all.clone(), None)];
    // The year: the last four-digit word in 1900–2100, or a two-digit last word.
    let standalone_last = query
        .split(|c: char| !c.is_ascii_alphanumeric())
        .rfind(|s| !s.is_empty())
        .unwrap_or("");
    let year_at = all
        .iter()
        .rposition(|w| w.len() == 4 && w.parse::<u16>().is_ok_and(|y| (1900..=2100).contains(&y)))
        .map(|i| (i, all[i].parse::<u16>().unwrap_or(0)))
        .or_else(|| {
            let last = all.len().checked_sub(1)?;
            let w = &all[last];
            (w.len() == 2 && w == standalone_last && w.bytes().all(|b| b.is_ascii_digit())).then(|| {
                let yy: u16 = w.parse().unwrap_or(0);
                (last, if yy <= 40 { 2000 + yy } else { 1900 + yy })
            })
        });
    if let Some((i, year)) = year_at {
        let mut text = all;
        text.remove(i);
        out.push((text, Some(year)));
    }
    out
}

/// Likeness of a query word to a vehicle word, 0–1.
fn likeness(q: &str, v: &str) -> f64 {
    if q == v {
        return 1.0;
    }
    let numeric = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if numeric(q) || numeric(v) {
        return 0.0;
    }
    if q.len() >= 3 && v.starts_with(q) {
        return 0.9;
    }
    let longer = q.len().max(v.len());
    let allowed = match q.len().min(v.len()) {
        0..=3 => 0,
        4..=5 => 1,
        _ => 2,
    };
    let d = strsim::damerau_levenshtein(q, v);
    if d <= allowed && d < longer {
        1.0 - 0.15 * d as f64
    } else {
        0.0
    }
}

/// Score of one reading against one vehicle: (score, all query words matched).
fn score_reading(text: &[String], year: Option<u16>, vehicle: &VehicleKey, vehicle_words: &[String]) -> (f64, bool) {
    if text.is_empty() || vehicle_words.is_empty() {
        return (0.0, false);
    }
    let mut matched_vehicle = vec![false; vehicle_words.len()];
    let mut total = 0.0;
    let mut all = true;
    for q in text {
        let (best_i, best) = vehicle_words
            .iter()
            .enumerate()
            .map(|(i, v)| (i, likeness(q, v)))
            .fold((0, 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best >= MATCHED {
            matched_vehicle[best_i] = true;
        } else {
            all = false;
        }
        total += best;
    }
    let query_part = total / text.len() as f64;
    let coverage = matched_vehicle.iter().filter(|m| **m).count() as f64 / vehicle_words.len() as f64;
    let mut score = QUERY_WEIGHT * query_part + (1.0 - QUERY_WEIGHT) * coverage;
    if let Some(y) = year {
        let away = f64::from(y.abs_diff(vehicle.year));
        score *= 0.7 + 0.3 * (1.0 - away / 10.0).max(0.0);
    }
    (score, all)
}

/// Score a query against one vehicle (the better of its readings).
pub fn score(query: &str, vehicle: &VehicleKey) -> Match {
    let mut vehicle_words = words(&vehicle.make);
    vehicle_words.extend(words(&vehicle.model));
    let mut best = Match {
        vehicle: vehicle.clone(),
        score: 0.0,
        year: None,
        all_words_matched: false,
    };
    for (text, year) in readings(query) {
        let (s, all) = score_reading(&text, year, vehicle, &vehicle_words);
        if s > best.score + 1e-12 {
            best = Match {
                vehicle: vehicle.clone(),
                score: s,
                year,
                all_words_matched: all,
            };
        }
    }
    best
}

/// Every vehicle scored and ranked: score first, then nearness to the year
/// asked for, then newest, then by name.
pub fn rank<'a>(query: &str, vehicles: impl IntoIterator<Item = &'a VehicleKey>) -> Vec<Match> {
    let mut all: Vec<Match> = vehicles.into_iter().map(|v| score(query, v)).collect();
    all.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then_with(|| {
                let away = |m: &Match| m.year.map_or(0, |y| y.abs_diff(m.vehicle.year));
                away(a).cmp(&away(b))
            })
            .then_with(|| b.vehicle.year.cmp(&a.vehicle.year))
            .then_with(|| (&a.vehicle.make, &a.vehicle.model).cmp(&(&b.vehicle.make, &b.vehicle.model)))
    });
    all
}

/// Lowest score listed as a match.
pub const MIN_SCORE: f64 = 0.6;

/// The vehicles that match a query, best first, at most `limit`.
pub fn search<'a>(query: &str, vehicles: impl IntoIterator<Item = &'a VehicleKey>, limit: usize) -> Vec<Match> {
    let mut ranked = rank(query, vehicles);
    ranked.retain(|m| m.score >= MIN_SCORE);
    ranked.truncate(limit);
    ranked
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(make: &str, model: &str, year: u16) -> VehicleKey {
        VehicleKey {
            make: make.into(),
            model: model.into(),
            year,
        }
    }

    fn catalogue() -> Vec<VehicleKey> {
        let civics = [2001, 2002, 2003, 2022].map(|year| key("HONDA", "CIVIC", year));
        civics
            .into_iter()
            .chain([
                key("HONDA", "CIVIC HYBRID", 2012),
                key("HONDA", "ACCORD", 2003),
                key("CHEVROLET", "CITATION", 1980),
                key("CHEVROLET", "S-10", 1999),
                key("FORD", "F150 PICKUP", 1997),
                key("NISSAN", "2000", 1980),
                key("NISSAN", "SENTRA", 2000),
                key("MAZDA", "CX-5", 2023),
            ])
            .collect()
    }

    fn top(query: &str) -> Match {
        search(query, &catalogue(), 5).into_iter().next().expect(query)
    }

    #[test]
    fn words_ignore_case_spacing_and_punctuation() {
        assert_eq!(words("  honda   Civic, 2003! "), ["HONDA", "CIVIC", "2003"]);
        assert_eq!(words("F-150"), ["F", "150"]);
        assert_eq!(words("f150"), ["F", "150"]);
        assert_eq!(words("CX5"), words("cx-5"));
        assert_eq!(words("chevy"), ["CHEVROLET"]);
    }

    #[test]
    fn the_exact_year_first_then_the_nearest() {
        let found = search("honda civic 2002", &catalogue(), 10);
        let years: Vec<u16> = found.iter().take(4).map(|m| m.vehicle.year).collect();
        // 2001 and 2003 are as near: the newer first.
        assert_eq!(years, [2002, 2003, 2001, 2022]);
        assert!(found[0].year_exact() && found[0].all_words_matched);
        assert!(found[0].score > found[1].score);
        // A year that has no test: the nearest come first.
        let found = search("honda civic 2005", &catalogue(), 10);
        assert_eq!(found[0].vehicle, key("HONDA", "CIVIC", 2003));
        assert!(!found[0].year_exact());
    }

    #[test]
    fn a_model_alone_a_typo_a_nickname_a_short_year() {
        assert_eq!(top("CIVIC").vehicle.model, "CIVIC");
        assert_eq!(top("honda civc 2003").vehicle, key("HONDA", "CIVIC", 2003));
        assert_eq!(top("hodna civic 2003").vehicle, key("HONDA", "CIVIC", 2003));
        let m = top("chevy citation 80");
        assert_eq!(m.vehicle, key("CHEVROLET", "CITATION", 1980));
        assert_eq!(m.year, Some(1980));
        assert!(m.year_exact());
        assert_eq!(top("Chevrolet S10").vehicle, key("CHEVROLET", "S-10", 1999));
        assert_eq!(top("ford f-150 1997").vehicle, key("FORD", "F150 PICKUP", 1997));
        assert_eq!(top("mazda cx5").vehicle, key("MAZDA", "CX-5", 2023));
        // A number that is a model name, not a year.
        assert_eq!(top("nissan 2000").vehicle, key("NISSAN", "2000", 1980));
        assert_eq!(top("nissan sentra 2000").vehicle, key("NISSAN", "SENTRA", 2000));
    }

    #[test]
    fn numbers_match_only_exactly() {
        assert!(likeness("210", "240") < 0.5);
        assert!(search("peugeot 504", &catalogue(), 5).is_empty());
        assert!(search("zzzz", &catalogue(), 5).is_empty());
    }

    #[test]
    fn a_model_with_more_words_ranks_below_the_exact_model() {
        let found = search("honda civic", &catalogue(), 10);
        assert!(found.iter().take(4).all(|m| m.vehicle.model == "CIVIC"));
        assert_eq!(found[4].vehicle.model, "CIVIC HYBRID");
    }
}
