//! Label placement: each label is tried at candidate positions around its
//! anchor, nearest first and in the preferred direction first, and takes the
//! first whose box is inside the plot area, clear of every label placed
//! before it and of the lines and marks registered as obstacles. Text boxes
//! are estimated from the font size and the character count
//! ([`text_box`]), the same estimate the tests check the diagrams with.

use super::P;

/// A box on the page (px): left, top, right, bottom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// The box around a centre, `w` × `h`.
    pub fn around(c: P, w: f64, h: f64) -> Rect {
        Rect {
            x0: c.0 - 0.5 * w,
            y0: c.1 - 0.5 * h,
            x1: c.0 + 0.5 * w,
            y1: c.1 + 0.5 * h,
        }
    }
    /// The two boxes share some area.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    /// `o` lies wholly inside this box.
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }
    /// Grown by `d` on every side.
    pub fn grow(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
    /// The segment a–b crosses or touches the box.
    pub fn hits(&self, a: P, b: P) -> bool {
        // Liang–Barsky clipping of the segment against the box.
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, a.0 - self.x0),
            (dx, self.x1 - a.0),
            (-dy, a.1 - self.y0),
            (dy, self.y1 - a.1),
        ] {
            if p.abs() < 1e-12 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// The average advance of a character of Helvetica or Arial, in em: a
/// generous estimate (capitals and digits are wider than lower case).
pub const EM_WIDTH: f64 = 0.56;
/// The same for bold text.
pub const EM_WIDTH_BOLD: f64 = 0.62;

/// The estimated width (px) of `s` at font size `size`.
pub fn text_width(s: &str, size: f64) -> f64 {
    s.chars().count() as f64 * EM_WIDTH * size
}

/// The estimated box of a `<text>` at baseline point `at`, anchored
/// `start`, `middle` or `end`: from the ascent (0.8 em above the baseline)
/// to the descent (0.25 em below).
pub fn text_box(at: P, s: &str, size: f64, anchor: &str) -> Rect {
    text_box_of_width(at, text_width(s, size), size, anchor)
}

pub(crate) fn text_box_of_width(at: P, w: f64, size: f64, anchor: &str) -> Rect {
    let x0 = match anchor {
        "middle" => at.0 - 0.5 * w,
        "end" => at.0 - w,
        _ => at.0,
    };
    Rect {
        x0,
        y0: at.1 - 0.8 * size,
        x1: x0 + w,
        y1: at.1 + 0.25 * size,
    }
}

/// The baseline point of a middle-anchored text whose box is centred on `c`.
fn baseline_for_centre(c: P, size: f64) -> P {
    (c.0, c.1 + 0.275 * size)
}

/// The labels placed so far and what they must keep clear of.
pub(crate) struct Placer {
    /// Labels must stay inside it.
    area: Rect,
    boxes: Vec<Rect>,
    segments: Vec<(P, P)>,
}

/// Sixteen directions around an anchor, clockwise from the right (page: y down).
fn direction(k: usize) -> P {
    let a = k as f64 * std::f64::consts::PI / 8.0;
    (a.cos(), a.sin())
}

impl Placer {
    pub fn new(area: Rect) -> Placer {
        Placer {
            area,
            boxes: Vec::new(),
            segments: Vec::new(),
        }
    }
    /// A placer for a plot area `(left, top, width, height)` less a
    /// margin on every side.
    pub fn inside(area: (f64, f64, f64, f64), margin: f64) -> Placer {
        let (l, t, w, h) = area;
        Placer::new(Rect {
            x0: l + margin,
            y0: t + margin,
            x1: l + w - margin,
            y1: t + h - margin,
        })
    }
    /// A mark or another fixed text labels must not cover.
    pub fn block(&mut self, r: Rect) {
        self.boxes.push(r);
    }
    /// A line labels must not sit on.
    pub fn avoid_line(&mut self, pts: &[P]) {
        self.segments.extend(pts.windows(2).map(|w| (w[0], w[1])));
    }
    /// How badly a box would sit: 0 when free.
    fn penalty(&self, r: &Rect) -> usize {
        let inside = usize::from(!self.area.contains(r)) * 100;
        let clear = r.grow(1.5);
        let texts = self.boxes.iter().filter(|b| b.overlaps(&clear)).count() * 10;
        let lines = self.segments.iter().filter(|(a, b)| clear.hits(*a, *b)).count();
        inside + texts + lines
    }
    /// Place a text of size `size` near `near`, at least `gap` px away from
    /// it, trying first the direction `prefer` (a page vector, or (0, 0)
    /// for no preference), then the directions around it, then farther out.
    /// Returns the baseline point of a middle-anchored text; the box is
    /// kept so that later labels avoid it.
    pub fn place(&mut self, near: P, gap: f64, prefer: P, s: &str, size: f64) -> P {
        let (w, h) = (text_width(s, size), 1.05 * size);
        let plen = prefer.0.hypot(prefer.1);
        let start = if plen > 1e-9 {
            let a = prefer.1.atan2(prefer.0).rem_euclid(std::f64::consts::TAU);
            (a / (std::f64::consts::PI / 8.0)).round() as usize % 16
        } else {
            0
        };
        // The preferred direction, then alternately either side of it.
        let mut order = vec![start];
        for k in 1..=8 {
            order.push((start + k) % 16);
            if k < 8 {
                order.push((start + 16 - k) % 16);
            }
        }
        let mut best: Option<(usize, Rect)> = None;
        for reach in [1.0, 1.7, 2.6, 3.8, 5.5, 8.0] {
            for &k in &order {
                let d = direction(k);
                // The box's centre: the gap along d, then half the box out.
                let c = (
                    near.0 + d.0 * (gap * reach + 0.5 * w * d.0.abs()),
                    near.1 + d.1 * (gap * reach + 0.5 * h * d.1.abs()),
                );
                let r = Rect::around(c, w, h);
                let p = self.penalty(&r);
                if p == 0 {
                    self.boxes.push(r);
                    return baseline_for_centre(c, size);
                }
                if best.is_none_or(|(b, _)| p < b) {
                    best = Some((p, r));
                }
            }
        }
        let (_, r) = best.expect("candidates");
        self.boxes.push(r);
        baseline_for_centre(((r.x0 + r.x1) / 2.0, (r.y0 + r.y1) / 2.0), size)
    }
}

/// `s` broken into lines of at most `width` px at font size `size`
/// (at spaces; a word longer than a line stands alone).
pub fn wrap(s: &str, size: f64, width: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in s.split(' ') {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if text_width(&candidate, size) > width && !line.is_empty() {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_through_a_box_hits_it() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        assert!(r.hits((-5.0, 5.0), (15.0, 5.0)));
        assert!(r.hits((5.0, 5.0), (6.0, 6.0)));
        assert!(!r.hits((-5.0, -5.0), (-1.0, 20.0)));
        assert!(!r.hits((11.0, 0.0), (20.0, 10.0)));
    }

    /// The area from (0, 0) to (side, side).
    fn square(side: f64) -> Rect {
        Rect {
            x0: 0.0,
            y0: 0.0,
            x1: side,
            y1: side,
        }
    }

    #[test]
    fn the_second_label_moves_off_the_first() {
        let mut p = Placer::new(square(400.0));
        let a = p.place((200.0, 200.0), 6.0, (1.0, 0.0), "first label", 11.0);
        let b = p.place((200.0, 200.0), 6.0, (1.0, 0.0), "second label", 11.0);
        let ra = text_box(a, "first label", 11.0, "middle");
        let rb = text_box(b, "second label", 11.0, "middle");
        assert!(!ra.overlaps(&rb), "{ra:?} {rb:?}");
    }

    #[test]
    fn a_label_leaves_a_line() {
        let mut p = Placer::new(square(400.0));
        p.avoid_line(&[(100.0, 200.0), (300.0, 200.0)]);
        let at = p.place((200.0, 200.0), 4.0, (-1.0, 0.0), "end of rotation", 10.0);
        assert!(!text_box(at, "end of rotation", 10.0, "middle").hits((100.0, 200.0), (300.0, 200.0)));
    }

    #[test]
    fn wrapping_keeps_lines_within_the_width() {
        let lines = wrap("a few words that will not fit on one short line", 10.0, 100.0);
        assert!(lines.len() > 1);
        assert!(lines.iter().all(|l| text_width(l, 10.0) <= 100.0));
        assert_eq!(lines.join(" "), "a few words that will not fit on one short line");
    }
}
