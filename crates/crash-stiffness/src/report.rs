//! What the `crash` command prints: the vehicles matching a query with
//! their NHTSA tests, and a least-squares fit of a user's tests; readable
//! text or JSON, US customary and SI side by side.

use serde_json::{json, Map, Value};

use crash_core::case::Stiffness;

use crate::dataset::{Dataset, Summary, VehicleStiffness};
use crate::derive::{DerivedTest, DEFAULT_INTERCEPT};
use crate::fit::{fit, fit_with_intercept, Fit, FitTest};
use crate::records::{count_reasons, parse_tests, Rules, SkipReason, Skipped};
use crate::us;
use crate::Error;

/// Options of [`stiffness_report`].
#[derive(Clone, Debug, PartialEq)]
pub struct ReportOptions {
    /// V_o assumed for every test (m/s). Default 5 mph.
    pub intercept: f64,
    /// At most this many matches listed. Default 10.
    pub limit: usize,
    /// The first this many matches shown with their tests. Default 3.
    pub detail: usize,
    /// JSON instead of text.
    pub json: bool,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            intercept: DEFAULT_INTERCEPT,
            limit: 10,
            detail: 3,
            json: false,
        }
    }
}

/// A number with `sig` significant figures, without exponent, and never
/// rounded beyond the units digit (1874, not 1870).
fn sig(x: f64, sig: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (sig - 1 - x.abs().log10().floor() as i32).max(0);
    let decimals = digits.max(0) as usize;
    let factor = 10f64.powi(digits);
    let rounded = (x * factor).round() / factor;
    format!("{rounded:.decimals$}")
}

/// A number for JSON, rounded to 6 significant figures (the data carry 3–4).
fn num(x: f64) -> Value {
    if !x.is_finite() {
        return Value::Null;
    }
    let s = sig(x, 6);
    s.parse::<f64>().map_or(Value::Null, |v| json!(v))
}

/// "A 350 lb/in (61.3 kN/m)  B …  G …".
fn abg_text(s: Stiffness) -> String {
    let (a, b, g) = us::abg(s);
    format!(
        "A {} lb/in ({} kN/m)  B {} lb/in² ({} kN/m²)  G {} lb ({} kN)",
        sig(a, 3).trim_end_matches(".0"),
        sig(s.A / 1e3, 3),
        sig(b, 3),
        sig(s.B / 1e3, 3),
        sig(g, 3),
        sig(s.G / 1e3, 3),
    )
}

fn abg_json(s: Stiffness) -> Value {
    let (a, b, g) = us::abg(s);
    json!({
        "A": {"lb/in": num(a), "N/m": num(s.A)},
        "B": {"lb/in^2": num(b), "N/m^2": num(s.B)},
        "G": {"lb": num(g), "N": num(s.G)},
    })
}

fn speed_json(v: f64) -> Value {
    json!({"mph": num(us::mph(v)), "km/h": num(us::kmh(v)), "m/s": num(v)})
}

fn slope_json(s: f64) -> Value {
    json!({"mph/in": num(us::mph_per_in(s)), "1/s": num(s)})
}

/// The case-file lines for a stiffness: bare US numbers, the same with
/// units (any unit system), and a comment.
fn snippet_lines(s: Stiffness, comment: &str) -> [String; 2] {
    let (a, b, g) = us::abg(s);
    [
        format!(
            "stiffness = {{ A = {:.0}, B = {:.1}, G = {:.0} }}   # {comment}",
            a, b, g
        ),
        format!(
            "stiffness = {{ A = \"{} kN/m\", B = \"{} kN/m^2\", G = \"{} kN\" }}   # the same, for a metric case",
            sig(s.A / 1e3, 4),
            sig(s.B / 1e3, 4),
            sig(s.G / 1e3, 4)
        ),
    ]
}

/// "5 mph" or "4.5 mph".
fn mph_text(v: f64) -> String {
    sig(us::mph(v), 3)
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

/// "n NHTSA tests of the <vehicle>", singular for one.
fn tests_of(n: usize, v: &VehicleStiffness) -> String {
    format!("{n} NHTSA test{} of the {}", if n == 1 { "" } else { "s" }, v.vehicle)
}

/// The snippet of a vehicle: `stiffness = { A = …, B = …, G = … }   # from n NHTSA tests…`.
pub fn case_snippet(v: &VehicleStiffness) -> Option<String> {
    let s = v.summary?;
    let comment = format!("from {} (mean, V_o = {} mph)", tests_of(s.n, v), mph_text(v.intercept));
    Some(snippet_lines(s.case_stiffness(), &comment)[0].clone())
}

/// "no crush 147; negative crush 26".
fn counts_text(counts: &[(SkipReason, usize)]) -> String {
    counts
        .iter()
        .map(|(r, n)| format!("{r} {n}"))
        .collect::<Vec<_>>()
        .join("; ")
}

fn counts_json(counts: &[(SkipReason, usize)]) -> Value {
    let mut m = Map::new();
    for (r, n) in counts {
        m.insert(r.key().to_string(), json!(n));
    }
    Value::Object(m)
}

/// "Data: 1056 rows, 771 usable tests, 285 skipped (no crush 147, …)".
fn summary_line(d: &Dataset) -> String {
    let counts = d.skip_counts();
    let skipped: usize = counts.iter().map(|(_, n)| n).sum();
    format!(
        "NHTSA data: {} rows, {} usable tests, {} skipped ({}); V_o = {} mph assumed for every test.",
        d.rows,
        d.tests.len(),
        skipped,
        counts_text(&counts),
        mph_text(d.intercept)
    )
}

fn skipped_text(s: &Skipped) -> String {
    format!("line {} (test {}): {}: {}", s.line, s.test_no, s.reason, s.detail)
}

fn skipped_json(s: &Skipped) -> Value {
    json!({
        "line": s.line,
        "test_no": s.test_no,
        "reason": s.reason.key(),
        "detail": s.detail,
    })
}

/// The matches of a query, or the "no vehicle matches" error.
fn matches(d: &Dataset, query: &str, limit: usize) -> Result<Vec<crate::search::Match>, Error> {
    let found = d.search(query, limit.max(1));
    if found.is_empty() {
        return Err(Error::NoMatch {
            query: query.trim().to_string(),
            closest: d.closest(query, 3),
        });
    }
    Ok(found)
}

/// The readable report (or JSON text with `opts.json`) of the vehicles
/// matching `query`: the matches with scores, the first `opts.detail` with
/// every test (date, speed, mass, width, crush points, derived dV/dC, A, B,
/// G in US units and SI), mean and spread, a case-file snippet; and a
/// summary of usable tests and skipped rows by reason.
pub fn stiffness_report(query: &str, opts: &ReportOptions) -> Result<String, Error> {
    if opts.json {
        let v = stiffness_json(query, opts)?;
        return Ok(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n");
    }
    let d = Dataset::nhtsa(opts.intercept)?;
    let found = matches(&d, query, opts.limit)?;
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!(
        "NHTSA full-width frontal barrier tests matching '{}'",
        query.trim()
    ));
    line(String::new());
    line(format!("  {:>5}  {:<40} {:>6}", "score", "vehicle", "tests"));
    for m in &found {
        line(format!(
            "  {:>5.2}  {:<40} {:>6}",
            m.score,
            m.vehicle.to_string(),
            d.test_count(&m.vehicle)
        ));
    }
    for m in found.iter().take(opts.detail) {
        let Some(v) = d.vehicle(&m.vehicle) else { continue };
        line(String::new());
        vehicle_text(&v, &mut line);
    }
    line(String::new());
    line(summary_line(&d));
    Ok(out)
}

fn vehicle_text(v: &VehicleStiffness, line: &mut impl FnMut(String)) {
    let n = v.tests.len();
    line(format!(
        "{}: {} usable test{}{}",
        v.vehicle,
        n,
        if n == 1 { "" } else { "s" },
        if v.skipped.is_empty() {
            String::new()
        } else {
            format!(
                ", {} row{} skipped",
                v.skipped.len(),
                if v.skipped.len() == 1 { "" } else { "s" }
            )
        }
    ));
    for t in &v.tests {
        test_text(t, line);
    }
    for s in &v.skipped {
        line(format!("  skipped {}", skipped_text(s)));
    }
    let Some(s) = v.summary else { return };
    summary_text(&s, line);
    line("  For [vehicle.damage] (front face):".to_string());
    let comment = format!(
        "mean A and B of {}, G = A²/2B, V_o = {} mph",
        tests_of(s.n, v),
        mph_text(v.intercept)
    );
    let [bare, metric] = snippet_lines(s.case_stiffness(), &comment);
    line(format!("    {bare}"));
    line(format!("    {metric}"));
    let looked_up = if (v.intercept - DEFAULT_INTERCEPT).abs() < 1e-12 {
        format!("stiffness = {{ vehicle = \"{}\" }}", v.vehicle)
    } else {
        format!(
            "stiffness = {{ vehicle = \"{}\", intercept = \"{} mph\" }}",
            v.vehicle,
            mph_text(v.intercept)
        )
    };
    line(format!("    {looked_up}   # the same, looked up by crash"));
}

fn test_text(t: &DerivedTest, line: &mut impl FnMut(String)) {
    let b = &t.test;
    let crush: Vec<String> = b.crush.iter().map(|c| format!("{:.0}", c * 1000.0)).collect();
    line(format!(
        "  test {} ({}), {}: {} km/h ({} mph), {:.0} kg ({:.0} lb), {} {:.0} mm ({:.1} in), {} points: {} mm",
        b.test_no,
        b.test_date.as_deref().unwrap_or("undated"),
        if b.test_type.is_empty() { "test" } else { &b.test_type },
        sig(us::kmh(b.speed), 3),
        sig(us::mph(b.speed), 3),
        b.mass,
        us::lb(b.mass),
        b.width_source.name(),
        b.width * 1000.0,
        us::inch(b.width),
        b.crush.len(),
        crush.join(" ")
    ));
    line(format!(
        "      dV/dC {} mph/in ({} 1/s)  {}",
        sig(us::mph_per_in(t.slope), 3),
        sig(t.slope, 3),
        abg_text(t.stiffness)
    ));
}

#[allow(non_snake_case)]
fn summary_text(s: &Summary, line: &mut impl FnMut(String)) {
    let (A, B, G) = us::abg(s.mean);
    let spread = |x: Option<f64>, digits: i32| x.map_or(String::new(), |x| format!(" ± {}", sig(x, digits)));
    let sd = s.sd;
    let what = if s.n == 1 {
        "one test, no spread".to_string()
    } else {
        format!("mean of {} (± sample standard deviation)", s.n)
    };
    line(format!(
        "  {what}: dV/dC {}{} mph/in, A {}{} lb/in, B {}{} lb/in², G {}{} lb",
        sig(us::mph_per_in(s.slope_mean), 3),
        spread(s.slope_sd.map(us::mph_per_in), 2),
        sig(A, 3),
        spread(sd.map(|x| us::a(x.A)), 2),
        sig(B, 3),
        spread(sd.map(|x| us::b(x.B)), 2),
        sig(G, 3),
        spread(sd.map(|x| us::g(x.G)), 2),
    ));
    line(format!(
        "      in SI: A {}{} kN/m, B {}{} kN/m², G {}{} kN",
        sig(s.mean.A / 1e3, 3),
        spread(sd.map(|x| x.A / 1e3), 2),
        sig(s.mean.B / 1e3, 3),
        spread(sd.map(|x| x.B / 1e3), 2),
        sig(s.mean.G / 1e3, 3),
        spread(sd.map(|x| x.G / 1e3), 2),
    ));
    if s.n > 1 {
        let c = s.case_stiffness();
        line(format!(
            "      the snippet's G is A²/2B of the mean A and B, {} lb ({} kN), not the mean of the tests' G: \
             the three must satisfy G = A²/2B",
            sig(us::g(c.G), 3),
            sig(c.G / 1e3, 3)
        ));
    }
}

/// The JSON equivalent of [`stiffness_report`].
pub fn stiffness_json(query: &str, opts: &ReportOptions) -> Result<Value, Error> {
    let d = Dataset::nhtsa(opts.intercept)?;
    let found = matches(&d, query, opts.limit)?;
    let list: Vec<Value> = found
        .iter()
        .map(|m| {
            json!({
                "vehicle": m.vehicle.to_string(),
                "make": m.vehicle.make,
                "model": m.vehicle.model,
                "year": m.vehicle.year,
                "score": num(m.score),
                "usable_tests": d.test_count(&m.vehicle),
            })
        })
        .collect();
    let vehicles: Vec<Value> = found
        .iter()
        .take(opts.detail)
        .filter_map(|m| d.vehicle(&m.vehicle))
        .map(|v| vehicle_json(&v))
        .collect();
    let counts = d.skip_counts();
    Ok(json!({
        "query": query.trim(),
        "source": "NHTSA full-width frontal rigid-barrier tests (bundled)",
        "intercept": speed_json(d.intercept),
        "matches": list,
        "vehicles": vehicles,
        "data": {
            "rows": d.rows,
            "usable_tests": d.tests.len(),
            "skipped_rows": d.skipped.len(),
            "skipped_by_reason": counts_json(&counts),
        },
        "summary": summary_line(&d),
    }))
}

fn vehicle_json(v: &VehicleStiffness) -> Value {
    let tests: Vec<Value> = v.tests.iter().map(test_json).collect();
    let summary = v.summary.map(|s| {
        json!({
            "n": s.n,
            "mean": abg_json(s.mean),
            "sd": s.sd.map(abg_json),
            "slope_mean": slope_json(s.slope_mean),
            "slope_sd": s.slope_sd.map(slope_json),
            "case": abg_json(s.case_stiffness()),
        })
    });
    json!({
        "vehicle": v.vehicle.to_string(),
        "make": v.vehicle.make,
        "model": v.vehicle.model,
        "year": v.vehicle.year,
        "tests": tests,
        "skipped": v.skipped.iter().map(skipped_json).collect::<Vec<_>>(),
        "summary": summary,
        "case_snippet": case_snippet(v),
    })
}

fn test_json(t: &DerivedTest) -> Value {
    let b = &t.test;
    json!({
        "test_no": b.test_no,
        "line": b.line,
        "date": b.test_date,
        "test_type": b.test_type,
        "speed": speed_json(b.speed),
        "mass": {"kg": num(b.mass), "lb": num(us::lb(b.mass))},
        "width": {"mm": num(b.width * 1000.0), "in": num(us::inch(b.width)), "source": b.width_source.name()},
        "crush_mm": b.crush.iter().map(|c| num(c * 1000.0)).collect::<Vec<_>>(),
        "crush_in": b.crush.iter().map(|c| num(us::inch(*c))).collect::<Vec<_>>(),
        "slope": slope_json(t.slope),
        "stiffness": abg_json(t.stiffness),
        "kinetic_energy_J": num(t.kinetic_energy),
    })
}

/// A user's CSV (the NHTSA columns) parsed into tests for the fit.
fn fit_input(csv_text: &str) -> Result<(usize, Vec<FitTest>, Vec<Skipped>), Error> {
    let parsed = parse_tests(csv_text, Rules::USER)?;
    let tests = parsed
        .tests
        .iter()
        .map(|t| FitTest {
            label: if t.test_no.is_empty() {
                format!("line {}", t.line)
            } else {
                format!("test {}", t.test_no)
            },
            mass: t.mass,
            speed: t.speed,
            segment_widths: t.segment_widths.clone(),
            crush: t.crush.clone(),
        })
        .collect();
    Ok((parsed.rows, tests, parsed.skipped))
}

/// The readable report (or JSON text) of a least-squares fit of A and B to
/// the barrier tests in `csv_text` (the NHTSA file's columns; rows
/// validated by the same rules, skipped rows listed with their reasons).
pub fn fit_report(csv_text: &str, json: bool) -> Result<String, Error> {
    fit_report_with(csv_text, json, None)
}

/// The fit with the intercept free (`None`) or held at V_o = `intercept`
/// (m/s, at the tests' mean M/w; B alone fitted).
fn fit_of(tests: &[FitTest], intercept: Option<f64>) -> Result<Fit, Error> {
    Ok(match intercept {
        Some(v) => fit_with_intercept(tests, v)?,
        None => fit(tests)?,
    })
}

/// [`fit_report`] with the intercept free (`None`, the least-squares V_o)
/// or held at `Some(V_o)` (m/s): `crash stiffness --fit FILE [--intercept MPH]`.
/// With the intercept free, the report also gives the reading with V_o held
/// at the lookup's 5 mph, side by side, and why the two B differ.
pub fn fit_report_with(csv_text: &str, json: bool, intercept: Option<f64>) -> Result<String, Error> {
    if json {
        let v = fit_json_with(csv_text, intercept)?;
        return Ok(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n");
    }
    let (rows, tests, skipped) = fit_input(csv_text)?;
    let f = fit_of(&tests, intercept)?;
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    match intercept {
        None => line(format!(
            "Least-squares fit of Campbell's line (G = A²/2B) to {} barrier tests, residuals in test speed; V_o free",
            tests.len()
        )),
        Some(v) => line(format!(
            "Least-squares fit of Campbell's line (G = A²/2B) to {} barrier tests, residuals in test speed; \
             V_o held at {} mph (--intercept), B alone fitted",
            tests.len(),
            mph_text(v)
        )),
    }
    line(format!("  {}", abg_text(f.stiffness)));
    line(format!(
        "  at the tests' mean M/w = {} kg/m ({} lb/in): V_o {} mph ({} km/h), dV/dC {} mph/in ({} 1/s), A/B {} in",
        sig(f.mass_per_width, 4),
        sig(us::lb(f.mass_per_width) * crash_core::units::INCH, 3),
        sig(us::mph(f.intercept), 3),
        sig(us::kmh(f.intercept), 3),
        sig(us::mph_per_in(f.slope), 3),
        sig(f.slope, 3),
        sig(us::inch(f.stiffness.A / f.stiffness.B), 3),
    ));
    line(format!(
        "  R² {:.4}, rms residual {} mph ({} km/h), {} iterations",
        f.r_squared,
        sig(us::mph(f.rms_residual), 2),
        sig(us::kmh(f.rms_residual), 2),
        f.iterations
    ));
    if f.intercept_constrained {
        line("  note: the best fit needed V_o < 0 (A < 0); V_o = 0 was imposed (A = G = 0, B alone)".to_string());
    }
    line(format!(
        "  {:<14} {:>8} {:>8} {:>11} {:>12} {:>11} {:>10}",
        "test", "mass kg", "width mm", "speed mph", "C_e in", "fitted mph", "residual"
    ));
    for r in &f.residuals {
        line(format!(
            "  {:<14} {:>8.0} {:>8.0} {:>11.2} {:>12.2} {:>11.2} {:>+10.2}",
            r.label,
            r.mass,
            r.width * 1000.0,
            us::mph(r.speed),
            us::inch(r.equivalent_crush),
            us::mph(r.predicted),
            us::mph(r.residual)
        ));
    }
    if intercept.is_none() && !f.intercept_constrained {
        if let Ok(held) = fit_with_intercept(&tests, DEFAULT_INTERCEPT) {
            two_readings(&f, &held, lookup_reading(csv_text).as_ref(), &mut line);
        }
    }
    line("  For [vehicle.damage]:".to_string());
    let how = match intercept {
        None => format!("least-squares fit of {} barrier tests", tests.len()),
        Some(v) => format!("fit of {} barrier tests, V_o = {} mph", tests.len(), mph_text(v)),
    };
    let [bare, metric] = snippet_lines(f.stiffness, &how);
    line(format!("    {bare}"));
    line(format!("    {metric}"));
    line(fit_rows_line(rows, tests.len(), &skipped));
    for s in &skipped {
        line(format!("  skipped {}", skipped_text(s)));
    }
    Ok(out)
}

/// The free fit and the fit with V_o held at the lookup's 5 mph, side by
/// side, with why their B differ.
fn two_readings(free: &Fit, held: &Fit, lookup: Option<&Stiffness>, line: &mut impl FnMut(String)) {
    line("  The same tests read three ways:".to_string());
    line(format!(
        "  {:<46} {:>8} {:>8} {:>9} {:>7} {:>8}",
        "", "V_o mph", "A lb/in", "B lb/in²", "G lb", "rms mph"
    ));
    let row = |name: &str, v_o: f64, s: Stiffness, rms: Option<f64>| {
        let (a, b, g) = us::abg(s);
        format!(
            "  {:<46} {:>8} {:>8} {:>9} {:>7} {:>8}",
            name,
            sig(us::mph(v_o), 3),
            sig(a, 3),
            sig(b, 3),
            sig(g, 3),
            rms.map_or("—".to_string(), |r| sig(us::mph(r), 2))
        )
    };
    line(row(
        "one line, V_o free (this fit)",
        free.intercept,
        free.stiffness,
        Some(free.rms_residual),
    ));
    line(row(
        "one line, V_o held at 5 mph (--intercept 5)",
        held.intercept,
        held.stiffness,
        Some(held.rms_residual),
    ));
    if let Some(s) = lookup {
        line(row(
            "each test through 5 mph, mean (the lookup)",
            DEFAULT_INTERCEPT,
            *s,
            None,
        ));
    }
    line(
        "  Why B differs: B is the square of the line's slope (times √(M/w)). With V_o free the line through \
         the tests meets zero crush at the fitted V_o; held at 5 mph it must pass through 5 mph at zero crush \
         too, which tilts it; the lookup (crash stiffness QUERY) draws a line from 5 mph through each test \
         alone and averages their A and B. The three agree when the tests lie on a line through 5 mph; the \
         further the tests' own intercept is from 5 mph (and the lower their speeds), the more they differ. \
         Prefer the reading made with tests near the speeds of the case."
            .to_string(),
    );
}

/// The lookup's reading of a user's tests: each test's A and B with V_o =
/// 5 mph, their mean, G = A²/2B (as `crash stiffness QUERY` gives for the
/// NHTSA tests of one vehicle).
fn lookup_reading(csv_text: &str) -> Option<Stiffness> {
    let parsed = parse_tests(csv_text, Rules::USER).ok()?;
    let derived: Vec<DerivedTest> = parsed
        .tests
        .iter()
        .filter_map(|t| crate::derive::derive_test(t, DEFAULT_INTERCEPT).ok())
        .collect();
    Summary::of(&derived).map(|s| s.case_stiffness())
}

fn fit_rows_line(rows: usize, usable: usize, skipped: &[Skipped]) -> String {
    let counts = count_reasons(skipped);
    if counts.is_empty() {
        format!("Rows: {rows} read, {usable} usable, none skipped.")
    } else {
        format!(
            "Rows: {rows} read, {usable} usable, {} skipped ({}).",
            skipped.len(),
            counts_text(&counts)
        )
    }
}

/// The JSON equivalent of [`fit_report`].
pub fn fit_json(csv_text: &str) -> Result<Value, Error> {
    fit_json_with(csv_text, None)
}

/// The JSON equivalent of [`fit_report_with`]; `intercept_held` is the
/// V_o given, or null when it was fitted.
pub fn fit_json_with(csv_text: &str, intercept: Option<f64>) -> Result<Value, Error> {
    let (rows, tests, skipped) = fit_input(csv_text)?;
    let f: Fit = fit_of(&tests, intercept)?;
    let residuals: Vec<Value> = f
        .residuals
        .iter()
        .map(|r| {
            json!({
                "test": r.label,
                "mass_kg": num(r.mass),
                "width_mm": num(r.width * 1000.0),
                "speed": speed_json(r.speed),
                "equivalent_crush": {"in": num(us::inch(r.equivalent_crush)), "mm": num(r.equivalent_crush * 1000.0)},
                "fitted_speed": speed_json(r.predicted),
                "residual": speed_json(r.residual),
            })
        })
        .collect();
    let [bare, _] = snippet_lines(
        f.stiffness,
        &format!("least-squares fit of {} barrier tests", tests.len()),
    );
    Ok(json!({
        "stiffness": abg_json(f.stiffness),
        "intercept": speed_json(f.intercept),
        "slope": slope_json(f.slope),
        "mass_per_width_kg_per_m": num(f.mass_per_width),
        "r_squared": num(f.r_squared),
        "rms_residual": speed_json(f.rms_residual),
        "intercept_constrained": f.intercept_constrained,
        "intercept_held": intercept.map(speed_json),
        "iterations": f.iterations,
        "tests": residuals,
        "rows": rows,
        "usable_tests": tests.len(),
        "skipped_by_reason": counts_json(&count_reasons(&skipped)),
        "skipped": skipped.iter().map(skipped_json).collect::<Vec<_>>(),
        "case_snippet": bare,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crash_core::units::MPH;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(356.2, 3), "356");
        assert_eq!(sig(33.42, 3), "33.4");
        assert_eq!(sig(0.8731, 3), "0.873");
        assert_eq!(sig(1874.4, 3), "1874");
        assert_eq!(sig(61.27, 4), "61.27");
    }

    #[test]
    fn the_readable_report_of_a_vehicle() {
        let r = stiffness_report("honda civic 2003", &ReportOptions::default()).unwrap();
        assert!(
            r.starts_with("NHTSA full-width frontal barrier tests matching 'honda civic 2003'\n"),
            "{r}"
        );
        assert!(r.contains("2003 HONDA CIVIC: 4 usable tests"), "{r}");
        assert!(
            r.contains("# mean A and B of 4 NHTSA tests of the 2003 HONDA CIVIC, G = A²/2B, V_o = 5 mph"),
            "{r}"
        );
        assert!(r.contains("the snippet's G is A²/2B of the mean A and B"), "{r}");
        assert!(r.contains("stiffness = { vehicle = \"2003 HONDA CIVIC\" }"), "{r}");
        assert!(r.contains("mean of 4 (± sample standard deviation)"), "{r}");
        assert!(r.contains("lb/in² ("), "{r}");
        assert!(r.trim_end().ends_with("V_o = 5 mph assumed for every test."), "{r}");
        assert!(
            r.contains("NHTSA data: 1056 rows, 771 usable tests, 285 skipped (invalidated test 1;"),
            "{r}"
        );
    }

    #[test]
    fn the_snippet_pastes_into_a_case() {
        let d = Dataset::nhtsa(DEFAULT_INTERCEPT).unwrap();
        let v = d.resolve("honda civic 2003").unwrap();
        let snippet = case_snippet(&v).unwrap();
        assert!(snippet.starts_with("stiffness = { A = "), "{snippet}");
        // The bare numbers round to the case stiffness.
        let c = v.summary.unwrap().case_stiffness();
        let a = format!("A = {:.0},", us::a(c.A));
        assert!(snippet.contains(&a), "{snippet} vs {a}");
    }

    #[test]
    fn json_has_the_same_content() {
        let v = stiffness_json("chevy citation 80", &ReportOptions::default()).unwrap();
        assert_eq!(v["matches"][0]["vehicle"], "1980 CHEVROLET CITATION");
        let tests = v["vehicles"][0]["tests"].as_array().unwrap();
        let first = tests.iter().find(|t| t["test_no"] == "1").unwrap();
        let a = first["stiffness"]["A"]["lb/in"].as_f64().unwrap();
        assert!((a - 227.4).abs() < 0.1, "{a}");
        assert_eq!(v["data"]["rows"], 1056);
        assert_eq!(v["data"]["skipped_by_reason"]["no_crush"], 147);
        let usable = v["data"]["usable_tests"].as_u64().unwrap();
        let skipped: u64 = v["data"]["skipped_by_reason"]
            .as_object()
            .unwrap()
            .values()
            .map(|n| n.as_u64().unwrap())
            .sum();
        assert_eq!(usable + skipped, 1056);
        let text = stiffness_report(
            "chevy citation 80",
            &ReportOptions {
                json: true,
                ..ReportOptions::default()
            },
        )
        .unwrap();
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v);
    }

    #[test]
    fn another_intercept() {
        let opts = ReportOptions {
            intercept: 8.0 * MPH,
            ..ReportOptions::default()
        };
        let r = stiffness_report("honda civic 2003", &opts).unwrap();
        assert!(r.contains("G = A²/2B, V_o = 8 mph"), "{r}");
        assert!(r.contains("intercept = \"8 mph\""), "{r}");
        let bad = ReportOptions {
            intercept: -1.0,
            ..ReportOptions::default()
        };
        assert!(matches!(
            stiffness_report("civic", &bad),
            Err(Error::BadIntercept { .. })
        ));
    }

    #[test]
    fn unknown_vehicle() {
        let e = stiffness_report("xyz", &ReportOptions::default()).unwrap_err();
        assert!(e.to_string().starts_with("no vehicle matches 'xyz'; closest: "), "{e}");
    }

    /// A user's CSV of synthetic tests: A 302 lb/in, B 47 lb/in², three
    /// uniform crushes at 1500 kg over 1600 mm, and one bad row.
    fn user_csv() -> String {
        use crash_core::crush::crush_energy;
        let a = crash_core::stiffness::us::a(302.0);
        let b = crash_core::stiffness::us::b(47.0);
        let s = Stiffness {
            A: a,
            B: b,
            G: a * a / (2.0 * b),
        };
        let mut text =
            String::from("# my tests\ntest_no,mass_kg,speed_kmh,damage_width_mm,c1_mm,c2_mm,c3_mm,c4_mm,remark\n");
        for (i, c_mm) in [250.0, 400.0, 550.0].iter().enumerate() {
            let c = c_mm / 1000.0;
            let e = crush_energy(s, &crash_core::case::CrushProfile::new(vec![1.6], vec![c, c]).unwrap());
            let v_kmh = (2.0 * e / 1500.0).sqrt() * 3.6;
            text.push_str(&format!("{},1500,{v_kmh:.12},1600,{c_mm},{c_mm},,,ok\n", i + 1));
        }
        text.push_str("9,1500,50,1600,300,-5,300,300,bad\n");
        text
    }

    #[test]
    fn the_fit_report() {
        let r = fit_report(&user_csv(), false).unwrap();
        assert!(r.contains("to 3 barrier tests"), "{r}");
        assert!(r.contains("A 302 lb/in"), "{r}");
        assert!(r.contains("stiffness = { A = 302, B = 47.0, G = 970 }"), "{r}");
        assert!(
            r.contains("Rows: 4 read, 3 usable, 1 skipped (negative crush 1)."),
            "{r}"
        );
        assert!(r.contains("skipped line 6 (test 9): negative crush: c2_mm = -5"), "{r}");
        let j = fit_json(&user_csv()).unwrap();
        let a = j["stiffness"]["A"]["lb/in"].as_f64().unwrap();
        assert!((a - 302.0).abs() < 1e-3, "{a}");
        assert_eq!(j["skipped_by_reason"]["negative_crush"], 1);
        assert_eq!(j["rows"], 4);
        let e = fit_report(
            "mass_kg,speed_kmh,damage_width_mm,c1_mm,c2_mm\n1500,48,1600,300,300\n",
            false,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fit: needs at least 2 usable tests at different crush, found 1"
        );
    }
}
