//! Uniform cell grid of disc centres (SPEC §4: "a cell grid finds candidates in O(N)").
//!
//! Cells hold singly linked lists of disc indices (`head` per cell, `next` per disc), so an
//! insertion is O(1) and the memory is two `u32` per cell or disc. Iteration order inside a cell
//! is the reverse insertion order: deterministic.

/// Sentinel for an empty list.
const NONE: u32 = u32::MAX;

/// A grid over `[0, width] × [0, height]`; positions outside are clamped to the border cells.
#[derive(Debug, Clone)]
pub(crate) struct CellGrid {
    h: f64,
    nx: usize,
    ny: usize,
    head: Vec<u32>,
    next: Vec<u32>,
    /// Largest radius stored, widening every query.
    r_max: f64,
}

impl CellGrid {
    /// A grid of square cells of side about `cell`, for `capacity` discs (a hint).
    pub fn new(width: f64, height: f64, cell: f64, capacity: usize) -> CellGrid {
        let h = cell.max(1e-9);
        let nx = ((width / h).ceil() as usize).max(1);
        let ny = ((height / h).ceil() as usize).max(1);
        CellGrid {
            h,
            nx,
            ny,
            head: vec![NONE; nx * ny],
            next: Vec::with_capacity(capacity),
            r_max: 0.0,
        }
    }

    /// Cell index of a coordinate along an axis of `n` cells (clamped).
    fn coord(&self, v: f64, n: usize) -> usize {
        let c = (v / self.h).floor();
        if c <= 0.0 {
            0
        } else {
            (c as usize).min(n - 1)
        }
    }

    /// Add disc `id` (ids must be added as 0, 1, 2, … in order) at `(x, y)` with radius `r`.
    pub fn insert(&mut self, id: usize, x: f64, y: f64, r: f64) {
        debug_assert_eq!(id, self.next.len());
        let c = self.coord(y, self.ny) * self.nx + self.coord(x, self.nx);
        self.next.push(self.head[c]);
        self.head[c] = id as u32;
        self.r_max = self.r_max.max(r);
    }

    /// Largest radius stored so far.
    pub fn r_max(&self) -> f64 {
        self.r_max
    }

    /// Call `f(id)` for every stored disc whose centre may lie within `reach` of `(x, y)`
    /// (a superset: whole cells are visited). The caller adds the stored radii to `reach`.
    pub fn for_each_near(&self, x: f64, y: f64, reach: f64, mut f: impl FnMut(usize)) {
        let i0 = self.coord(x - reach, self.nx);
        let i1 = self.coord(x + reach, self.nx);
        let j0 = self.coord(y - reach, self.ny);
        let j1 = self.coord(y + reach, self.ny);
        for j in j0..=j1 {
            let row = j * self.nx;
            for i in i0..=i1 {
                let mut k = self.head[row + i];
                while k != NONE {
                    f(k as usize);
                    k = self.next[k as usize];
                }
            }
        }
    }

    /// Like [`CellGrid::for_each_near`] but stops as soon as `f` returns `true`; returns
    /// whether it did.
    pub fn any_near(&self, x: f64, y: f64, reach: f64, mut f: impl FnMut(usize) -> bool) -> bool {
        let i0 = self.coord(x - reach, self.nx);
        let i1 = self.coord(x + reach, self.nx);
        let j0 = self.coord(y - reach, self.ny);
        let j1 = self.coord(y + reach, self.ny);
        for j in j0..=j1 {
            let row = j * self.nx;
            for i in i0..=i1 {
                let mut k = self.head[row + i];
                while k != NONE {
                    if f(k as usize) {
                        return true;
                    }
                    k = self.next[k as usize];
                }
            }
        }
        false
    }
}

/// Discs stored with a grid: the common state of aggregate insertion and filler placement.
#[derive(Debug, Clone)]
pub(crate) struct DiscSet {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub r: Vec<f64>,
    pub grid: CellGrid,
}

impl DiscSet {
    /// An empty set over the specimen with the given cell size.
    pub fn new(width: f64, height: f64, cell: f64, capacity: usize) -> DiscSet {
        DiscSet {
            x: Vec::with_capacity(capacity),
            y: Vec::with_capacity(capacity),
            r: Vec::with_capacity(capacity),
            grid: CellGrid::new(width, height, cell, capacity),
        }
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Store a disc; returns its index.
    pub fn push(&mut self, x: f64, y: f64, r: f64) -> usize {
        let id = self.x.len();
        self.x.push(x);
        self.y.push(y);
        self.r.push(r);
        self.grid.insert(id, x, y, r);
        id
    }

    /// Whether a disc `(x, y, r)` overlaps no stored disc by more than `tol` (absolute, mm).
    pub fn is_free(&self, x: f64, y: f64, r: f64, tol: f64) -> bool {
        let reach = r + self.grid.r_max();
        !self.grid.any_near(x, y, reach, |k| {
            let lim = self.r[k] + r - tol;
            if lim <= 0.0 {
                return false;
            }
            let (dx, dy) = (self.x[k] - x, self.y[k] - y);
            dx * dx + dy * dy < lim * lim
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_neighbour() {
        let mut s = DiscSet::new(10.0, 10.0, 1.0, 0);
        for k in 0..100 {
            let (x, y) = ((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5);
            s.push(x, y, 0.5);
        }
        let mut found = Vec::new();
        s.grid.for_each_near(5.0, 5.0, 1.0 + 0.5, |k| found.push(k));
        let close = (0..100)
            .filter(|&k| (s.x[k] - 5.0).hypot(s.y[k] - 5.0) <= 1.5)
            .count();
        assert!(found.len() >= close);
        assert!(!s.is_free(5.0, 5.0, 0.5, 1e-9));
        // Tangent to its neighbours: free within the tolerance.
        let mut t = DiscSet::new(10.0, 10.0, 1.0, 0);
        t.push(2.0, 2.0, 0.5);
        assert!(t.is_free(3.0, 2.0, 0.5, 1e-9));
        assert!(!t.is_free(2.9, 2.0, 0.5, 1e-9));
    }
}
