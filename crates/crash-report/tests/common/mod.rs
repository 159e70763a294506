//! Shared by the report's tests: the examples, loaded and reconstructed in
//! either mode, and a small evaluator for the substitutions of `explain`.
#![allow(dead_code)]

use crash_core::case::{Case, Mode};
use crash_core::reconstruct::{reconstruct, Reconstruction};

/// Every example case of the repository.
pub const EXAMPLES: &[&str] = &[
    "barrier",
    "corner-impact",
    "intersection",
    "no-crush-data",
    "oblique-front-to-side",
    "rear-axial",
    "scene-intersection",
    "scene-runout",
    "sideswipe",
    "stopped",
    "together",
];

pub fn example_path(name: &str) -> String {
    format!("{}/../../examples/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

pub fn example_text(name: &str) -> String {
    std::fs::read_to_string(example_path(name)).unwrap()
}

pub fn parse(text: &str) -> Case {
    crash_case::parse_case(text, crash_case::Format::Toml).unwrap_or_else(|e| panic!("{e}"))
}

/// An example in the given mode (None: its own), with its reconstruction.
pub fn load(name: &str, mode: Option<Mode>) -> (Case, Reconstruction) {
    let mut case = parse(&example_text(name));
    if let Some(m) = mode {
        case.mode = m;
    }
    let rec = reconstruct(&case);
    (case, rec)
}

/// The intersection example written in metric units (kg, m, km/h, N/m, N/m², N).
pub const METRIC_INTERSECTION: &str = include_str!("../fixtures/intersection-metric.toml");

// ---- a small evaluator for the substitutions ----

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Op(char),
    Open,
    Close,
    Comma,
    Root,
    Square,
    Cube,
    Degree,
    Func(String),
}

/// The token a character stands for on its own, if it does.
fn one_char(c: char) -> Option<Tok> {
    Some(match c {
        '+' => Tok::Op('+'),
        '−' | '-' => Tok::Op('-'),
        '×' | '*' | '·' => Tok::Op('*'),
        '/' => Tok::Op('/'),
        '(' | '[' | '{' => Tok::Open,
        ')' | ']' | '}' => Tok::Close,
        ',' => Tok::Comma,
        '√' => Tok::Root,
        '²' => Tok::Square,
        '³' => Tok::Cube,
        _ => return None,
    })
}

fn tokens(s: &str) -> Vec<Tok> {
    let cs: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        match c {
            ' ' => i += 1,
            '0'..='9' | '.' => {
                let start = i;
                while i < cs.len() && (cs[i].is_ascii_digit() || cs[i] == '.') {
                    i += 1;
                }
                let t: String = cs[start..i].iter().collect();
                out.push(Tok::Num(t.parse().unwrap_or_else(|_| panic!("bad number {t} in {s}"))));
            }
            c if one_char(c).is_some() => {
                out.extend(one_char(c));
                i += 1
            }
            '°' => {
                out.push(Tok::Degree);
                i += 1;
                // "°/s": a yaw rate, the same conversion to radians.
                if cs.get(i) == Some(&'/') && cs.get(i + 1) == Some(&'s') {
                    i += 2;
                }
            }
            c if c.is_ascii_alphabetic() => {
                let start = i;
                while i < cs.len() && (cs[i].is_ascii_alphanumeric()) {
                    i += 1;
                }
                out.push(Tok::Func(cs[start..i].iter().collect()));
            }
            other => panic!("unexpected {other:?} in substitution {s}"),
        }
    }
    out
}

struct Parser {
    t: Vec<Tok>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.at)
    }
    fn next(&mut self) -> Option<Tok> {
        let t = self.t.get(self.at).cloned();
        self.at += 1;
        t
    }
    fn list(&mut self) -> Vec<f64> {
        let mut v = vec![self.expr()];
        while self.peek() == Some(&Tok::Comma) {
            self.next();
            v.push(self.expr());
        }
        v
    }
    fn expr(&mut self) -> f64 {
        let mut x = self.term();
        loop {
            match self.peek() {
                Some(Tok::Op('+')) => {
                    self.next();
                    x += self.term();
                }
                Some(Tok::Op('-')) => {
                    self.next();
                    x -= self.term();
                }
                _ => return x,
            }
        }
    }
    fn starts_primary(&self) -> bool {
        matches!(
            self.peek(),
            Some(Tok::Num(_)) | Some(Tok::Open) | Some(Tok::Root) | Some(Tok::Func(_))
        )
    }
    fn term(&mut self) -> f64 {
        let mut x = self.unary();
        loop {
            match self.peek() {
                Some(Tok::Op('*')) => {
                    self.next();
                    x *= self.unary();
                }
                Some(Tok::Op('/')) => {
                    self.next();
                    x /= self.unary();
                }
                // Implicit multiplication: "17.5 sin(…)".
                _ if self.starts_primary() => x *= self.unary(),
                _ => return x,
            }
        }
    }
    fn unary(&mut self) -> f64 {
        if self.peek() == Some(&Tok::Op('-')) {
            self.next();
            return -self.unary();
        }
        self.postfix()
    }
    fn postfix(&mut self) -> f64 {
        let mut x = self.primary();
        loop {
            match self.peek() {
                Some(Tok::Square) => {
                    self.next();
                    x *= x;
                }
                Some(Tok::Cube) => {
                    self.next();
                    x = x * x * x;
                }
                Some(Tok::Degree) => {
                    self.next();
                    x = x.to_radians();
                }
                _ => return x,
            }
        }
    }
    fn primary(&mut self) -> f64 {
        match self.next() {
            Some(Tok::Num(x)) => x,
            Some(Tok::Open) => {
                let x = self.expr();
                assert_eq!(self.next(), Some(Tok::Close), "unbalanced brackets");
                x
            }
            Some(Tok::Root) => self.postfix().sqrt(),
            Some(Tok::Func(name)) => {
                assert_eq!(self.next(), Some(Tok::Open), "{name} without (");
                let args = self.list();
                assert_eq!(self.next(), Some(Tok::Close), "{name}(… unbalanced");
                // A function applied to a bracket may be followed by ² (sin(x)²).
                match (name.as_str(), args.as_slice()) {
                    ("sin", [x]) => x.sin(),
                    ("cos", [x]) => x.cos(),
                    ("tan", [x]) => x.tan(),
                    ("atan", [x]) => x.atan(),
                    ("atan2", [y, x]) => y.atan2(*x),
                    ("sqrt", [x]) => x.sqrt(),
                    ("abs", [x]) => x.abs(),
                    ("max", [a, b]) => a.max(*b),
                    ("min", [a, b]) => a.min(*b),
                    _ => panic!("unknown function {name}/{}", args.len()),
                }
            }
            other => panic!("unexpected {other:?} at token {}", self.at),
        }
    }
}

/// Evaluate a substitution: one value, or a comma-separated list.
/// Angles (°) and yaw rates (°/s) are converted to radians.
pub fn evaluate(s: &str) -> Vec<f64> {
    let mut p = Parser { t: tokens(s), at: 0 };
    let v = p.list();
    assert!(
        p.at >= p.t.len(),
        "trailing tokens in {s}: {:?}",
        &p.t[p.at.min(p.t.len())..]
    );
    v
}

/// The numbers of a printed result ("25.2 mph", "65° (2.2 o'clock)",
/// "1.6625, 0.4000") and whether they are angles or yaw rates.
pub fn printed(result: &str) -> (Vec<f64>, bool, bool) {
    let main = result.split(" (").next().unwrap_or(result);
    let angle = main.contains('°') && !main.contains("°/s");
    let yaw = main.contains("°/s");
    let values = main
        .split(", ")
        .map(|part| {
            let num: String = part
                .trim()
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == '−')
                .collect::<String>()
                .replace('−', "-");
            num.parse::<f64>()
                .unwrap_or_else(|_| panic!("no number in result {result:?}"))
        })
        .collect();
    (values, angle, yaw)
}

/// The unit of the last printed digit of a number written as in `result`.
pub fn last_digit(result: &str) -> Vec<f64> {
    let main = result.split(" (").next().unwrap_or(result);
    main.split(", ")
        .map(|part| {
            let num: String = part
                .trim()
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == '−')
                .collect();
            match num.split_once('.') {
                Some((_, d)) => 10f64.powi(-(d.len() as i32)),
                None => 1.0,
            }
        })
        .collect()
}
