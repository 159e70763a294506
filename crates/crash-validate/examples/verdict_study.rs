//! Exploration (temporary): the study's verdict section.
fn main() {
    let cases = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(120);
    let o = crash_validate::StudyOptions { cases, seed: 1, mc_samples: 0, ..Default::default() };
    let t = std::time::Instant::now();
    let s = crash_validate::validate(&o);
    let md = s.to_markdown();
    let i = md.find("Refine's verdict").unwrap_or(0);
    println!("{}", &md[i..]);
    eprintln!("{:.1} s", t.elapsed().as_secs_f64());
}
