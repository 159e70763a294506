//! One vehicle's crush profile: the outline from above (front up, right to
//! the right), the crush depths at their points, the crushed area and its
//! centroid, the force line through the centroid along the force direction
//! the damage branch used, and its offset h from the mass centre (4.5a).

use super::momentum::message;
use super::scene::title_of;
use super::*;
use crate::text::{decimals, show};
use crash_core::case::{Case, Damage, Face, Vehicle};
use crash_core::reconstruct::{DamageVehicle, Reconstruction};
use crash_core::units::Dimension;
use crash_outputs::Out;

/// Body axes (x forward, y right) to this diagram's world: y to the right,
/// x up (the world's Y grows downward, so Y = −x).
fn w(p: P) -> P {
    (p.1, -p.0)
}

/// The crush diagram of vehicle i as an inline `<svg>`.
pub(crate) fn draw(case: &Case, rec: &Reconstruction, i: usize) -> String {
    let v = &case.vehicles[i];
    let title = format!("Crush profile — vehicle {}: {} — {}", i + 1, v.name, title_of(case));
    let Some(d) = v.damage.as_ref().filter(|_| !v.fixed) else {
        return message(
            &title,
            &[if v.fixed {
                "A fixed object: no crush profile."
            } else {
                "No damage data for this vehicle."
            }],
        );
    };
    let p = Profile::new(case, rec, i, d);
    let mut svg = Svg::new(p.side + 300.0, (p.fr.bottom() + 60.0).max(TOP + 560.0));
    svg.title_text((LEFT, 24.0), &title, 15.0);
    svg.text(
        (LEFT, 42.0),
        &format!(
            "Seen from above, front up, to scale ({}); body axes from the mass centre, x forward, y right.",
            p.lu
        ),
        11.5,
        "start",
        MUTED,
    );
    axes(
        &mut svg,
        &p.fr,
        &format!("y, right ({})", p.lu),
        &format!("x, forward ({})", p.lu),
        |y| -y,
    );
    p.outline(&mut svg);
    let depths = p.crush(&mut svg);
    p.force(&mut svg);
    p.centroid(&mut svg);
    p.labels(&mut svg, &depths);
    let y = p.numbers(&mut svg);
    p.legend(&mut svg, y);
    svg.finish(&title)
}

const LEFT: f64 = 64.0;
const TOP: f64 = 64.0;

/// The line of the force through the crush centroid, in this diagram's
/// world: its ends, the centroid, the foot of the perpendicular from the
/// mass centre, and the PDOF it was drawn for.
struct ForceLine {
    start: P,
    centroid: P,
    end: P,
    foot: P,
}

/// A crush depth drawn, to label: its surface point and inner point (page),
/// the face's outward direction on the page, and the text.
struct Depth {
    at: P,
    inner: P,
    out: P,
    text: String,
}

/// One vehicle's damage, placed and framed.
struct Profile<'a> {
    i: usize,
    v: &'a Vehicle,
    r: &'a DamageVehicle,
    d: &'a Damage,
    o: Out,
    /// The case's length unit as the diagram writes it.
    lu: &'static str,
    /// The parts of the damage as the damage branch used them.
    parts: Vec<(Face, f64, Vec<f64>, Vec<f64>)>,
    /// The PDOF used (the damage branch's, else the momentum solution's).
    pdof: Option<f64>,
    force: Option<ForceLine>,
    fr: Frame,
    /// Where the column of numbers beside the drawing starts.
    side: f64,
}

impl<'a> Profile<'a> {
    fn new(case: &'a Case, rec: &'a Reconstruction, i: usize, d: &'a Damage) -> Profile<'a> {
        let (v, o) = (&case.vehicles[i], Out(case.units));
        let up = |p: P| (o.dim(p.0, Dimension::Length), o.dim(p.1, Dimension::Length));
        let mut parts = super::scene::crush_parts(case, rec, i);
        if parts.is_empty() {
            // No crush and none reconstructed: the damage width on the surface.
            parts.push((d.face, d.offset, vec![d.width()], vec![0.0, 0.0]));
        }
        let pdof = rec.damage.vehicles[i].pdof.or(rec.site.vehicles[i].pdof);
        // The force line: through the centroid along φ = PDOF − 180° (body axes).
        let force = pdof.zip(rec.damage.vehicles[i].crush_centroid).map(|(p, c)| {
            let phi = p - std::f64::consts::PI;
            let (dx, dy) = (phi.cos(), phi.sin());
            let c = up(c);
            let reach = o.dim(v.body.length, Dimension::Length) * 0.3;
            // The foot of the perpendicular from the mass centre.
            let along = c.0 * dx + c.1 * dy;
            ForceLine {
                start: w((c.0 - dx * reach, c.1 - dy * reach)),
                centroid: w(c),
                end: w((c.0 + dx * reach * 1.8, c.1 + dy * reach * 1.8)),
                foot: w((c.0 - along * dx, c.1 - along * dy)),
            }
        });
        let mut everything: Vec<P> = outline(v).into_iter().map(|p| w(up(p))).collect();
        everything.extend(force.iter().flat_map(|f| [f.start, f.end, f.foot]));
        let world = Bounds::of(&everything).pad(0.08, 1.0);
        let fr = Frame::fit(world, LEFT, TOP, 430.0, 300.0, 640.0);
        Profile {
            i,
            v,
            r: &rec.damage.vehicles[i],
            d,
            o,
            lu: o.display(Dimension::Length),
            parts,
            pdof,
            force,
            side: LEFT + fr.area.2 + 36.0,
            fr,
        }
    }
    /// A point in body axes (m) on the page.
    fn px(&self, p: P) -> P {
        let o = self.o;
        self.fr
            .map(w((o.dim(p.0, Dimension::Length), o.dim(p.1, Dimension::Length))))
    }
    /// A length as the side column writes it.
    fn len(&self, si: f64) -> String {
        let o = self.o;
        show(
            Some(o.dim(si, Dimension::Length)),
            decimals(Dimension::Length, o.0),
            self.lu,
        )
    }

    /// The vehicle from above, with its wheels at the axles.
    fn outline(&self, svg: &mut Svg) {
        let (v, i) = (self.v, self.i);
        let pts: Vec<P> = outline(v).into_iter().map(|p| self.px(p)).collect();
        svg.polygon(&pts, Some(Pen::solid(colour(i), 1.8)), fill_colour(i), 0.8);
        for x in [v.body.front_axle, -v.body.rear_axle] {
            for side_sign in [-1.0, 1.0] {
                let (wl, ww) = (0.12 * v.body.length, 0.1 * v.body.width);
                let y = side_sign * (0.5 * v.body.width - 0.8 * ww);
                let a = self.px((x + wl / 2.0, y - ww / 2.0));
                let b = self.px((x - wl / 2.0, y + ww / 2.0));
                svg.rect(
                    (a.0.min(b.0), a.1.min(b.1)),
                    ((a.0 - b.0).abs(), (a.1 - b.1).abs()),
                    None,
                    "#555555",
                );
            }
        }
    }

    /// The crushed area of each part, and each depth from the undamaged
    /// surface; returns the depths to label.
    fn crush(&self, svg: &mut Svg) -> Vec<Depth> {
        let mut point = 0;
        let mut depths = Vec::new();
        for (face, offset, widths, crush) in &self.parts {
            let (surface, inner) = crushed_contour(self.v, *face, *offset, widths, crush);
            let poly: Vec<P> = surface.iter().chain(inner.iter().rev()).map(|p| self.px(*p)).collect();
            svg.polygon(&poly, Some(Pen::solid("#b3412c", 1.2)), CRUSH_FILL, 0.9);
            let inner_px: Vec<P> = inner.iter().map(|p| self.px(*p)).collect();
            svg.polyline(&inner_px, Pen::solid("#b3412c", 2.0));
            // The world direction of the outward normal (page: y down).
            let normal = face.normal(); // outward, body axes
            let out_px = w((normal.cos(), normal.sin()));
            for (s, (q, c)) in surface.iter().zip(inner.iter().zip(crush.iter())) {
                point += 1;
                let (ps, pq) = (self.px(*s), self.px(*q));
                svg.line(ps, pq, Pen::solid("#7a2414", 1.0));
                svg.circle(ps, 2.0, None, "#7a2414");
                let text = format!("C{point} {}", tick(self.o.dim(*c, Dimension::Length), 0.1));
                depths.push(Depth {
                    at: ps,
                    inner: pq,
                    out: out_px,
                    text,
                });
            }
        }
        depths
    }

    /// The labels, placed clear of each other, of the force line and arrow,
    /// of h and of the marks: each depth outside its face (beside a side,
    /// above or below a front or rear), then the centroid inward of the
    /// face, then h on the far side of the mass centre from the foot.
    fn labels(&self, svg: &mut Svg, depths: &[Depth]) {
        let mut placer = Placer::inside(self.fr.area, 2.0);
        let cm = self.fr.map((0.0, 0.0));
        placer.block(Rect::around(cm, 16.0, 16.0));
        let centroid = self.r.crush_centroid.map(|c| self.px(c));
        if let Some(q) = centroid {
            placer.block(Rect::around(q, 12.0, 12.0));
        }
        let m = |p: P| self.fr.map(p);
        if let Some(f) = &self.force {
            placer.avoid_line(&[m(f.start), m(f.end)]);
            if self.r.lever_arm.is_some() {
                placer.avoid_line(&[cm, m(f.foot)]);
            }
        }
        for d in depths {
            placer.avoid_line(&[d.at, d.inner]);
        }
        for d in depths {
            let at = placer.place(d.at, 5.0, d.out, &d.text, 10.0);
            svg.label(at, &d.text, 10.0, "middle", "#7a2414");
        }
        if let Some(q) = centroid {
            let normal = self.d.face.normal();
            let n = w((normal.cos(), normal.sin()));
            let at = placer.place(q, 8.0, (-n.0, -n.1), "centroid", 10.5);
            svg.label(at, "centroid", 10.5, "middle", INK);
        }
        if let (Some(h), Some(f)) = (self.r.lever_arm, &self.force) {
            let pf = m(f.foot);
            let text = format!("h = {}", self.len(h));
            let at = placer.place(cm, 10.0, (cm.0 - pf.0, cm.1 - pf.1), &text, 12.0);
            svg.label(at, &text, 12.0, "middle", DAMAGE);
        }
    }

    /// The mass centre, the force line with the force arriving at the
    /// centroid, and its offset h.
    fn force(&self, svg: &mut Svg) {
        let cm = self.fr.map((0.0, 0.0));
        svg.mass_centre(cm, 7.0);
        let Some(f) = &self.force else { return };
        let m = |p: P| self.fr.map(p);
        svg.line(m(f.start), m(f.end), Pen::dashed(INK, 1.2));
        // The force on this vehicle, arriving at the centroid from the PDOF side.
        let (pa, pc) = (m(f.start), m(f.centroid));
        let from = (pc.0 + 0.9 * (pa.0 - pc.0), pc.1 + 0.9 * (pa.1 - pc.1));
        svg.arrow(from, pc, Pen::solid(INK, 3.0));
        if self.r.lever_arm.is_some() {
            let pf = m(f.foot);
            svg.line(cm, pf, Pen::solid(DAMAGE, 2.0));
            svg.circle(pf, 2.5, None, DAMAGE);
        }
    }

    /// The crush centroid (labelled with the others, in [`Profile::labels`]).
    fn centroid(&self, svg: &mut Svg) {
        let Some(c) = self.r.crush_centroid else { return };
        svg.circle(self.px(c), 5.0, Some(Pen::solid(INK, 1.5)), "#ffeb3b");
    }

    /// The side column: the face's numbers, then the PDOF on a clock face;
    /// returns where the column ends.
    fn numbers(&self, svg: &mut Svg) -> f64 {
        let (d, r, side) = (self.d, self.r, self.side);
        let mut y = TOP + 6.0;
        svg.title_text((side, y), &format!("{} face", capital(d.face.name())), 12.0);
        y += 18.0;
        let crush_list: Vec<String> = (self.parts.iter())
            .flat_map(|(_, _, _, c)| c.iter().map(|x| tick(self.o.dim(*x, Dimension::Length), 0.1)))
            .collect();
        let mut lines = vec![
            format!("C = {} {}", crush_list.join(", "), self.lu),
            format!("L = {}, D = {}", self.len(d.width()), self.len(d.offset)),
        ];
        if let Some(c) = &d.corner {
            lines.push(format!(
                "corner part on the {} face, L = {}",
                c.face.name(),
                self.len(c.width())
            ));
        }
        lines.extend(
            r.crush_centroid
                .map(|c| format!("centroid x = {}, y = {}", self.len(c.0), self.len(c.1))),
        );
        lines.extend(r.mean_crush.map(|cs| format!("C* = {} (3.3)", self.len(cs))));
        lines.extend(r.lever_arm.map(|h| format!("h = {} (4.5a)", self.len(h))));
        lines.extend(r.effective_mass_factor.map(|g| format!("γ = {g:.3} (4.5b)")));
        for line in lines {
            svg.text((side, y), &line, 11.5, "start", INK);
            y += 16.0;
        }
        let Some(p) = self.pdof else { return y };
        y += 8.0;
        svg.title_text((side, y), "PDOF used (force from)", 12.0);
        y += 16.0;
        svg.text(
            (side, y),
            &format!("{:.0}°, {}", p.to_degrees(), clock_words(p)),
            11.5,
            "start",
            INK,
        );
        y += 14.0;
        if let Some(s) = r.pdof_source {
            svg.text((side, y), crate::quantities::pdof_source_words(s), 10.5, "start", MUTED);
        }
        y += 16.0;
        clock_face(svg, (side + 70.0, y + 62.0), 48.0, p, colour(self.i));
        y + 140.0
    }

    /// The legend, one entry a line, from `y` down the side column.
    fn legend(&self, svg: &mut Svg, y: f64) {
        let items = [
            (Key::Fill(CRUSH_FILL, "#b3412c"), "crushed area, depths C_j"),
            (Key::Dot(INK), "mass centre (origin)"),
            (Key::Line(Pen::solid(INK, 3.0), true), "force on the vehicle"),
            (
                Key::Line(Pen::dashed(INK, 1.2), false),
                "force line through the centroid",
            ),
            (
                Key::Line(Pen::solid(DAMAGE, 2.0), false),
                "h, its offset from the mass centre",
            ),
        ];
        for (k, (key, text)) in items.iter().enumerate() {
            let yy = y + 18.0 * k as f64;
            key.draw(svg, (self.side, yy));
            svg.text((self.side + 34.0, yy + 4.0), text, 11.0, "start", INK);
        }
    }
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::w;

    #[test]
    fn front_up_right_to_the_right() {
        // Body forward (x) is up the page (world Y negative, Y down); body
        // right (y) is to the right: clockwise in the body is clockwise here.
        assert_eq!(w((1.0, 0.0)), (0.0, -1.0));
        assert_eq!(w((0.0, 1.0)), (1.0, -0.0));
    }
}
