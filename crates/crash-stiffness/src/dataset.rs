//! The NHTSA tests derived for one assumed intercept, grouped by vehicle
//! (make, model, model year), with mean and spread.

use std::collections::BTreeMap;

use crash_core::case::Stiffness;
use crash_core::stiffness::square_completing_G;

use crate::derive::{derive_test, DerivedTest};
use crate::records::{self, count_reasons, ParsedTests, SkipReason, Skipped, VehicleKey};
use crate::search::{self, Match};
use crate::Error;

/// Barrier tests derived at one intercept: every data row is in `tests` or
/// in `skipped`.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// Data rows of the file.
    pub rows: usize,
    /// V_o assumed (m/s).
    pub intercept: f64,
    pub tests: Vec<DerivedTest>,
    pub skipped: Vec<Skipped>,
    /// Per vehicle: indexes into `tests` and `skipped`.
    index: BTreeMap<VehicleKey, (Vec<usize>, Vec<usize>)>,
}

/// Mean and spread of a vehicle's tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of tests.
    pub n: usize,
    /// Mean of each of A, B, G over the tests (N/m, N/m², N).
    pub mean: Stiffness,
    /// Sample standard deviation (n − 1) of each; `None` for one test.
    pub sd: Option<Stiffness>,
    /// Mean slope dV/dC (1/s).
    pub slope_mean: f64,
    /// Its sample standard deviation; `None` for one test.
    pub slope_sd: Option<f64>,
}

impl Summary {
    /// Mean and sample standard deviation of the derived tests.
    #[allow(non_snake_case)]
    pub fn of(tests: &[DerivedTest]) -> Option<Summary> {
        let n = tests.len();
        if n == 0 {
            return None;
        }
        let stat = |f: &dyn Fn(&DerivedTest) -> f64| {
            let mean = tests.iter().map(f).sum::<f64>() / n as f64;
            let sd = (n > 1).then(|| {
                let ss: f64 = tests.iter().map(|t| (f(t) - mean).powi(2)).sum();
                (ss / (n - 1) as f64).sqrt()
            });
            (mean, sd)
        };
        let (A, sA) = stat(&|t| t.stiffness.A);
        let (B, sB) = stat(&|t| t.stiffness.B);
        let (G, sG) = stat(&|t| t.stiffness.G);
        let (slope_mean, slope_sd) = stat(&|t| t.slope);
        Some(Summary {
            n,
            mean: Stiffness { A, B, G },
            sd: match (sA, sB, sG) {
                (Some(A), Some(B), Some(G)) => Some(Stiffness { A, B, G }),
                _ => None,
            },
            slope_mean,
            slope_sd,
        })
    }

    /// The coefficients a case file takes from these tests: the mean A and
    /// the mean B, with G = A²/(2B) so that A = √(2BG) holds (as CRASH3
    /// always had it; the tests' own mean G, ½ V_o² M/w, is in `mean.G`).
    ///
    /// Formula: A = mean A, B = mean B, G = A²/(2B).
    /// Units: N/m, N/m², N.
    /// Reference: Fonda, CRASH Revisited, eq. 3.1 (A = √(2BG)).
    pub fn case_stiffness(&self) -> Stiffness {
        Stiffness {
            A: self.mean.A,
            B: self.mean.B,
            G: square_completing_G(self.mean.A, self.mean.B),
        }
    }
}

/// One vehicle's tests, skipped rows and summary.
#[derive(Clone, Debug)]
pub struct VehicleStiffness {
    pub vehicle: VehicleKey,
    /// V_o assumed (m/s).
    pub intercept: f64,
    pub tests: Vec<DerivedTest>,
    pub skipped: Vec<Skipped>,
    /// `None` when no test is usable.
    pub summary: Option<Summary>,
}

/// Check an assumed intercept: 0 ≤ V_o < 30 mph.
pub fn check_intercept(intercept: f64) -> Result<(), Error> {
    crate::error::check_below_30_mph(
        intercept,
        "must be ≥ 0 and below 30 mph (an assumed barrier speed with no residual crush)",
    )
}

impl Dataset {
    /// The bundled NHTSA tests derived at the assumed intercept V_o (m/s).
    pub fn nhtsa(intercept: f64) -> Result<Dataset, Error> {
        Dataset::from_parsed(records::nhtsa(), intercept)
    }

    /// Parsed tests derived at the assumed intercept V_o (m/s).
    pub fn from_parsed(parsed: &ParsedTests, intercept: f64) -> Result<Dataset, Error> {
        check_intercept(intercept)?;
        let mut tests = Vec::new();
        let mut skipped = parsed.skipped.clone();
        for t in &parsed.tests {
            match derive_test(t, intercept) {
                Ok(d) => tests.push(d),
                Err(reason) => skipped.push(Skipped {
                    line: t.line,
                    test_no: t.test_no.clone(),
                    vehicle: t.vehicle.clone(),
                    reason,
                    detail: format!(
                        "{:.1} km/h is not above the assumed V_o = {:.1} km/h",
                        t.speed / crash_core::units::KMH,
                        intercept / crash_core::units::KMH
                    ),
                }),
            }
        }
        skipped.sort_by_key(|s| s.line);
        let mut index: BTreeMap<VehicleKey, (Vec<usize>, Vec<usize>)> = BTreeMap::new();
        for (i, t) in tests.iter().enumerate() {
            if let Some(v) = &t.test.vehicle {
                index.entry(v.clone()).or_default().0.push(i);
            }
        }
        for (i, s) in skipped.iter().enumerate() {
            if let Some(v) = &s.vehicle {
                index.entry(v.clone()).or_default().1.push(i);
            }
        }
        Ok(Dataset {
            rows: parsed.rows,
            intercept,
            tests,
            skipped,
            index,
        })
    }

    /// Skipped rows by reason, in [`SkipReason::ALL`] order, nonzero only.
    pub fn skip_counts(&self) -> Vec<(SkipReason, usize)> {
        count_reasons(&self.skipped)
    }

    /// Every vehicle with a row in the file (usable or not), by name.
    pub fn vehicles(&self) -> impl Iterator<Item = &VehicleKey> {
        self.index.keys()
    }

    /// Number of usable tests of a vehicle.
    pub fn test_count(&self, vehicle: &VehicleKey) -> usize {
        self.index.get(vehicle).map_or(0, |(t, _)| t.len())
    }

    /// One vehicle's tests and summary; `None` if it has no row.
    pub fn vehicle(&self, vehicle: &VehicleKey) -> Option<VehicleStiffness> {
        let (t, s) = self.index.get(vehicle)?;
        let tests: Vec<DerivedTest> = t.iter().map(|&i| self.tests[i].clone()).collect();
        Some(VehicleStiffness {
            vehicle: vehicle.clone(),
            intercept: self.intercept,
            summary: Summary::of(&tests),
            tests,
            skipped: s.iter().map(|&i| self.skipped[i].clone()).collect(),
        })
    }

    /// Vehicles matching a free query, best first (see [`crate::search`]).
    pub fn search(&self, query: &str, limit: usize) -> Vec<Match> {
        search::search(query, self.vehicles(), limit)
    }

    /// "2003 HONDA CIVIC (4 tests)".
    pub fn describe(&self, vehicle: &VehicleKey) -> String {
        let n = self.test_count(vehicle);
        format!("{vehicle} ({n} test{})", if n == 1 { "" } else { "s" })
    }

    /// The nearest vehicles to a query, however far, for messages.
    pub fn closest(&self, query: &str, n: usize) -> String {
        let ranked = search::rank(query, self.vehicles());
        let list: Vec<String> = ranked.iter().take(n).map(|m| self.describe(&m.vehicle)).collect();
        if list.is_empty() {
            "none (no vehicle in the data)".into()
        } else {
            list.join(", ")
        }
    }

    /// The one vehicle a query names, for a case file: every word of the
    /// query matched, the exact model year when one is given, and clearly
    /// ahead of the next match; with at least one usable test.
    ///
    /// Errors: no match ([`Error::NoMatch`]), several equally good
    /// ([`Error::Ambiguous`]), the model in other years only
    /// ([`Error::NoSuchYear`]), or no usable test ([`Error::NoUsableTest`]).
    pub fn resolve(&self, query: &str) -> Result<VehicleStiffness, Error> {
        let ranked = search::rank(query, self.vehicles());
        let no_match = || Error::NoMatch {
            query: query.trim().to_string(),
            closest: self.closest(query, 3),
        };
        let Some(top) = ranked
            .first()
            .filter(|m| m.score >= search::MIN_SCORE && m.all_words_matched)
        else {
            return Err(no_match());
        };
        if !top.year_exact() {
            let year = top.year.unwrap_or(top.vehicle.year);
            let mut years: Vec<u16> = self
                .vehicles()
                .filter(|v| v.make == top.vehicle.make && v.model == top.vehicle.model)
                .map(|v| v.year)
                .collect();
            years.sort_by_key(|y| (y.abs_diff(year), std::cmp::Reverse(*y)));
            let years: Vec<String> = years
                .iter()
                .map(|y| {
                    let k = VehicleKey {
                        year: *y,
                        ..top.vehicle.clone()
                    };
                    let n = self.test_count(&k);
                    format!("{y} ({n} usable test{})", if n == 1 { "" } else { "s" })
                })
                .collect();
            return Err(Error::NoSuchYear {
                year,
                vehicle: format!("{} {}", top.vehicle.make, top.vehicle.model),
                years: years.join(", "),
            });
        }
        // Clearly ahead: nothing else within 0.02 of the best score.
        let ties: Vec<&Match> = ranked
            .iter()
            .filter(|m| m.score >= top.score - 0.02 && m.all_words_matched)
            .collect();
        if ties.len() > 1 {
            let mut list: Vec<String> = ties.iter().take(8).map(|m| self.describe(&m.vehicle)).collect();
            if ties.len() > 8 {
                list.push(format!("and {} more", ties.len() - 8));
            }
            return Err(Error::Ambiguous {
                query: query.trim().to_string(),
                candidates: list.join(", "),
            });
        }
        let found = self.vehicle(&top.vehicle).ok_or_else(no_match)?;
        if found.tests.is_empty() {
            let reasons: Vec<String> = found
                .skipped
                .iter()
                .map(|s| format!("test {} {} ({})", s.test_no, s.reason, s.detail))
                .collect();
            return Err(Error::NoUsableTest {
                vehicle: found.vehicle.to_string(),
                reasons: reasons.join("; "),
            });
        }
        Ok(found)
    }
}

#[cfg(test)]
#[allow(non_snake_case)]
mod tests {
    use super::*;
    use crate::derive::DEFAULT_INTERCEPT;
    use crash_core::crush::crush_energy;
    use crash_core::units::{INCH, KMH, MPH, POUND_FORCE};

    fn data() -> Dataset {
        Dataset::nhtsa(DEFAULT_INTERCEPT).unwrap()
    }

    #[test]
    fn every_test_reproduces_its_own_kinetic_energy() {
        // The defining property (3.2b over the test's own profile with the
        // test's own A, B, G = ½ M V²), through crash-core's crush_energy.
        for v0_mph in [0.0, 2.5, 5.0, 8.0] {
            let d = Dataset::nhtsa(v0_mph * MPH).unwrap();
            assert!(d.tests.len() > 700, "{}", d.tests.len());
            for t in &d.tests {
                let e = crush_energy(
                    t.stiffness,
                    &crash_core::case::CrushProfile::new(t.test.segment_widths.clone(), t.test.crush.clone()).unwrap(),
                );
                let rel = (e - t.kinetic_energy).abs() / t.kinetic_energy;
                assert!(
                    rel < 1e-9,
                    "test {} at V_o {v0_mph}: {e} vs {}",
                    t.test.test_no,
                    t.kinetic_energy
                );
                assert!(t.slope > 0.0);
                let s = t.stiffness;
                assert!(((2.0 * s.B * s.G).sqrt() - s.A).abs() <= 1e-9 * s.A.max(1e-9));
            }
        }
    }

    #[test]
    fn usable_and_skipped_add_up_to_the_rows() {
        let d = data();
        let skipped: usize = d.skip_counts().iter().map(|(_, n)| n).sum();
        assert_eq!(d.tests.len() + skipped, d.rows);
        assert_eq!(d.rows, 1056);
        assert_eq!((d.tests.len(), skipped), (771, 285));
        // At V_o = 5 mph (8.05 km/h) no usable row is that slow; at 20 mph some are.
        assert!(!d
            .skip_counts()
            .iter()
            .any(|(r, _)| *r == SkipReason::SpeedNotAboveIntercept));
        let d20 = Dataset::nhtsa(20.0 * MPH).unwrap();
        let slow = d20
            .skip_counts()
            .iter()
            .find(|(r, _)| *r == SkipReason::SpeedNotAboveIntercept)
            .map_or(0, |(_, n)| *n);
        assert!(slow > 0);
        assert_eq!(d20.tests.len() + d20.skipped.len(), d20.rows);
    }

    #[test]
    fn the_median_front_is_near_the_published_figures() {
        // DOMAIN.md: NHTSA tests, median A ≈ 64 kN/m, B ≈ 770 kN/m².
        let d = data();
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let a = median(d.tests.iter().map(|t| t.stiffness.A).collect());
        let b = median(d.tests.iter().map(|t| t.stiffness.B).collect());
        assert!((a / 64e3 - 1.0).abs() < 0.05, "{a}");
        assert!((b / 770e3 - 1.0).abs() < 0.05, "{b}");
    }

    #[test]
    fn a_hand_checked_row() {
        // Line 5 of the file, test 1: 1980 CHEVROLET CITATION, 1415 kg,
        // 64.20 km/h, vehicle width 1730 mm (damage width blank), crush
        // 716, 716 mm (two points, uniform).
        // By hand: V = 64.2/3.6 = 17.8333 m/s; V_o = 5 mph = 2.2352 m/s;
        // uniform crush: s = (V − V_o)/C = 15.5981/0.716 = 21.7851 1/s
        // (= 1.2378 mph/in); M/w = 1415/1.730 = 817.919 kg/m;
        // A = 2.2352 × 21.7851 × 817.919 = 39 828 N/m (227.4 lb/in);
        // B = 21.7851² × 817.919 = 388 180 N/m² (56.30 lb/in²);
        // G = ½ × 2.2352² × 817.919 = 2043.2 N (459.3 lb).
        let d = data();
        let t = d.tests.iter().find(|t| t.test.test_no == "1").unwrap();
        assert_eq!(t.test.line, 5);
        assert_eq!(t.test.vehicle.as_ref().unwrap().to_string(), "1980 CHEVROLET CITATION");
        let rel = |x: f64, y: f64| (x - y).abs() / y;
        assert!(rel(t.test.speed, 64.2 * KMH) < 1e-15);
        assert!(rel(t.slope, 21.7851) < 2e-5, "{}", t.slope);
        assert!(rel(t.slope * INCH / MPH, 1.2378) < 1e-4);
        assert!(rel(t.stiffness.A, 39_828.0) < 1e-4, "{}", t.stiffness.A);
        assert!(rel(t.stiffness.B, 388_180.0) < 1e-4, "{}", t.stiffness.B);
        assert!(rel(t.stiffness.G, 2043.2) < 1e-4, "{}", t.stiffness.G);
        assert!(rel(t.stiffness.A * INCH / POUND_FORCE, 227.4) < 5e-4);
    }

    #[test]
    fn a_vehicle_with_several_tests() {
        let d = data();
        let key = VehicleKey {
            make: "HONDA".into(),
            model: "CIVIC".into(),
            year: 2003,
        };
        let v = d.vehicle(&key).unwrap();
        assert_eq!(v.tests.len(), 4);
        let s = v.summary.unwrap();
        assert_eq!(s.n, 4);
        let mean_A = v.tests.iter().map(|t| t.stiffness.A).sum::<f64>() / 4.0;
        assert!((s.mean.A - mean_A).abs() < 1e-9 * mean_A);
        let sd = s.sd.unwrap();
        let var_B = v.tests.iter().map(|t| (t.stiffness.B - s.mean.B).powi(2)).sum::<f64>() / 3.0;
        assert!((sd.B - var_B.sqrt()).abs() < 1e-9 * sd.B);
        let c = s.case_stiffness();
        assert!(((2.0 * c.B * c.G).sqrt() - c.A).abs() < 1e-9 * c.A);
        // One test: no spread.
        let one = Summary::of(&v.tests[..1]).unwrap();
        assert!(one.sd.is_none() && one.slope_sd.is_none());
        assert!(Summary::of(&[]).is_none());
    }

    #[test]
    fn resolving_a_query_for_a_case_file() {
        let d = data();
        let v = d.resolve("honda civic 2003").unwrap();
        assert_eq!(v.vehicle.to_string(), "2003 HONDA CIVIC");
        assert_eq!(d.resolve("Honda Civic '03").unwrap().vehicle.year, 2003);
        // Unknown, no such year, ambiguous, nothing usable.
        let e = d.resolve("xyzzy frobozz").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("no vehicle matches 'xyzzy frobozz'; closest: "),
            "{e}"
        );
        let e = d.resolve("honda civic 2005").unwrap_err();
        assert!(matches!(e, Error::NoSuchYear { year: 2005, .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("no NHTSA test of a 2005 HONDA CIVIC; it was tested in: 2003 (4 usable tests), 2002"),
            "{e}"
        );
        let e = d.resolve("honda civic").unwrap_err();
        assert!(matches!(e, Error::Ambiguous { .. }), "{e}");
        assert!(e.to_string().contains("2003 HONDA CIVIC (4 tests)"), "{e}");
        // The 1978 MAZDA RX row has no crush at all.
        let e = d.resolve("mazda rx 1978").unwrap_err();
        assert!(matches!(e, Error::NoUsableTest { .. }), "{e}");
        assert!(e.to_string().contains("no crush"), "{e}");
    }

    #[test]
    fn intercepts_outside_0_to_30_mph_are_refused() {
        for bad in [-1.0, 30.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(Dataset::nhtsa(bad * MPH), Err(Error::BadIntercept { .. })));
        }
    }
}
