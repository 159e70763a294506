//! The momentum diagram of the paper's Figure 1c: momentum at impact
//! (O → I → A) and at separation (O → S → A), normalised to vehicle 1's
//! mass so that vehicle 2's vectors are R = M2/M1 times its velocities; the
//! mutual speed change I → S lies along the principal force.

use super::scene::title_of;
use super::*;
use crate::text::show;
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::{Dimension, LengthKind};
use crash_outputs::Out;

fn dir(a: f64) -> P {
    (a.cos(), a.sin())
}

fn add(a: P, b: P) -> P {
    (a.0 + b.0, a.1 + b.1)
}

fn scale(a: P, k: f64) -> P {
    (a.0 * k, a.1 * k)
}

/// A panel saying why there is no diagram.
pub(crate) fn message(title: &str, lines: &[&str]) -> String {
    let mut svg = Svg::new(760.0, 80.0 + 18.0 * lines.len() as f64);
    svg.title_text((20.0, 28.0), title, 15.0);
    for (k, l) in lines.iter().enumerate() {
        svg.text((20.0, 56.0 + 18.0 * k as f64), l, 12.0, "start", MUTED);
    }
    svg.finish(title)
}

/// The momentum diagram as an inline `<svg>`.
pub(crate) fn draw(case: &Case, rec: &Reconstruction) -> String {
    let title = format!("Momentum diagram (Figure 1c) — {}", title_of(case));
    let Some(d) = Diagram::new(case, rec) else {
        return message(
            &title,
            &[
                "No momentum diagram: it needs each vehicle's impact speed and its separation speed and course.",
                "This case has no separation velocities (no site data), or neither solution gave the impact speeds.",
            ],
        );
    };
    let items = d.legend_items();
    let rows = items.len().div_ceil(2) as f64;
    let total_h = (d.fr.bottom() + 50.0 + 18.0 * rows + 44.0).max(TOP + 420.0);
    let mut svg = Svg::new(d.side + 240.0, total_h);
    svg.title_text((LEFT, 24.0), &title, 15.0);
    let sub = if d.fixed.is_some() {
        format!("The vehicle's own velocities ({}): a fixed object takes no momentum. X right, Y down (90° clockwise from X).", d.unit)
    } else {
        format!(
            "Velocities × mass / M1 ({}), R = M2/M1 = {:.3}. X right, Y down (90° clockwise from X), as the scene.",
            d.unit, d.ratio
        )
    };
    svg.text((LEFT, 42.0), &sub, 11.5, "start", MUTED);
    axes(
        &mut svg,
        &d.fr,
        &format!("X component ({})", d.unit),
        &format!("Y component ({})", d.unit),
        |y| y,
    );
    d.vectors(&mut svg);
    d.angle(&mut svg);
    d.labels(&mut svg);
    d.clocks(&mut svg);
    let ly = d.fr.bottom() + 50.0;
    let h = legend(&mut svg, LEFT, ly, WIDTH + 180.0, &items);
    svg.text(
        (LEFT, ly + h + 10.0),
        "The momentum at separation (O→S→A) equals that at impact (O→I→A); I→S is along the principal force on vehicle 1.",
        11.0,
        "start",
        MUTED,
    );
    svg.finish(&title)
}

const LEFT: f64 = 64.0;
const TOP: f64 = 64.0;
const WIDTH: f64 = 520.0;
const ORIGIN: P = (0.0, 0.0);

/// The momentum polygon of Figure 1c, in case speed units normalised to
/// vehicle 1's mass, and its frame.
struct Diagram<'a> {
    case: &'a Case,
    rec: &'a Reconstruction,
    o: Out,
    unit: &'static str,
    fixed: Option<usize>,
    movers: Vec<usize>,
    /// The first moving vehicle, whose vectors start at O.
    lead: usize,
    /// The approach speeds are the momentum solution's (else the damage
    /// solution's, 5.1).
    site: bool,
    approach: [Option<f64>; 2],
    /// R = M2/M1 (0 against a fixed object).
    ratio: f64,
    /// I, S, A at impact and A at separation.
    i_pt: P,
    s_pt: P,
    a_pt: P,
    a2_pt: P,
    /// The end of the damage branch's speed change of the lead vehicle, from I.
    damage_end: Option<P>,
    fr: Frame,
    /// Where the column of clocks and notes starts.
    side: f64,
}

impl<'a> Diagram<'a> {
    /// `None` without the impact and separation velocities of every mover.
    fn new(case: &'a Case, rec: &'a Reconstruction) -> Option<Diagram<'a>> {
        let o = Out(case.units);
        let sp = |si: f64| o.dim(si, Dimension::Speed);
        let vs = &case.vehicles;
        let fixed = vs.iter().position(|v| v.fixed);
        let movers: Vec<usize> = (0..2).filter(|&i| Some(i) != fixed).collect();
        // Approach speeds: the momentum solution's, else the damage solution's.
        let site = movers.iter().all(|&i| rec.site.vehicles[i].impact_speed.is_some());
        let approach = [0, 1].map(|i| {
            if site {
                rec.site.vehicles[i].impact_speed
            } else {
                rec.damage.vehicles[i].impact_speed
            }
        });
        let ready = movers
            .iter()
            .all(|&i| approach[i].is_some() && rec.separation[i].speed.is_some() && rec.separation[i].course.is_some());
        if !ready {
            return None;
        }
        // Vehicle 1's mass normalises; against a fixed object the mover's own velocities.
        let ratio = if fixed.is_some() {
            0.0
        } else {
            vs[1].body.mass / vs[0].body.mass
        };
        let lead = movers[0];
        let w = |i: usize| if i == 0 || fixed.is_some() { 1.0 } else { ratio };
        let u_o = |i: usize| scale(dir(vs[i].approach_course), sp(approach[i].unwrap_or(0.0)) * w(i));
        let u_s = |i: usize| {
            scale(
                dir(rec.separation[i].course.unwrap_or(0.0)),
                sp(rec.separation[i].speed.unwrap_or(0.0)) * w(i),
            )
        };
        let (i_pt, s_pt) = (u_o(lead), u_s(lead));
        let (a_pt, a2_pt) = match fixed {
            None => (add(i_pt, u_o(1)), add(s_pt, u_s(1))),
            Some(_) => (i_pt, s_pt),
        };
        let damage_end = match (
            rec.damage.vehicles[lead].delta_v,
            rec.damage.vehicles[lead].delta_v_direction,
        ) {
            (Some(dv), Some(xi)) => Some(add(i_pt, scale(dir(vs[lead].approach_course + xi), sp(dv)))),
            _ => None,
        };
        let mut pts = vec![ORIGIN, i_pt, s_pt, a_pt, a2_pt];
        pts.extend(damage_end);
        let world = Bounds::of(&pts).pad(0.12, 2.0);
        Some(Diagram {
            case,
            rec,
            o,
            unit: o.display(Dimension::Speed),
            fixed,
            movers,
            lead,
            site,
            approach,
            ratio,
            i_pt,
            s_pt,
            a_pt,
            a2_pt,
            damage_end,
            fr: Frame::fit(world, LEFT, TOP, WIDTH, 320.0, 560.0),
            side: LEFT + WIDTH + 30.0,
        })
    }
    fn m(&self, p: P) -> P {
        self.fr.map(p)
    }
    /// A speed (m/s) in case units with its unit.
    fn val(&self, si: f64) -> String {
        show(Some(self.o.dim(si, Dimension::Speed)), 1, self.unit)
    }

    fn legend_items(&self) -> Vec<(Key, String)> {
        let k = self.lead + 1;
        let mut items: Vec<(Key, String)> = Vec::new();
        let approach_eq = if self.site { "2.1" } else { "5.1" };
        items.push((
            Key::Line(Pen::solid(colour(self.lead), 2.5), true),
            format!("O→I: U_o{k} at impact ({approach_eq})"),
        ));
        items.push((
            Key::Line(Pen::dashed(colour(self.lead), 2.0), true),
            format!("O→S: U_s{k} at separation"),
        ));
        if self.fixed.is_none() {
            items.push((Key::Line(Pen::solid(C2, 2.5), true), "I→A: R·U_o2 at impact".into()));
            items.push((
                Key::Line(Pen::dashed(C2, 2.0), true),
                "S→A: R·U_s2 at separation".into(),
            ));
        }
        items.push((
            Key::Line(Pen::solid(INK, 3.0), true),
            if self.fixed.is_none() {
                "I→S: speed change U_Δ1 = R·U_Δ2 (2.3)".into()
            } else {
                format!("I→S: speed change U_Δ{k}")
            },
        ));
        if self.damage_end.is_some() {
            items.push((
                Key::Line(Pen::dotted(DAMAGE, 2.2), true),
                format!("U'_Δ{k} from damage (4.6a), from I"),
            ));
        }
        items
    }

    /// The momentum vectors, the speed change, and the damage branch's
    /// speed change beside it (5 px to its left, so that both show).
    fn vectors(&self, svg: &mut Svg) {
        let (lead, i_pt, s_pt) = (self.lead, self.i_pt, self.s_pt);
        svg.arrow(self.m(ORIGIN), self.m(i_pt), Pen::solid(colour(lead), 2.5));
        svg.arrow(self.m(ORIGIN), self.m(s_pt), Pen::dashed(colour(lead), 2.0));
        if self.fixed.is_none() {
            svg.arrow(self.m(i_pt), self.m(self.a_pt), Pen::solid(C2, 2.5));
            svg.arrow(self.m(s_pt), self.m(self.a2_pt), Pen::dashed(C2, 2.0));
        }
        svg.arrow(self.m(i_pt), self.m(s_pt), Pen::solid(INK, 3.0));
        if let Some(e) = self.damage_end {
            let (a, b) = (self.m(i_pt), self.m(e));
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let l = dx.hypot(dy).max(1e-9);
            let off = (dy / l * 5.0, -dx / l * 5.0);
            svg.arrow(
                (a.0 + off.0, a.1 + off.1),
                (b.0 + off.0, b.1 + off.1),
                Pen::dotted(DAMAGE, 2.2),
            );
        }
    }

    /// The angle ξ_Δ at I, from the course produced beyond I to the speed change.
    fn angle(&self, svg: &mut Svg) {
        let Some(xi) = self.rec.site.vehicles[self.lead]
            .delta_v_direction
            .or(self.rec.damage.vehicles[self.lead].delta_v_direction)
        else {
            return;
        };
        let nu = self.case.vehicles[self.lead].approach_course;
        let c = self.m(self.i_pt);
        let radius = 30.0;
        let produced = add(c, scale(dir(nu), radius + 14.0));
        svg.line(c, produced, Pen::dotted(MUTED, 1.2));
        svg.arc_arrow(c, radius, nu, nu + xi, Pen::solid(MUTED, 1.2));
        let mid = nu + 0.5 * xi;
        svg.label(
            (
                c.0 + (radius + 30.0) * mid.cos(),
                c.1 + (radius + 22.0) * mid.sin() + 4.0,
            ),
            &format!("ξ_Δ{} {:.1}°", self.lead + 1, xi.to_degrees()),
            11.0,
            "middle",
            MUTED,
        );
    }

    /// A vector's label at its middle, on its left.
    fn mid_label(&self, svg: &mut Svg, a: P, b: P, text: &str, colour: &str) {
        let (pa, pb) = (self.m(a), self.m(b));
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let len = dx.hypot(dy);
        if len < 2.0 {
            return; // a zero vector (a stopped vehicle): nothing to label
        }
        let mid = (
            0.5 * (pa.0 + pb.0) + dy / len * 14.0,
            0.5 * (pa.1 + pb.1) - dx / len * 14.0 + 4.0,
        );
        svg.label(mid, text, 11.0, "middle", colour);
    }

    /// The points O, I, S, A and each vector's speed.
    fn labels(&self, svg: &mut Svg) {
        let lead = self.lead;
        let (i_pt, s_pt, a_pt) = (self.i_pt, self.s_pt, self.a_pt);
        let mut points = vec![(ORIGIN, "O"), (i_pt, "I"), (s_pt, "S")];
        if self.fixed.is_none() {
            points.push((a_pt, "A"));
        }
        for (p, name) in points {
            let q = self.m(p);
            svg.circle(q, 3.0, None, INK);
            svg.label((q.0 - 8.0, q.1 - 7.0), name, 13.0, "end", INK);
        }
        let k = lead + 1;
        let (uo, us) = (
            self.approach[lead].unwrap_or(0.0),
            self.rec.separation[lead].speed.unwrap_or(0.0),
        );
        self.mid_label(svg, ORIGIN, i_pt, &format!("U_o{k} {}", self.val(uo)), colour(lead));
        self.mid_label(svg, s_pt, ORIGIN, &format!("U_s{k} {}", self.val(us)), colour(lead));
        if self.fixed.is_none() {
            let (uo2, us2) = (
                self.approach[1].unwrap_or(0.0),
                self.rec.separation[1].speed.unwrap_or(0.0),
            );
            let ratio = self.ratio;
            self.mid_label(svg, i_pt, a_pt, &format!("R·U_o2 {}", self.val(ratio * uo2)), C2);
            self.mid_label(svg, self.a2_pt, s_pt, &format!("R·U_s2 {}", self.val(ratio * us2)), C2);
        }
        let dv = self.rec.site.vehicles[lead].delta_v.unwrap_or_else(|| {
            (s_pt.0 - i_pt.0).hypot(s_pt.1 - i_pt.1) * self.o.0.factor(Dimension::Speed, LengthKind::Vehicle)
        });
        self.mid_label(svg, s_pt, i_pt, &format!("U_Δ{k} {}", self.val(dv)), INK);
    }

    /// The PDOF of each vehicle, on clock faces in the side column.
    fn clocks(&self, svg: &mut Svg) {
        let side = self.side;
        let mut y = TOP + 10.0;
        svg.title_text((side, y), "PDOF (force from, body axes)", 12.0);
        y += 14.0;
        for &i in &self.movers {
            let (pdof, source) = match (self.rec.site.vehicles[i].pdof, self.rec.damage.vehicles[i].pdof) {
                (Some(p), _) => (p, "momentum (2.3)"),
                (None, Some(p)) => (p, "damage branch"),
                _ => continue,
            };
            clock_face(svg, (side + 48.0, y + 58.0), 36.0, pdof, colour(i));
            let name = format!("{} {}", i + 1, self.case.vehicles[i].name);
            svg.text((side + 100.0, y + 40.0), &name, 12.0, "start", colour(i));
            svg.text(
                (side + 100.0, y + 56.0),
                &format!("{:.0}°, {}", pdof.to_degrees(), clock_words(pdof)),
                11.5,
                "start",
                INK,
            );
            svg.text((side + 100.0, y + 72.0), source, 10.5, "start", MUTED);
            y += 130.0;
        }
        svg.text(
            (side, y + 4.0),
            "12 = dead ahead, 3 = from the right.",
            10.5,
            "start",
            MUTED,
        );
    }
}
