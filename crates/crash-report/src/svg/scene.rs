//! The scene: the vehicles as outlines at impact (with their crush), the
//! approach and separation velocities, and the run-out to rest.
//!
//! With surveyed scene data the positions are the survey's. Without it, the
//! impact configuration is built from the courses: vehicle 1's mass centre
//! at the origin with its heading ψ_o = ν_o − β_o, vehicle 2 placed so that
//! the two crush centroids meet; each run-out is drawn straight along ν_s
//! for s_s (to the end of rotation) and s_f (to rest), the heading turning
//! by ψ_s (the case gives distances, not positions: the legend says so).

use super::*;
use crate::text::show;
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::scene::Pose;
use crash_core::units::Dimension;
use crash_outputs::Out;

/// The pen of the simulated run-out (its colour the vehicle's where drawn).
const SIMULATED: Pen = Pen::solid(INK, 1.0);

/// Velocity arrows show the distance covered in this time (s).
const ARROW_TIME: f64 = 0.5;

/// The scene as a standalone SVG document, with surveyed positions where given.
pub fn scene_svg(case: &Case, rec: &Reconstruction, surveyed: &Surveyed) -> String {
    standalone(&draw(case, rec, surveyed))
}

/// Where one vehicle was, in the scene frame (m).
struct Placed {
    impact: Pose,
    separation: Pose,
    end_of_rotation: Option<Pose>,
    rest: Option<Pose>,
    /// The mass centre's path from separation to rest.
    path: Vec<P>,
    approach_point: Option<P>,
    /// The run-out simulated from the reconstruction's separation state
    /// (`crash_core::simulate`), for a surveyed vehicle: the mass centre's
    /// path and the pose at rest.
    simulated: Option<(Vec<P>, Pose)>,
}

/// Vehicle i's run-out simulated from the reconstruction's separation
/// state and the scene's separation pose, as `crash simulate` runs it;
/// `None` where the case does not allow it (no trajectory, no separation
/// state, a fixed object, vehicles that stayed together).
fn simulated(case: &Case, rec: &Reconstruction, i: usize, scene: &crash_core::scene::Scene) -> Option<(Vec<P>, Pose)> {
    use crash_core::simulate::{simulate, Options, State};
    let r = crash_core::simulate::case::setup(case, rec, i, Some(scene)).ok()?;
    let start = State::at_separation(r.start, r.speed, r.course, r.yaw_rate);
    let path = simulate(&r.body, &r.tyres, &r.ground, start, &Options::default()).ok()?;
    let points = path.samples.iter().map(|s| (s.state.x, s.state.y)).collect();
    Some((points, path.end.rest.pose()))
}

fn pose(at: P, heading: f64) -> Pose {
    Pose {
        at: crash_core::scene::Point::new(at.0, at.1),
        heading,
    }
}

fn pt(p: &Pose) -> P {
    (p.at.x, p.at.y)
}

fn dir(a: f64) -> P {
    (a.cos(), a.sin())
}

/// The scene positions: surveyed, or built from the courses.
fn place(case: &Case, rec: &Reconstruction, surveyed: &Surveyed) -> [Option<Placed>; 2] {
    let vs = &case.vehicles;
    let heading = |i: usize| vs[i].approach_course - vs[i].approach_sideslip;
    let from_survey = |i: usize| {
        surveyed[i].as_ref().map(|s| {
            let simulated = simulated(case, rec, i, s);
            let mut path = vec![(s.separation.at.x, s.separation.at.y)];
            path.extend(crash_core::scene::polyline(s).iter().skip(1).map(|p| (p.x, p.y)));
            Placed {
                impact: s.impact,
                separation: s.separation,
                end_of_rotation: s.end_of_rotation,
                rest: Some(s.rest),
                path,
                approach_point: s.approach.map(|p| (p.x, p.y)),
                simulated,
            }
        })
    };
    let mut out = [from_survey(0), from_survey(1)];
    // The anchor: a surveyed vehicle, else vehicle 1 at the origin.
    let anchor = if out[0].is_none() && out[1].is_some() { 1 } else { 0 };
    if out[anchor].is_none() {
        out[anchor] = Some(unsurveyed(case, rec, anchor, pose((0.0, 0.0), heading(anchor))));
    }
    let other = 1 - anchor;
    if out[other].is_none() && !vs[other].fixed {
        let a = out[anchor].as_ref().map(|p| p.impact).expect("placed");
        // The crush centroids meet (else the front faces' centres).
        let contact_of = |i: usize| {
            rec.damage.vehicles[i]
                .crush_centroid
                .unwrap_or((vs[i].front_face_x(), 0.0))
        };
        let contact = to_scene(contact_of(anchor), a.heading, pt(&a));
        let h = heading(other);
        let c = to_scene(contact_of(other), h, (0.0, 0.0));
        out[other] = Some(unsurveyed(
            case,
            rec,
            other,
            pose((contact.0 - c.0, contact.1 - c.1), h),
        ));
    }
    if case.together {
        together(case, &mut out);
    }
    out
}

/// The run-out of a vehicle without survey: straight along ν_s.
fn unsurveyed(case: &Case, rec: &Reconstruction, i: usize, impact: Pose) -> Placed {
    let v = &case.vehicles[i];
    let mut placed = Placed {
        impact,
        separation: impact,
        end_of_rotation: None,
        rest: None,
        path: Vec::new(),
        approach_point: None,
        simulated: None,
    };
    let trajectory = if case.together {
        case.vehicles[0].trajectory.as_ref()
    } else {
        v.trajectory.as_ref()
    };
    if let (Some(t), Some(nu)) = (trajectory, rec.separation[i].course) {
        if !case.together {
            let d = dir(nu);
            let start = pt(&impact);
            let eor = (start.0 + t.spin_distance * d.0, start.1 + t.spin_distance * d.1);
            let rest = (eor.0 + t.final_distance * d.0, eor.1 + t.final_distance * d.1);
            let turned = impact.heading + t.spin_angle;
            if t.final_distance > 0.0 {
                placed.end_of_rotation = Some(pose(eor, turned));
            }
            placed.rest = Some(pose(rest, turned));
            placed.path = vec![start, eor, rest];
        }
    }
    placed
}

/// Vehicles that stayed together: one rigid motion of both about their
/// common mass centre, along vehicle 1's separation course and spin.
fn together(case: &Case, out: &mut [Option<Placed>; 2]) {
    let (Some(t), Some(nu)) = (case.vehicles[0].trajectory.as_ref(), case.vehicles[0].separation_course) else {
        return;
    };
    let [Some(a), Some(b)] = out else { return };
    if a.rest.is_some() {
        return; // surveyed
    }
    let (m1, m2) = (case.vehicles[0].body.mass, case.vehicles[1].body.mass);
    let (p1, p2) = (pt(&a.impact), pt(&b.impact));
    let cm = ((m1 * p1.0 + m2 * p2.0) / (m1 + m2), (m1 * p1.1 + m2 * p2.1) / (m1 + m2));
    let d = dir(nu);
    let moved = |s: f64| (cm.0 + s * d.0, cm.1 + s * d.1);
    let turn = |p: &Pose, s: f64, angle: f64| {
        let rel = (p.at.x - cm.0, p.at.y - cm.1);
        let (sn, cs) = angle.sin_cos();
        let c = moved(s);
        pose(
            (c.0 + rel.0 * cs - rel.1 * sn, c.1 + rel.0 * sn + rel.1 * cs),
            p.heading + angle,
        )
    };
    let total = t.spin_distance + t.final_distance;
    for p in [&mut *a, &mut *b] {
        let start = p.impact;
        p.rest = Some(turn(&start, total, t.spin_angle));
        if t.final_distance > 0.0 {
            p.end_of_rotation = Some(turn(&start, t.spin_distance, t.spin_angle));
        }
        p.path = vec![pt(&start), pt(p.rest.as_ref().expect("set"))];
    }
    // The combined mass centre's path, drawn once (on vehicle 1).
    a.path = vec![cm, moved(t.spin_distance), moved(total)];
    b.path.clear();
}

/// The outline of vehicle i at a pose, in the scene (m).
fn outline_at(case: &Case, i: usize, p: &Pose) -> Vec<P> {
    outline(&case.vehicles[i])
        .into_iter()
        .map(|q| to_scene(q, p.heading, pt(p)))
        .collect()
}

/// The barrier drawn against a vehicle's damage: its face along the damage,
/// a block beyond it (m, scene frame).
fn barrier(case: &Case, rec: &Reconstruction, mover: usize, at: &Pose) -> Option<Vec<P>> {
    let v = &case.vehicles[mover];
    let d = v.damage.as_ref()?;
    // The object fills the crush at maximum engagement: its face follows the
    // crushed contour over the damage width, its block reaches beyond the
    // undamaged surface.
    let depth = 0.8;
    let main = crush_parts(case, rec, mover).into_iter().find(|p| p.0 == d.face);
    let face: Vec<P> = match main {
        Some((face, offset, widths, crush)) => crushed_contour(v, face, offset, &widths, &crush).1,
        None => vec![
            face_point(v, d.face, d.offset, -0.5 * d.width(), 0.0),
            face_point(v, d.face, d.offset, 0.5 * d.width(), 0.0),
        ],
    };
    let half = 0.5 * d.width();
    let mut corners = face;
    corners.push(face_point(v, d.face, d.offset, half, -depth));
    corners.push(face_point(v, d.face, d.offset, -half, -depth));
    Some(corners.iter().map(|q| to_scene(*q, at.heading, pt(at))).collect())
}

/// An approach or separation velocity, drawn as the distance covered in
/// [`ARROW_TIME`] (ground units).
struct Arrow {
    from: P,
    to: P,
    pen: Pen,
    text: String,
    approach: bool,
}

/// The velocity arrows of both vehicles: each approach ending at the mass
/// centre at impact, each separation starting from it.
fn arrows(case: &Case, rec: &Reconstruction, placed: &[Option<Placed>; 2], o: Out) -> Vec<Arrow> {
    let ground = |x: f64| o.distance(x);
    let speed = |u: f64| show(Some(o.dim(u, Dimension::Speed)), 1, o.display(Dimension::Speed));
    let mut arrows = Vec::new();
    for (i, p) in placed.iter().enumerate() {
        let Some(p) = p else { continue };
        let v = &case.vehicles[i];
        let (approach, primed) = match (rec.site.vehicles[i].impact_speed, rec.damage.vehicles[i].impact_speed) {
            (Some(u), _) => (Some(u), ""),
            (None, Some(u)) => (Some(u), "'"),
            _ => (None, ""),
        };
        if let Some(u) = approach.filter(|u| *u > 0.0 && !v.stopped) {
            let cm = (ground(p.impact.at.x), ground(p.impact.at.y));
            let (d, l) = (dir(v.approach_course), ground(u * ARROW_TIME));
            arrows.push(Arrow {
                from: (cm.0 - l * d.0, cm.1 - l * d.1),
                to: cm,
                pen: Pen::solid(colour(i), 2.5),
                approach: true,
                text: format!("U{primed}_o{} {}", i + 1, speed(u)),
            });
        }
        if let (Some(u), Some(nu)) = (rec.separation[i].speed, rec.separation[i].course) {
            if u > 0.0 && !(case.together && i == 1) {
                let start = (ground(p.separation.at.x), ground(p.separation.at.y));
                let (d, l) = (dir(nu), ground(u * ARROW_TIME));
                arrows.push(Arrow {
                    from: start,
                    to: (start.0 + l * d.0, start.1 + l * d.1),
                    pen: Pen::dashed(colour(i), 2.0),
                    approach: false,
                    text: format!("U_s{} {}", i + 1, speed(u)),
                });
            }
        }
    }
    arrows
}

/// The scene placed and framed: what every part of the drawing reads.
struct Drawn<'a> {
    case: &'a Case,
    rec: &'a Reconstruction,
    o: Out,
    placed: [Option<Placed>; 2],
    /// The barrier drawn against the vehicle that hit a fixed object (m).
    wall: Option<Vec<P>>,
    arrows: Vec<Arrow>,
    fr: Frame,
    /// The line under the title, wrapped to the width.
    subtitle: Vec<String>,
    /// Where the orientation glyph is drawn (its arrows' origin).
    glyph: P,
}

const LEFT: f64 = 64.0;
/// The top of the frame under a one-line subtitle.
const TOP: f64 = 64.0;
const WIDTH: f64 = 720.0;
/// The sizes and line steps of the subtitle and of the notes.
const SUB: (f64, f64) = (11.5, 14.0);
const NOTE: (f64, f64) = (11.0, 15.0);

impl<'a> Drawn<'a> {
    fn new(case: &'a Case, rec: &'a Reconstruction, surveyed: &Surveyed) -> Drawn<'a> {
        let o = Out(case.units);
        let placed = place(case, rec, surveyed);
        let arrows = arrows(case, rec, &placed, o);
        let wall = case.vehicles.iter().position(|v| v.fixed).and_then(|j| {
            let m = 1 - j;
            placed[m].as_ref().and_then(|p| barrier(case, rec, m, &p.impact))
        });
        // Everything drawn, in ground units, for the frame.
        let gp = |p: &P| (o.distance(p.0), o.distance(p.1));
        // The shapes drawn (closed outlines repeat their first point).
        let closed = |pts: Vec<P>| {
            let mut pts: Vec<P> = pts.iter().map(gp).collect();
            pts.extend(pts.first().copied());
            pts
        };
        let mut shapes: Vec<Vec<P>> = Vec::new();
        for (i, p) in placed.iter().enumerate() {
            let Some(p) = p else { continue };
            for pose in [Some(p.impact), Some(p.separation), p.rest].into_iter().flatten() {
                shapes.push(closed(outline_at(case, i, &pose)));
            }
            shapes.push(p.path.iter().map(gp).collect());
            if let Some((path, rest)) = &p.simulated {
                shapes.push(path.iter().map(gp).collect());
                shapes.push(closed(outline_at(case, i, rest)));
            }
            if let Some(a) = &p.approach_point {
                shapes.push(vec![gp(a), gp(&pt(&p.impact))]);
            }
        }
        shapes.extend(wall.clone().map(closed));
        shapes.extend(arrows.iter().map(|a| vec![a.from, a.to]));
        let everything: Vec<P> = shapes.iter().flatten().copied().collect();
        let world = Bounds::of(&everything).pad(0.06, 1.0);
        let ds = o.distance_symbol();
        let subtitle = wrap(
            &format!("To scale, ground distances in {ds}. X to the right, Y down: Y is 90° clockwise from X, so clockwise angles are clockwise here."),
            SUB.0,
            WIDTH,
        );
        let top = TOP + SUB.1 * (subtitle.len() as f64 - 1.0);
        // The height follows the content (a short scene is not stretched
        // to fill a tall frame), within what leaves room for the glyph.
        let fr = Frame::fit(world, LEFT, top, WIDTH, 180.0, 600.0);
        // The orientation glyph in the first corner of the frame that
        // nothing drawn crosses.
        let (l, t, w, h) = fr.area;
        let corners = [
            (l + w - 70.0, t + 14.0),
            (l + 24.0, t + 14.0),
            (l + w - 70.0, t + h - 66.0),
            (l + 24.0, t + h - 66.0),
        ];
        let free = |g: &P| {
            let r = glyph_box(*g).grow(4.0);
            !shapes.iter().any(|s| {
                let pts: Vec<P> = s.iter().map(|q| fr.map(*q)).collect();
                pts.windows(2).any(|w| r.hits(w[0], w[1])) || (pts.len() == 1 && r.hits(pts[0], pts[0]))
            })
        };
        let glyph = corners.iter().copied().find(free).unwrap_or(corners[0]);
        Drawn {
            case,
            rec,
            o,
            placed,
            wall,
            arrows,
            fr,
            subtitle,
            glyph,
        }
    }
    /// A point of the scene (m) on the page.
    fn px(&self, p: P) -> P {
        self.fr.map((self.o.distance(p.0), self.o.distance(p.1)))
    }
    /// A point in body axes of a vehicle at a pose, on the page.
    fn body_px(&self, q: P, pose: &Pose) -> P {
        self.px(to_scene(q, pose.heading, pt(pose)))
    }
    /// Vehicle i's outline at a pose, on the page.
    fn outline_px(&self, i: usize, pose: &Pose) -> Vec<P> {
        outline_at(self.case, i, pose).into_iter().map(|q| self.px(q)).collect()
    }
    fn placed(&self) -> impl Iterator<Item = (usize, &Placed)> {
        self.placed
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.as_ref().map(|p| (i, p)))
    }

    /// The legend's entries: what the drawing holds.
    fn legend_items(&self) -> Vec<(Key, String)> {
        let mut items: Vec<(Key, String)> = Vec::new();
        for (i, v) in self.case.vehicles.iter().enumerate().filter(|(_, v)| !v.fixed) {
            items.push((
                Key::Fill(fill_colour(i), colour(i)),
                format!("vehicle {}: {} at impact", i + 1, v.name),
            ));
        }
        if self.placed().any(|(_, p)| p.rest.is_some()) {
            items.push((
                Key::Line(Pen::dashed(MUTED, 1.5), false),
                "outline at rest (and separation)".into(),
            ));
        }
        items.push((
            Key::Fill(CRUSH_FILL, "#b3412c"),
            "crush, drawn on the impact outline".into(),
        ));
        items.push((Key::Dot(INK), "mass centre".into()));
        for (approach, pen, what) in [
            (true, Pen::solid(INK, 2.5), "approach"),
            (false, Pen::dashed(INK, 2.0), "separation"),
        ] {
            if self.arrows.iter().any(|a| a.approach == approach) {
                items.push((
                    Key::Line(pen, true),
                    format!("{what} velocity (distance in {ARROW_TIME} s)"),
                ));
            }
        }
        if self.placed().any(|(_, p)| p.path.len() > 1) {
            items.push((
                Key::Line(Pen::dotted(INK, 1.5), false),
                "mass-centre path, separation to rest".into(),
            ));
        }
        if self.placed().any(|(_, p)| p.simulated.is_some()) {
            items.push((
                Key::Line(SIMULATED, false),
                "simulated run-out and rest from the reconstruction's separation state".into(),
            ));
        }
        items
    }

    /// The title, the axes and the orientation glyph.
    fn frame(&self, svg: &mut Svg) {
        let ds = self.o.distance_symbol();
        svg.title_text((LEFT, 24.0), &format!("Scene — {}", title_of(self.case)), 15.0);
        for (k, line) in self.subtitle.iter().enumerate() {
            svg.text((LEFT, 42.0 + SUB.1 * k as f64), line, SUB.0, "start", MUTED);
        }
        axes(
            svg,
            &self.fr,
            &format!("X ({ds})"),
            &format!("Y ({ds}), 90° clockwise from X"),
            |y| y,
        );
        orientation(svg, self.glyph);
    }

    /// The paths, under the outlines: from the surveyed approach point, and
    /// from separation to rest.
    fn paths(&self, svg: &mut Svg) {
        for (i, p) in self.placed() {
            if let Some(a) = p.approach_point {
                svg.line(self.px(a), self.px(pt(&p.impact)), Pen::dotted(colour(i), 1.2));
            }
            if p.path.len() > 1 {
                let pts: Vec<P> = p.path.iter().map(|q| self.px(*q)).collect();
                svg.polyline(&pts, Pen::dotted(colour(i), 1.8));
            }
            // The simulated run-out beside the surveyed one: its path and
            // its rest outline, thin, in the vehicle's colour.
            if let Some((path, rest)) = &p.simulated {
                let pts: Vec<P> = path.iter().map(|q| self.px(*q)).collect();
                svg.polyline(
                    &pts,
                    Pen {
                        colour: colour(i),
                        ..SIMULATED
                    },
                );
                svg.polygon(
                    &self.outline_px(i, rest),
                    Some(Pen {
                        colour: colour(i),
                        ..SIMULATED
                    }),
                    "#ffffff",
                    0.0,
                );
                svg.circle(self.px(pt(rest)), 2.0, None, colour(i));
            }
        }
    }

    /// The outlines at rest and at separation, dashed, and where each
    /// rotation ended.
    fn later_outlines(&self, svg: &mut Svg) {
        for (i, p) in self.placed() {
            let v = &self.case.vehicles[i];
            for (pose, _) in self.later_poses(p) {
                svg.polygon(
                    &self.outline_px(i, &pose),
                    Some(Pen::dashed(colour(i), 1.4)),
                    fill_colour(i),
                    0.35,
                );
                let ws = windscreen(v).map(|q| self.body_px(q, &pose));
                svg.line(ws[0], ws[1], Pen::dashed(colour(i), 1.0));
                svg.circle(self.px(pt(&pose)), 2.5, None, colour(i));
            }
            if let Some(e) = p.end_of_rotation {
                svg.circle(self.px(pt(&e)), 3.5, Some(Pen::solid(colour(i), 1.5)), "#ffffff");
            }
        }
    }

    /// The impact outlines, then every crush on top of both, the mass
    /// centres and the mark where the crush centroids meet.
    fn impact(&self, svg: &mut Svg) {
        for (i, p) in self.placed() {
            svg.polygon(
                &self.outline_px(i, &p.impact),
                Some(Pen::solid(colour(i), 1.8)),
                fill_colour(i),
                0.75,
            );
        }
        for (i, p) in self.placed() {
            let v = &self.case.vehicles[i];
            let ws = windscreen(v).map(|q| self.body_px(q, &p.impact));
            svg.line(ws[0], ws[1], Pen::solid(colour(i), 1.2));
            for (face, offset, widths, crush) in crush_parts(self.case, self.rec, i) {
                let (surface, inner) = crushed_contour(v, face, offset, &widths, &crush);
                let pts: Vec<P> = (surface.iter().chain(inner.iter().rev()))
                    .map(|q| self.body_px(*q, &p.impact))
                    .collect();
                svg.polygon(&pts, Some(Pen::solid("#b3412c", 1.0)), CRUSH_FILL, 0.9);
            }
        }
        // The object, at the crushed face: over the crush, which shows through.
        if let Some(w) = &self.wall {
            let pts: Vec<P> = w.iter().map(|q| self.px(*q)).collect();
            svg.polygon(&pts, Some(Pen::solid(INK, 1.2)), "#999999", 0.55);
        }
        for (_, p) in self.placed() {
            svg.mass_centre(self.px(pt(&p.impact)), 4.5);
        }
        if let Some((i, p)) = self.placed().next() {
            if let Some(c) = self.rec.damage.vehicles[i].crush_centroid {
                let q = self.body_px(c, &p.impact);
                let pen = Pen::solid(INK, 2.2);
                svg.line((q.0 - 6.0, q.1 - 6.0), (q.0 + 6.0, q.1 + 6.0), pen);
                svg.line((q.0 - 6.0, q.1 + 6.0), (q.0 + 6.0, q.1 - 6.0), pen);
            }
        }
    }

    /// The later poses of vehicle i that are drawn, with their names.
    fn later_poses(&self, p: &Placed) -> Vec<(Pose, &'static str)> {
        let mut later: Vec<(Pose, &'static str)> = p.rest.map(|r| (r, "rest")).into_iter().collect();
        let moved = (p.separation.at.x - p.impact.at.x).hypot(p.separation.at.y - p.impact.at.y) > 0.05
            || (p.separation.heading - p.impact.heading).abs() > 1e-3;
        if moved {
            later.push((p.separation, "separation"));
        }
        later
    }

    /// Labels last, over everything, each placed clear of the labels before
    /// it, of the lines (paths, arrows) and of the marks: the names first,
    /// inside the rear half of each outline; each velocity beside its arrow;
    /// the later poses, the ends of rotation and the barrier.
    fn labels(&self, svg: &mut Svg) {
        let mut placer = Placer::inside(self.fr.area, 2.0);
        placer.block(glyph_box(self.glyph));
        for (i, p) in self.placed() {
            placer.block(Rect::around(self.px(pt(&p.impact)), 11.0, 11.0));
            for (pose, _) in self.later_poses(p) {
                placer.block(Rect::around(self.px(pt(&pose)), 6.0, 6.0));
            }
            if let Some(e) = p.end_of_rotation {
                placer.block(Rect::around(self.px(pt(&e)), 9.0, 9.0));
            }
            if let Some(a) = p.approach_point {
                placer.avoid_line(&[self.px(a), self.px(pt(&p.impact))]);
            }
            let path: Vec<P> = p.path.iter().map(|q| self.px(*q)).collect();
            placer.avoid_line(&path);
            if i == 0 {
                if let Some(c) = self.rec.damage.vehicles[i].crush_centroid {
                    placer.block(Rect::around(self.body_px(c, &p.impact), 14.0, 14.0));
                }
            }
        }
        for a in &self.arrows {
            placer.avoid_line(&[self.fr.map(a.from), self.fr.map(a.to)]);
        }
        for (i, p) in self.placed() {
            let v = &self.case.vehicles[i];
            let tag = self.body_px((-0.3 * v.body.length, -0.18 * v.body.width), &p.impact);
            let text = format!("{} {}", i + 1, v.name);
            let at = placer.place(tag, 0.0, (0.0, 0.0), &text, 12.0);
            svg.label(at, &text, 12.0, "middle", colour(i));
        }
        for a in &self.arrows {
            let (from, to) = (self.fr.map(a.from), self.fr.map(a.to));
            let (dx, dy) = (to.0 - from.0, to.1 - from.1);
            let len = dx.hypot(dy).max(1e-9);
            let (ux, uy) = (dx / len, dy / len);
            // On the arrow's left, away from the vehicle: near the tail of an
            // approach (which ends at the vehicle), near the head of a separation.
            let along = if a.approach { 0.3 } else { 0.75 };
            let base = (from.0 + along * dx, from.1 + along * dy);
            let at = placer.place(base, 5.0, (uy, -ux), &a.text, 11.0);
            svg.label(at, &a.text, 11.0, "middle", a.pen.colour);
        }
        for (i, p) in self.placed() {
            for (pose, what) in self.later_poses(p) {
                let text = format!("{} {what}", i + 1);
                let at = placer.place(self.px(pt(&pose)), 4.0, (0.0, -1.0), &text, 11.0);
                svg.label(at, &text, 11.0, "middle", colour(i));
            }
            if let Some(e) = p.end_of_rotation {
                let c = self.px(pt(&e));
                // Off the path: across it from the direction of travel.
                let next = p
                    .path
                    .iter()
                    .map(|q| self.px(*q))
                    .find(|q| (q.0 - c.0).hypot(q.1 - c.1) > 1.0);
                let prefer = next.map_or((-1.0, 0.0), |q| (q.1 - c.1, -(q.0 - c.0)));
                let text = "end of rotation";
                let at = placer.place(c, 6.0, prefer, text, 10.0);
                svg.label(at, text, 10.0, "middle", colour(i));
            }
        }
        if let Some(wall) = &self.wall {
            let pts: Vec<P> = wall.iter().map(|q| self.px(*q)).collect();
            let c = centre(&pts);
            let fixed = self.case.vehicles.iter().find(|v| v.fixed);
            let name = fixed.map_or("barrier", |v| v.name.as_str());
            // Beyond the block, away from the vehicle that hit it.
            let away = self.placed().next().map_or((0.0, 1.0), |(_, p)| {
                let m = self.px(pt(&p.impact));
                (c.0 - m.0, c.1 - m.1)
            });
            let reach = pts.iter().map(|q| (q.0 - c.0).hypot(q.1 - c.1)).fold(0.0, f64::max);
            let at = placer.place(c, reach + 4.0, away, name, 11.0);
            svg.label(at, name, 11.0, "middle", INK);
        }
    }

    /// The legend and the notes under the frame.
    fn legend(&self, svg: &mut Svg, items: &[(Key, String)], notes: &[String]) {
        let ly = self.fr.bottom() + 50.0;
        let h = legend(svg, LEFT, ly, WIDTH, items);
        for (k, line) in notes.iter().enumerate() {
            svg.text((LEFT, ly + h + 10.0 + NOTE.1 * k as f64), line, NOTE.0, "start", MUTED);
        }
    }
}

/// The notes under the legend, wrapped to the width.
fn notes(surveyed: bool) -> Vec<String> {
    let first = if surveyed {
        "Positions as surveyed. Thin solid lines: each run-out simulated from the reconstruction's separation state to rest (docs/simulation.md), beside the surveyed path and rest."
    } else {
        "Impact configuration from the courses, the crush centroids meeting; each run-out drawn straight along its separation course ν_s over s_s and s_f (the case gives distances, not positions)."
    };
    let second = "× where the crush centroids meet. Outlines: each vehicle's length and width, the mass centre a + front overhang behind the front.";
    [first, second].iter().flat_map(|s| wrap(s, NOTE.0, WIDTH)).collect()
}

/// The scene as an inline `<svg>`.
pub(crate) fn draw(case: &Case, rec: &Reconstruction, surveyed: &Surveyed) -> String {
    let d = Drawn::new(case, rec, surveyed);
    let items = d.legend_items();
    let notes = notes(surveyed.iter().any(|s| s.is_some()));
    let rows = items.len().div_ceil(2) as f64;
    let height = d.fr.bottom() + 50.0 + 18.0 * rows + 10.0 + NOTE.1 * notes.len() as f64 + 8.0;
    let mut svg = Svg::new(LEFT + WIDTH + 24.0, height);
    d.frame(&mut svg);
    d.paths(&mut svg);
    d.later_outlines(&mut svg);
    d.impact(&mut svg);
    for a in &d.arrows {
        svg.arrow(d.fr.map(a.from), d.fr.map(a.to), a.pen);
    }
    d.labels(&mut svg);
    d.legend(&mut svg, &items, &notes);
    svg.finish(&format!("Scene diagram: {}", title_of(case)))
}

/// The crush profiles of vehicle i as drawn: (face, offset, widths, depths)
/// of the measured or reconstructed profile and of a corner part.
pub(crate) fn crush_parts(
    case: &Case,
    rec: &Reconstruction,
    i: usize,
) -> Vec<(crash_core::case::Face, f64, Vec<f64>, Vec<f64>)> {
    let v = &case.vehicles[i];
    let Some(d) = &v.damage else { return Vec::new() };
    let mut parts = Vec::new();
    if let Some((widths, crush)) = crate::explain::main_profile(case, rec, i) {
        parts.push((d.face, d.offset, widths, crush));
    }
    if let Some(c) = &d.corner {
        parts.push((c.face, c.offset, c.segment_widths().to_vec(), c.crush().to_vec()));
    }
    parts
}

pub(crate) fn title_of(case: &Case) -> &str {
    if case.title.is_empty() {
        "(untitled case)"
    } else {
        &case.title
    }
}

fn centre(pts: &[P]) -> P {
    let n = pts.len().max(1) as f64;
    (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    )
}

/// The box of the orientation glyph drawn at `at`.
fn glyph_box(at: P) -> Rect {
    Rect {
        x0: at.0 - 14.0,
        y0: at.1 - 10.0,
        x1: at.0 + 64.0,
        y1: at.1 + 60.0,
    }
}

/// The axes glyph: X to the right, Y down, and the sense of positive angles.
fn orientation(svg: &mut Svg, at: P) {
    let (x, y) = at;
    let r = glyph_box(at);
    svg.rect(
        (r.x0, r.y0),
        (r.x1 - r.x0, r.y1 - r.y0),
        Some(Pen::solid(GRID, 1.0)),
        "#ffffff",
    );
    svg.arrow((x, y), (x + 30.0, y), Pen::solid(INK, 1.5));
    svg.text((x + 34.0, y + 4.0), "X", 11.0, "start", INK);
    svg.arrow((x, y), (x, y + 30.0), Pen::solid(INK, 1.5));
    svg.text((x + 4.0, y + 38.0), "Y", 11.0, "start", INK);
    svg.arc_arrow((x + 42.0, y + 30.0), 12.0, -1.2, 1.9, Pen::solid(INK, 1.2));
    svg.text((x + 32.0, y + 56.0), "+ cw", 10.0, "start", INK);
}
