//! The diagrams as standalone SVG, pinned as snapshots for two examples,
//! and well formed for every example.

mod common;

use common::{load, EXAMPLES};
use crash_report::{plot_svg, Plot};

const PLOTS: [(Plot, &str); 4] = [
    (Plot::Scene, "scene"),
    (Plot::Momentum, "momentum"),
    (Plot::Crush(0), "crush-1"),
    (Plot::Crush(1), "crush-2"),
];

fn well_formed(svg: &str, what: &str) {
    assert!(svg.starts_with("<?xml"), "{what}");
    assert!(svg.contains("<svg xmlns=\"http://www.w3.org/2000/svg\""), "{what}");
    assert_eq!(svg.matches("<svg").count(), svg.matches("</svg>").count(), "{what}");
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count(), "{what}");
    for bad in ["NaN", "inf", "url(", "href"] {
        assert!(!svg.contains(bad), "{what}: contains {bad}");
    }
    // Only the namespace names a URL.
    assert_eq!(svg.matches("http").count(), 1, "{what}");
}

#[test]
fn every_diagram_is_well_formed() {
    for name in EXAMPLES {
        let (case, rec) = load(name, None);
        for (plot, tag) in PLOTS {
            well_formed(&plot_svg(&case, &rec, plot), &format!("{name} {tag}"));
        }
    }
}

#[test]
fn intersection_diagrams() {
    let (case, rec) = load("intersection", None);
    for (plot, tag) in PLOTS {
        insta::assert_snapshot!(format!("intersection-{tag}"), plot_svg(&case, &rec, plot));
    }
}

#[test]
fn corner_impact_diagrams() {
    let (case, rec) = load("corner-impact", None);
    for (plot, tag) in PLOTS {
        insta::assert_snapshot!(format!("corner-impact-{tag}"), plot_svg(&case, &rec, plot));
    }
}

/// A `<text>` of a diagram: its estimated box (as the label placement
/// estimates it: font size × character count) and its content.
struct TextItem {
    rect: crash_report::svg::Rect,
    text: String,
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// Every `<text>` element (one a line, as the diagrams write them).
fn texts(svg: &str) -> Vec<TextItem> {
    use crash_report::svg::{text_box, Rect, EM_WIDTH_BOLD};
    let mut out = Vec::new();
    for line in svg.lines().filter(|l| l.starts_with("<text ")) {
        let (open, rest) = line.split_once('>').expect("a text element");
        let content = rest.strip_suffix("</text>").expect("one text a line");
        let text = content
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&amp;", "&");
        let num = |k: &str| attr(open, k).map(|v| v.parse::<f64>().expect("a number"));
        let (x, y, size) = (num("x").unwrap(), num("y").unwrap(), num("font-size").unwrap());
        let anchor = attr(open, "text-anchor").unwrap_or("start");
        let mut rect = text_box((x, y), &text, size, anchor);
        if attr(open, "font-weight") == Some("bold") {
            let w = text.chars().count() as f64 * EM_WIDTH_BOLD * size;
            rect.x1 = rect.x0 + w;
        }
        if attr(open, "transform").is_some_and(|t| t.starts_with("rotate(-90")) {
            // Turned a quarter about (x, y): the box turns with it.
            rect = Rect {
                x0: x - (y - rect.y0),
                y0: y - (rect.x1 - x),
                x1: x + (rect.y1 - y),
                y1: y + (x - rect.x0),
            };
        }
        out.push(TextItem { rect, text });
    }
    out
}

/// The canvas size of a standalone diagram.
fn canvas(svg: &str) -> (f64, f64) {
    let open = svg.lines().find(|l| l.starts_with("<svg ")).expect("an svg element");
    let n = |k| attr(open, k).unwrap().parse::<f64>().unwrap();
    (n("width"), n("height"))
}

/// Every case file of `examples/`, by name.
fn all_examples() -> Vec<String> {
    let dir = format!("{}/../../examples", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".toml").map(str::to_string))
        .collect();
    names.sort();
    assert!(names.len() >= 12, "{names:?}");
    names
}

/// The diagram's texts overlap nowhere and stay on the canvas.
fn texts_are_clear(svg: &str, what: &str) {
    let (w, h) = canvas(svg);
    let items = texts(svg);
    assert!(!items.is_empty(), "{what}");
    for t in &items {
        let r = t.rect;
        assert!(
            r.x0 >= 0.0 && r.y0 >= 0.0 && r.x1 <= w && r.y1 <= h,
            "{what}: {:?} runs past the canvas ({w} × {h}): {r:?}",
            t.text
        );
    }
    for (k, a) in items.iter().enumerate() {
        for b in &items[k + 1..] {
            assert!(
                !a.rect.overlaps(&b.rect),
                "{what}: {:?} {:?} overlaps {:?} {:?}",
                a.text,
                a.rect,
                b.text,
                b.rect
            );
        }
    }
}

#[test]
fn no_scene_label_overlaps_another_or_leaves_the_canvas() {
    for name in all_examples() {
        let (case, rec) = load(&name, None);
        texts_are_clear(&plot_svg(&case, &rec, Plot::Scene), &format!("{name} scene"));
    }
}

#[test]
fn no_crush_label_overlaps_another_or_leaves_the_canvas() {
    for name in all_examples() {
        let (case, rec) = load(&name, None);
        for i in 0..2 {
            texts_are_clear(
                &plot_svg(&case, &rec, Plot::Crush(i)),
                &format!("{name} crush {}", i + 1),
            );
        }
    }
}

#[test]
fn the_box_estimate_catches_an_overlap() {
    let svg = "<svg width=\"200\" height=\"100\">\n<text x=\"10\" y=\"20\" font-size=\"12\" text-anchor=\"start\" fill=\"#000\">U_o1 25.2 mph</text>\n<text x=\"40\" y=\"24\" font-size=\"12\" text-anchor=\"start\" fill=\"#000\">Sedan</text>\n</svg>\n";
    let items = texts(svg);
    assert!(items[0].rect.overlaps(&items[1].rect));
    assert_eq!(canvas(svg), (200.0, 100.0));
}
