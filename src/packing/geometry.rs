//! The specimen as a region for disc centres: a rectangle `[0, L] × [0, D]` minus an optional
//! notch rectangle at mid-length on the bottom face (SPEC §9 `[specimen]`).
//!
//! Every stage that places or moves a disc asks this module whether the disc fits, how far it
//! is from the boundary, and where the nearest feasible position is.

use super::PackingSpec;

/// The notch as a rectangle `[x0, x1] × [0, top]` (open to the bottom face).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NotchRect {
    pub x0: f64,
    pub x1: f64,
    pub top: f64,
}

impl NotchRect {
    /// Euclidean distance from a point with `y ≥ 0` to the rectangle (0 inside it).
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        let dx = (self.x0 - x).max(x - self.x1).max(0.0);
        let dy = (y - self.top).max(0.0);
        dx.hypot(dy)
    }

    /// Whether the open segment between two points crosses the rectangle (used to keep
    /// contacts from bridging the notch).
    pub fn crosses_segment(&self, (ax, ay): (f64, f64), (bx, by): (f64, f64)) -> bool {
        // Liang–Barsky clipping against x0 ≤ x ≤ x1, y ≤ top (the bottom is the face itself).
        let (dx, dy) = (bx - ax, by - ay);
        let mut t0: f64 = 0.0;
        let mut t1: f64 = 1.0;
        for (p, q) in [(-dx, ax - self.x0), (dx, self.x1 - ax), (dy, self.top - ay)] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        t0 < t1
    }
}

/// The region available to particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Domain {
    pub length: f64,
    pub depth: f64,
    pub notch: Option<NotchRect>,
}

impl Domain {
    /// The specimen of a spec; a notch of zero depth or width is no notch.
    pub fn new(spec: &PackingSpec) -> Domain {
        let notch = spec
            .notch
            .filter(|n| n.depth_mm > 0.0 && n.width_mm > 0.0)
            .map(|n| NotchRect {
                x0: 0.5 * (spec.length_mm - n.width_mm),
                x1: 0.5 * (spec.length_mm + n.width_mm),
                top: n.depth_mm,
            });
        Domain {
            length: spec.length_mm,
            depth: spec.depth_mm,
            notch,
        }
    }

    /// Net area available to particles (specimen minus notch): the denominator of every area
    /// fraction in this crate.
    pub fn area(&self) -> f64 {
        let notch = self.notch.map_or(0.0, |n| (n.x1 - n.x0) * n.top);
        self.length * self.depth - notch
    }

    /// Whether a disc of radius `r` at `(x, y)` lies inside the specimen and off the notch,
    /// allowing a penetration of `tol`.
    pub fn fits(&self, x: f64, y: f64, r: f64, tol: f64) -> bool {
        let lim = r - tol;
        x >= lim
            && y >= lim
            && x <= self.length - lim
            && y <= self.depth - lim
            && self.notch.is_none_or(|n| n.distance(x, y) >= lim)
    }

    /// Distance from a centre to the nearest face or notch surface.
    pub fn distance_to_boundary(&self, x: f64, y: f64) -> f64 {
        let box_d = x.min(self.length - x).min(y).min(self.depth - y);
        self.notch.map_or(box_d, |n| box_d.min(n.distance(x, y)))
    }

    /// Largest penetration of a disc into a face or into the notch (0 if it fits).
    pub fn wall_penetration(&self, x: f64, y: f64, r: f64) -> f64 {
        let box_p = (r - x)
            .max(x + r - self.length)
            .max(r - y)
            .max(y + r - self.depth);
        let notch_p = self.notch.map_or(0.0, |n| r - n.distance(x, y));
        box_p.max(notch_p).max(0.0)
    }

    /// Nearest feasible centre for a disc of radius `r` (hard walls of the relaxation).
    pub fn project(&self, x: f64, y: f64, r: f64) -> (f64, f64) {
        let mut px = x.clamp(r, self.length - r);
        let mut py = y.clamp(r, self.depth - r);
        if let Some(n) = self.notch {
            let d = n.distance(px, py);
            if d < r {
                if d > 0.0 {
                    let qx = px.clamp(n.x0, n.x1);
                    let qy = py.min(n.top);
                    px = qx + (px - qx) * r / d;
                    py = qy + (py - qy) * r / d;
                } else {
                    // Centre inside the notch: leave by the nearest side.
                    let left = px - (n.x0 - r);
                    let right = (n.x1 + r) - px;
                    let up = (n.top + r) - py;
                    if left <= right && left <= up {
                        px = n.x0 - r;
                    } else if right <= up {
                        px = n.x1 + r;
                    } else {
                        py = n.top + r;
                    }
                }
                px = px.clamp(r, self.length - r);
                py = py.clamp(r, self.depth - r);
            }
        }
        (px, py)
    }

    /// Centres of a disc of radius `rho` touching both the disc `(x, y)` of radius `s − rho`
    /// (i.e. at distance `s` from `(x, y)`) and a face, a notch side or a notch corner.
    /// Candidates are not checked for feasibility here.
    pub fn tangent_points(&self, x: f64, y: f64, s: f64, rho: f64, out: &mut Vec<(f64, f64)>) {
        let horizontal = |yl: f64, out: &mut Vec<(f64, f64)>| {
            let dy = yl - y;
            if dy.abs() <= s {
                let h = (s * s - dy * dy).max(0.0).sqrt();
                out.push((x - h, yl));
                out.push((x + h, yl));
            }
        };
        let vertical = |xl: f64, out: &mut Vec<(f64, f64)>| {
            let dx = xl - x;
            if dx.abs() <= s {
                let h = (s * s - dx * dx).max(0.0).sqrt();
                out.push((xl, y - h));
                out.push((xl, y + h));
            }
        };
        horizontal(rho, out);
        horizontal(self.depth - rho, out);
        vertical(rho, out);
        vertical(self.length - rho, out);
        if let Some(n) = self.notch {
            let start = out.len();
            vertical(n.x0 - rho, out);
            vertical(n.x1 + rho, out);
            // A centre beside a notch side touches it only below the notch top.
            let mut k = start;
            while k < out.len() {
                if out[k].1 > n.top {
                    out.swap_remove(k);
                } else {
                    k += 1;
                }
            }
            let start = out.len();
            horizontal(n.top + rho, out);
            let mut k = start;
            while k < out.len() {
                if out[k].0 < n.x0 || out[k].0 > n.x1 {
                    out.swap_remove(k);
                } else {
                    k += 1;
                }
            }
            for (cx, cy) in [(n.x0, n.top), (n.x1, n.top)] {
                circle_intersections((x, y, s), (cx, cy, rho), out);
            }
        }
    }

    /// Centres of a disc of radius `rho` wedged between two faces (specimen corners and the
    /// corners where the notch sides meet the bottom face).
    pub fn corner_points(&self, rho: f64) -> Vec<(f64, f64)> {
        let mut pts = vec![
            (rho, rho),
            (self.length - rho, rho),
            (rho, self.depth - rho),
            (self.length - rho, self.depth - rho),
        ];
        if let Some(n) = self.notch {
            pts.push((n.x0 - rho, rho));
            pts.push((n.x1 + rho, rho));
        }
        pts
    }
}

/// Intersections of the circles `(x1, y1, s1)` and `(x2, y2, s2)` (centre, radius), pushed
/// onto `out`: the centres of a disc touching two discs (SPEC §4.2 tangent placement).
pub(crate) fn circle_intersections(
    (x1, y1, s1): (f64, f64, f64),
    (x2, y2, s2): (f64, f64, f64),
    out: &mut Vec<(f64, f64)>,
) {
    let (dx, dy) = (x2 - x1, y2 - y1);
    let d2 = dx * dx + dy * dy;
    if d2 == 0.0 {
        return;
    }
    let d = d2.sqrt();
    if d > s1 + s2 || d < (s1 - s2).abs() {
        return;
    }
    let a = (s1 * s1 - s2 * s2 + d2) / (2.0 * d);
    let h = (s1 * s1 - a * a).max(0.0).sqrt();
    let (ux, uy) = (dx / d, dy / d);
    let (mx, my) = (x1 + a * ux, y1 + a * uy);
    out.push((mx - h * uy, my + h * ux));
    out.push((mx + h * uy, my - h * ux));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn notched() -> Domain {
        Domain {
            length: 100.0,
            depth: 50.0,
            notch: Some(NotchRect {
                x0: 49.0,
                x1: 51.0,
                top: 10.0,
            }),
        }
    }

    #[test]
    fn notch_distance_and_fit() {
        let d = notched();
        let n = d.notch.unwrap();
        assert_eq!(n.distance(50.0, 5.0), 0.0);
        assert!((n.distance(45.0, 5.0) - 4.0).abs() < 1e-12);
        assert!((n.distance(50.0, 13.0) - 3.0).abs() < 1e-12);
        assert!(!d.fits(47.5, 5.0, 2.0, 0.0));
        assert!(d.fits(47.0, 5.0, 2.0, 0.0));
        assert!((d.area() - (5000.0 - 20.0)).abs() < 1e-12);
    }

    #[test]
    fn projection_leaves_the_notch() {
        let d = notched();
        let (x, y) = d.project(49.5, 5.0, 2.0);
        assert!(d.fits(x, y, 2.0, 1e-12), "{x} {y}");
        let (x, y) = d.project(50.0, 11.0, 2.0);
        assert!(d.fits(x, y, 2.0, 1e-12), "{x} {y}");
    }

    #[test]
    fn segment_crossing_the_notch() {
        let n = notched().notch.unwrap();
        assert!(n.crosses_segment((47.0, 5.0), (53.0, 5.0)));
        assert!(!n.crosses_segment((47.0, 12.0), (53.0, 12.0)));
        assert!(!n.crosses_segment((40.0, 5.0), (45.0, 5.0)));
    }

    #[test]
    fn tangent_points_touch_both() {
        let mut out = Vec::new();
        circle_intersections((0.0, 0.0, 3.0), (4.0, 0.0, 3.0), &mut out);
        for (x, y) in out {
            assert!((x.hypot(y) - 3.0).abs() < 1e-12);
            assert!(((x - 4.0).hypot(y) - 3.0).abs() < 1e-12);
        }
    }
}
