//! The diagrams, as standalone SVG: the scene, the momentum diagram of the
//! paper's Figure 1c and each vehicle's crush profile. Each is drawn to
//! scale with equal units on both axes, labelled, with a legend, and
//! self-contained (no external references, no `url(…)`, no ids), so that
//! several can sit inline in one HTML page or be saved on their own.
//!
//! Directions follow SAE J670 as the case does: the scene's Y axis is 90°
//! clockwise from X, so X is drawn to the right and Y down, and a clockwise
//! angle is clockwise on the page. A vehicle's own diagram is drawn with its
//! front up and its right to the right, so its clock directions read as on
//! a clock face (12 ahead, 3 from the right).

mod charts;
mod crush;
mod momentum;
mod place;
mod scene;

pub(crate) use charts::{agreement_bar, histogram, tornado};
pub use charts::{histogram_svg, tornado_svg};
pub(crate) use place::Placer;
pub use place::{text_box, text_width, wrap, Rect, EM_WIDTH_BOLD};
pub use scene::scene_svg;
pub(crate) use scene::title_of as title_of_case;

use crash_core::case::{Case, Vehicle};
use crash_core::reconstruct::Reconstruction;
use std::fmt::Write;

/// Which diagram [`plot_svg`] draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plot {
    /// The scene at impact, with the approach and separation velocities and
    /// the run-out to rest.
    Scene,
    /// Momentum at impact and at separation, normalised to vehicle 1's mass
    /// (the paper's Figure 1c).
    Momentum,
    /// The crush profile of vehicle `i` (0 or 1): outline, depths,
    /// centroid, force line and its offset h.
    Crush(usize),
}

/// A standalone SVG rendered to PNG at `scale` × its size, with the
/// machine's fonts (the `png` feature).
///
/// Errors: the SVG cannot be parsed, or the image is empty or too large.
#[cfg(feature = "png")]
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // The diagrams ask for Helvetica or Arial, then sans-serif; map the
    // generic family to a sans face this machine has.
    let has = |name: &str| db.faces().any(|f| f.families.iter().any(|(n, _)| n == name));
    if let Some(name) = ["Liberation Sans", "DejaVu Sans", "Noto Sans", "Arial", "Helvetica"]
        .into_iter()
        .find(|n| has(n))
    {
        db.set_sans_serif_family(name);
    }
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| format!("the SVG does not parse: {e}"))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("the image would be empty or too large")?;
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("the image would be empty or too large")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| format!("cannot encode the PNG: {e}"))
}

/// One diagram as a standalone SVG document.
pub fn plot_svg(case: &Case, rec: &Reconstruction, which: Plot) -> String {
    plot_svg_surveyed(case, rec, which, &[None, None])
}

/// [`plot_svg`] with the scene drawn from the surveyed positions where the
/// case file gives them (`crash_case::load_case_with_scenes`).
pub fn plot_svg_surveyed(case: &Case, rec: &Reconstruction, which: Plot, surveyed: &Surveyed) -> String {
    standalone(&inline_svg(case, rec, which, surveyed))
}

/// One diagram as an `<svg>` element for an HTML page (no namespace
/// declaration: HTML needs none, and the page then names no URL at all).
pub(crate) fn inline_svg(case: &Case, rec: &Reconstruction, which: Plot, surveyed: &Surveyed) -> String {
    match which {
        Plot::Scene => scene::draw(case, rec, surveyed),
        Plot::Momentum => momentum::draw(case, rec),
        Plot::Crush(i) => crush::draw(case, rec, i.min(1)),
    }
}

/// Scene data as surveyed, per vehicle, when the caller has it (the case
/// holds only what was reduced from it).
pub type Surveyed = [Option<crash_core::scene::Scene>; 2];

/// An inline `<svg>` made a standalone document: the SVG namespace added.
pub(crate) fn standalone(svg: &str) -> String {
    match svg.strip_prefix("<svg ") {
        Some(rest) => {
            format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" {rest}")
        }
        None => svg.to_string(),
    }
}

/// Colours: vehicle 1, vehicle 2, the speed change, the damage branch.
pub(crate) const C1: &str = "#1f5fa8";
pub(crate) const C2: &str = "#c0501a";
pub(crate) const INK: &str = "#222222";
pub(crate) const DAMAGE: &str = "#2e7d32";
pub(crate) const GRID: &str = "#dddddd";
pub(crate) const MUTED: &str = "#777777";
pub(crate) const CRUSH_FILL: &str = "#f2b8a8";

/// The colour of vehicle i.
pub(crate) fn colour(i: usize) -> &'static str {
    if i == 0 {
        C1
    } else {
        C2
    }
}

/// The fill of vehicle i's outline.
pub(crate) fn fill_colour(i: usize) -> &'static str {
    if i == 0 {
        "#dbe6f3"
    } else {
        "#f6dfd3"
    }
}

/// A point on the page (px) or in the world (case units).
pub(crate) type P = (f64, f64);

/// Escape text for XML.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A line style.
#[derive(Clone, Copy)]
pub(crate) struct Pen {
    pub colour: &'static str,
    pub width: f64,
    pub dash: Option<&'static str>,
}

impl Pen {
    pub const fn solid(colour: &'static str, width: f64) -> Pen {
        Pen {
            colour,
            width,
            dash: None,
        }
    }
    pub const fn dashed(colour: &'static str, width: f64) -> Pen {
        Pen {
            colour,
            width,
            dash: Some("6 4"),
        }
    }
    pub const fn dotted(colour: &'static str, width: f64) -> Pen {
        Pen {
            colour,
            width,
            dash: Some("2 3"),
        }
    }
    /// The stroke attributes of an outline drawn with `pen`, or none.
    fn stroke(pen: Option<Pen>) -> String {
        pen.map_or_else(|| "stroke=\"none\"".into(), |p| p.attrs())
    }
    fn attrs(&self) -> String {
        let dash = self
            .dash
            .map(|d| format!(" stroke-dasharray=\"{d}\""))
            .unwrap_or_default();
        format!("stroke=\"{}\" stroke-width=\"{:.1}\"{dash}", self.colour, self.width)
    }
}

/// An SVG document being drawn, in page pixels.
pub(crate) struct Svg {
    pub w: f64,
    pub h: f64,
    body: String,
}

fn f(x: f64) -> String {
    let s = format!("{x:.1}");
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

impl Svg {
    pub fn new(w: f64, h: f64) -> Svg {
        Svg {
            w,
            h,
            body: String::new(),
        }
    }
    pub fn line(&mut self, a: P, b: P, pen: Pen) {
        let _ = writeln!(
            self.body,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {} stroke-linecap=\"round\"/>",
            f(a.0),
            f(a.1),
            f(b.0),
            f(b.1),
            pen.attrs()
        );
    }
    fn points(pts: &[P]) -> String {
        pts.iter()
            .map(|p| format!("{},{}", f(p.0), f(p.1)))
            .collect::<Vec<_>>()
            .join(" ")
    }
    pub fn polyline(&mut self, pts: &[P], pen: Pen) {
        let _ = writeln!(
            self.body,
            "<polyline points=\"{}\" fill=\"none\" {} stroke-linejoin=\"round\"/>",
            Self::points(pts),
            pen.attrs()
        );
    }
    pub fn polygon(&mut self, pts: &[P], pen: Option<Pen>, fill: &str, opacity: f64) {
        let stroke = Pen::stroke(pen);
        let _ = writeln!(
            self.body,
            "<polygon points=\"{}\" fill=\"{fill}\" fill-opacity=\"{opacity:.2}\" {stroke} stroke-linejoin=\"round\"/>",
            Self::points(pts),
        );
    }
    pub fn rect(&mut self, at: P, size: P, pen: Option<Pen>, fill: &str) {
        let place = [("x", at.0), ("y", at.1), ("width", size.0), ("height", size.1)];
        self.shape("rect", &place, pen, fill);
    }
    pub fn circle(&mut self, c: P, r: f64, pen: Option<Pen>, fill: &str) {
        self.shape("circle", &[("cx", c.0), ("cy", c.1), ("r", r)], pen, fill);
    }
    /// A filled shape `tag` placed by its attributes (px), outlined by `pen`.
    fn shape(&mut self, tag: &str, place: &[(&str, f64)], pen: Option<Pen>, fill: &str) {
        let place: Vec<String> = place.iter().map(|(k, v)| format!("{k}=\"{}\"", f(*v))).collect();
        let _ = writeln!(
            self.body,
            "<{tag} {} fill=\"{fill}\" {}/>",
            place.join(" "),
            Pen::stroke(pen)
        );
    }
    /// Text; `anchor` is start, middle or end.
    pub fn text(&mut self, at: P, s: &str, size: f64, anchor: &str, colour: &str) {
        self.text_with(at, s, size, anchor, colour, "");
    }
    /// A `<text>` element with more attributes `extra` (" a=\"…\"").
    fn text_with(&mut self, at: P, s: &str, size: f64, anchor: &str, colour: &str, extra: &str) {
        let _ = writeln!(
            self.body,
            "<text x=\"{}\" y=\"{}\" font-size=\"{size:.0}\" text-anchor=\"{anchor}\" fill=\"{colour}\"{extra}>{}</text>",
            f(at.0),
            f(at.1),
            esc(s)
        );
    }
    /// Bold text, made to fit between `at` and the right edge: the font
    /// shrinks (down to 11 px), then the end gives way to an ellipsis (the
    /// whole title is the document's `<title>`).
    pub fn title_text(&mut self, at: P, s: &str, size: f64) {
        let room = self.w - at.0 - 8.0;
        let width = |t: &str, size: f64| t.chars().count() as f64 * EM_WIDTH_BOLD * size;
        let size = if width(s, size) > room {
            (room / width(s, 1.0)).clamp(11.0_f64.min(size), size).floor()
        } else {
            size
        };
        let mut shown = s.to_string();
        if width(&shown, size) > room {
            let keep = ((room / (EM_WIDTH_BOLD * size)) as usize).saturating_sub(1);
            shown = s.chars().take(keep).collect::<String>().trim_end().to_string() + "…";
        }
        let _ = writeln!(
            self.body,
            "<text x=\"{}\" y=\"{}\" font-size=\"{size:.0}\" font-weight=\"bold\" fill=\"{INK}\">{}</text>",
            f(at.0),
            f(at.1),
            esc(&shown)
        );
    }
    /// Text with a white halo, readable over lines.
    pub fn label(&mut self, at: P, s: &str, size: f64, anchor: &str, colour: &str) {
        let halo = " stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\"";
        self.text_with(at, s, size, anchor, colour, halo);
    }
    /// A line with an arrowhead at `b` (drawn as a polygon: no markers).
    pub fn arrow(&mut self, a: P, b: P, pen: Pen) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        if len < 1e-6 {
            return;
        }
        let (ux, uy) = (dx / len, dy / len);
        let head = (4.0 + 2.5 * pen.width).min(0.5 * len);
        let half = 0.45 * head;
        let base = (b.0 - ux * head, b.1 - uy * head);
        self.line(a, base, pen);
        let tip = [
            b,
            (base.0 - uy * half, base.1 + ux * half),
            (base.0 + uy * half, base.1 - ux * half),
        ];
        self.polygon(&tip, None, pen.colour, 1.0);
    }
    /// A circular arc (centre, radius, from and to angles in page radians,
    /// clockwise on the page when `to > from`), with an arrowhead at its end.
    pub fn arc_arrow(&mut self, c: P, r: f64, from: f64, to: f64, pen: Pen) {
        let steps = 24;
        let pts: Vec<P> = (0..=steps)
            .map(|k| {
                let a = from + (to - from) * k as f64 / steps as f64;
                (c.0 + r * a.cos(), c.1 + r * a.sin())
            })
            .collect();
        let n = pts.len();
        self.polyline(&pts[..n - 1], pen);
        self.arrow(pts[n - 3], pts[n - 1], pen);
    }
    /// The mass-centre symbol: a circle with two opposite quadrants filled.
    pub fn mass_centre(&mut self, c: P, r: f64) {
        self.circle(c, r, Some(Pen::solid(INK, 1.3)), "#ffffff");
        let (x, y) = (f(c.0), f(c.1));
        let _ = writeln!(
            self.body,
            "<path d=\"M {x} {y} L {} {y} A {r:.1} {r:.1} 0 0 1 {x} {} Z M {x} {y} L {} {y} A {r:.1} {r:.1} 0 0 1 {x} {} Z\" fill=\"{INK}\"/>",
            f(c.0 + r),
            f(c.1 + r),
            f(c.0 - r),
            f(c.1 - r)
        );
    }
    /// The finished document, with a title for screen readers.
    pub fn finish(self, title: &str) -> String {
        format!(
            "<svg width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"Helvetica, Arial, sans-serif\" role=\"img\">\n<title>{}</title>\n<rect x=\"0\" y=\"0\" width=\"{w:.0}\" height=\"{h:.0}\" fill=\"#ffffff\"/>\n{}</svg>\n",
            esc(title),
            self.body,
            w = self.w,
            h = self.h
        )
    }
}

/// The bounds of a set of world points.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub min: P,
    pub max: P,
}

impl Bounds {
    pub fn of(points: &[P]) -> Bounds {
        let mut b = Bounds {
            min: (f64::INFINITY, f64::INFINITY),
            max: (f64::NEG_INFINITY, f64::NEG_INFINITY),
        };
        for p in points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
            b.min = (b.min.0.min(p.0), b.min.1.min(p.1));
            b.max = (b.max.0.max(p.0), b.max.1.max(p.1));
        }
        if !b.min.0.is_finite() {
            b = Bounds {
                min: (-1.0, -1.0),
                max: (1.0, 1.0),
            };
        }
        b
    }
    /// Grown by a fraction of the larger side on every side (at least `min`).
    pub fn pad(self, fraction: f64, min: f64) -> Bounds {
        let span = (self.max.0 - self.min.0).max(self.max.1 - self.min.1);
        let d = (fraction * span).max(min);
        Bounds {
            min: (self.min.0 - d, self.min.1 - d),
            max: (self.max.0 + d, self.max.1 + d),
        }
    }
}

/// World (X right, Y down) to page, with one scale on both axes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    /// Pixels per world unit.
    pub scale: f64,
    /// The world bounds shown.
    pub world: Bounds,
    /// The plot area on the page: left, top, width, height.
    pub area: (f64, f64, f64, f64),
}

impl Frame {
    /// A frame showing `world` in a plot area `width` wide, its height
    /// following the world's aspect within [min_h, max_h] (the width shrinks
    /// when the height is capped), at (left, top).
    pub fn fit(world: Bounds, left: f64, top: f64, width: f64, min_h: f64, max_h: f64) -> Frame {
        let (ww, wh) = (world.max.0 - world.min.0, world.max.1 - world.min.1);
        let mut scale = width / ww;
        let mut h = wh * scale;
        let mut world = world;
        if h > max_h {
            scale = max_h / wh;
            h = max_h;
            // Widen the world to fill the width.
            let extra = (width / scale - ww) / 2.0;
            world.min.0 -= extra;
            world.max.0 += extra;
        } else if h < min_h {
            let extra = (min_h / scale - wh) / 2.0;
            world.min.1 -= extra;
            world.max.1 += extra;
            h = min_h;
        }
        Frame {
            scale,
            world,
            area: (left, top, width, h),
        }
    }
    pub fn map(&self, p: P) -> P {
        (
            self.area.0 + (p.0 - self.world.min.0) * self.scale,
            self.area.1 + (p.1 - self.world.min.1) * self.scale,
        )
    }
    pub fn bottom(&self) -> f64 {
        self.area.1 + self.area.3
    }
}

/// A tick spacing of 1, 2 or 5 × 10ⁿ giving about `count` ticks over `span`.
pub(crate) fn nice_step(span: f64, count: f64) -> f64 {
    let raw = (span / count).max(1e-12);
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let m = if r < 1.5 {
        1.0
    } else if r < 3.5 {
        2.0
    } else if r < 7.5 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// A tick label: no "-0", no needless decimals.
pub(crate) fn tick(v: f64, step: f64) -> String {
    let d = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        "0".into()
    } else {
        s.replace('-', "−")
    }
}

/// The frame's border, grid, ticks and axis titles. `y_values` maps a world
/// Y to the number printed (e.g. −Y for a vehicle's forward axis).
pub(crate) fn axes(svg: &mut Svg, fr: &Frame, x_title: &str, y_title: &str, y_values: fn(f64) -> f64) {
    let (l, t, w, h) = fr.area;
    let b = fr.world;
    let span = (b.max.0 - b.min.0).max(b.max.1 - b.min.1);
    let step = nice_step(span, 8.0);
    let mut x = (b.min.0 / step).ceil() * step;
    while x <= b.max.0 + 1e-9 {
        let (px, _) = fr.map((x, 0.0));
        svg.line((px, t), (px, t + h), Pen::solid(GRID, 0.7));
        svg.line((px, t + h), (px, t + h + 4.0), Pen::solid(INK, 1.0));
        svg.text((px, t + h + 16.0), &tick(x, step), 11.0, "middle", INK);
        x += step;
    }
    let mut y = (b.min.1 / step).ceil() * step;
    while y <= b.max.1 + 1e-9 {
        let (_, py) = fr.map((0.0, y));
        svg.line((l, py), (l + w, py), Pen::solid(GRID, 0.7));
        svg.line((l - 4.0, py), (l, py), Pen::solid(INK, 1.0));
        svg.text((l - 7.0, py + 4.0), &tick(y_values(y), step), 11.0, "end", INK);
        y += step;
    }
    svg.rect((l, t), (w, h), Some(Pen::solid(INK, 1.0)), "none");
    svg.text((l + w / 2.0, t + h + 32.0), x_title, 12.0, "middle", INK);
    let _ = writeln!(
        svg.body,
        "<text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\" fill=\"{INK}\" transform=\"rotate(-90 {} {})\">{}</text>",
        f(l - 40.0),
        f(t + h / 2.0),
        f(l - 40.0),
        f(t + h / 2.0),
        esc(y_title)
    );
}

/// One legend entry: a line of a pen (an arrow when `arrow`), a filled
/// swatch, or a marker, then its text.
pub(crate) enum Key {
    Line(Pen, bool),
    Fill(&'static str, &'static str),
    Dot(&'static str),
}

impl Key {
    /// The entry's symbol, 26 px wide, from (x, y) on its centre line.
    pub fn draw(&self, svg: &mut Svg, (x, y): P) {
        match self {
            Key::Line(pen, true) => svg.arrow((x, y), (x + 26.0, y), *pen),
            Key::Line(pen, false) => svg.line((x, y), (x + 26.0, y), *pen),
            Key::Fill(fill, stroke) => svg.rect((x, y - 6.0), (26.0, 12.0), Some(Pen::solid(stroke, 1.0)), fill),
            Key::Dot(c) => svg.circle((x + 13.0, y), 4.0, Some(Pen::solid(c, 1.5)), "#ffffff"),
        }
    }
}

/// A legend in rows of two columns from (left, top); returns its height.
pub(crate) fn legend(svg: &mut Svg, left: f64, top: f64, width: f64, items: &[(Key, String)]) -> f64 {
    let col = width / 2.0;
    let row = 18.0;
    for (k, (key, text)) in items.iter().enumerate() {
        let x = left + col * (k % 2) as f64;
        let y = top + row * (k / 2) as f64;
        key.draw(svg, (x, y));
        svg.text((x + 34.0, y + 4.0), text, 11.5, "start", INK);
    }
    row * items.len().div_ceil(2) as f64
}

/// A vehicle's outline in body axes (x forward, y right, from the mass
/// centre): the length and width of the case, the mass centre a + front
/// overhang behind the front face, the front corners rounded off.
pub(crate) fn outline(v: &Vehicle) -> Vec<P> {
    let (xf, xr) = (v.front_face_x(), v.rear_face_x());
    let hw = 0.5 * v.body.width;
    let c = 0.12 * v.body.width; // corner round-off
    vec![
        (xf, -hw + c),
        (xf, hw - c),
        (xf - c * 0.4, hw - c * 0.2),
        (xf - c, hw),
        (xr + c * 0.5, hw),
        (xr, hw - c * 0.5),
        (xr, -hw + c * 0.5),
        (xr + c * 0.5, -hw),
        (xf - c, -hw),
        (xf - c * 0.4, -hw + c * 0.2),
    ]
}

/// The windscreen line of an outline: shows which end is the front.
pub(crate) fn windscreen(v: &Vehicle) -> [P; 2] {
    let x = v.body.front_axle - 0.1 * v.body.length;
    let hw = 0.42 * v.body.width;
    [(x, -hw), (x, hw)]
}

/// Body axes to the scene: rotate by the heading ψ and place at `at`.
pub(crate) fn to_scene(p: P, heading: f64, at: P) -> P {
    let (s, c) = heading.sin_cos();
    (at.0 + p.0 * c - p.1 * s, at.1 + p.0 * s + p.1 * c)
}

/// A point on a damaged face, u along the face (clockwise from the damage
/// centre) and c inward from the undamaged surface, in body axes: the
/// core's mapping, `crash_core::crush::face_to_body`.
pub(crate) fn face_point(v: &Vehicle, face: crash_core::case::Face, offset: f64, u: f64, c: f64) -> P {
    crash_core::crush::face_to_body(v, face, offset, (u, c))
}

/// The crushed contour of one profile in body axes: the undamaged ends,
/// then each crush point pushed in by its depth.
pub(crate) fn crushed_contour(
    v: &Vehicle,
    face: crash_core::case::Face,
    offset: f64,
    widths: &[f64],
    crush: &[f64],
) -> (Vec<P>, Vec<P>) {
    let total: f64 = widths.iter().sum();
    let mut u = -0.5 * total;
    let mut surface = Vec::with_capacity(crush.len());
    let mut inner = Vec::with_capacity(crush.len());
    for (j, c) in crush.iter().enumerate() {
        surface.push(face_point(v, face, offset, u, 0.0));
        inner.push(face_point(v, face, offset, u, *c));
        if let Some(w) = widths.get(j) {
            u += w;
        }
    }
    (surface, inner)
}

/// "2:10 o'clock" from a PDOF (rad), as the text report writes it.
pub(crate) fn clock_words(pdof: f64) -> String {
    crate::quantities::clock_words(pdof)
}

/// A small clock face at `c` (page), 12 up: an arrow from the PDOF's
/// direction toward the centre shows where the force comes from.
pub(crate) fn clock_face(svg: &mut Svg, c: P, r: f64, pdof: f64, colour: &'static str) {
    svg.circle(c, r, Some(Pen::solid(INK, 1.0)), "#ffffff");
    for h in 1..=12 {
        let a = (h as f64 * 30.0 - 90.0).to_radians();
        let (o, i) = (r, if h % 3 == 0 { r * 0.8 } else { r * 0.88 });
        svg.line(
            (c.0 + o * a.cos(), c.1 + o * a.sin()),
            (c.0 + i * a.cos(), c.1 + i * a.sin()),
            Pen::solid(INK, 1.0),
        );
        if h % 3 == 0 {
            let t = r * 0.62;
            svg.text(
                (c.0 + t * a.cos(), c.1 + t * a.sin() + 4.0),
                &h.to_string(),
                10.0,
                "middle",
                INK,
            );
        }
    }
    svg.arrow(
        on_clock(c, 1.3 * r, pdof),
        on_clock(c, 0.15 * r, pdof),
        Pen::solid(colour, 2.5),
    );
}

/// The point at radius r from c in the direction of a PDOF on a clock face
/// drawn 12 up: page angle PDOF − 90° (0° up, 90° to the right).
pub(crate) fn on_clock(c: P, r: f64, pdof: f64) -> P {
    let a = pdof - std::f64::consts::FRAC_PI_2;
    (c.0 + r * a.cos(), c.1 + r * a.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn near(a: P, b: P) -> bool {
        (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9
    }

    #[test]
    fn clockwise_angles_are_clockwise_on_the_page() {
        // SAE: Y is 90° clockwise from X; X right, Y down on the page. A
        // heading of 90° points the vehicle's front along +Y (down), and
        // its right side (body y) at heading 0 is +Y too.
        assert!(near(to_scene((1.0, 0.0), 90f64.to_radians(), (0.0, 0.0)), (0.0, 1.0)));
        assert!(near(to_scene((0.0, 1.0), 0.0, (0.0, 0.0)), (0.0, 1.0)));
        // A heading of 30° is 30° clockwise from X on the page (y down).
        let p = to_scene((1.0, 0.0), 30f64.to_radians(), (0.0, 0.0));
        assert!(p.0 > 0.0 && p.1 > 0.0);
    }

    #[test]
    fn pdof_clock_points() {
        // 12 o'clock (0°) is up, 3 o'clock (90°, from the right) is right,
        // 6 (180°) down, 9 (−90°) left, on a clock drawn 12 up.
        let c = (0.0, 0.0);
        assert!(near(on_clock(c, 1.0, 0.0), (0.0, -1.0)));
        assert!(near(on_clock(c, 1.0, 90f64.to_radians()), (1.0, 0.0)));
        assert!(near(on_clock(c, 1.0, 180f64.to_radians()), (0.0, 1.0)));
        assert!(near(on_clock(c, 1.0, -90f64.to_radians()), (-1.0, 0.0)));
    }

    #[test]
    fn outline_places_the_mass_centre_a_plus_overhang_behind_the_front() {
        let case = crash_case_free_vehicle();
        let o = outline(&case);
        let front = o.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let rear = o.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        assert!((front - (case.body.front_axle + case.body.front_overhang)).abs() < 1e-12);
        assert!((front - rear - case.body.length).abs() < 1e-12);
        let half = o.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        assert!((2.0 * half - case.body.width).abs() < 1e-12);
    }

    /// A vehicle with round numbers (m).
    fn crash_case_free_vehicle() -> Vehicle {
        let body = crash_core::case::Body {
            mass: 1500.0,
            front_axle: 1.1,
            rear_axle: 1.6,
            yaw_radius: 1.3,
            length: 4.6,
            width: 1.8,
            front_overhang: 0.9,
        };
        Vehicle::new("test", body, 0.0)
    }
}
