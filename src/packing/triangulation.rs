//! Delaunay triangulation of the particle centres (SPEC §4.3), by `spade`, reduced to what the
//! contact stage needs: every edge with the two vertices opposite to it (one on the hull).

use crate::error::PackingError;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// Marks "no opposite vertex" (the outer side of a hull edge).
pub(crate) const NO_VERTEX: u32 = u32::MAX;

/// One Delaunay edge `i < j` and the third vertices of its (at most two) triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct DelaunayEdge {
    pub i: u32,
    pub j: u32,
    pub opposite: [u32; 2],
}

/// A centre carrying its particle index through the triangulation.
#[derive(Debug, Clone, Copy)]
struct Centre {
    p: Point2<f64>,
    id: u32,
}

impl HasPosition for Centre {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// Delaunay edges of the points `(x[k], y[k])`, sorted by `(i, j)`. Errors if two centres
/// coincide (a packing bug, never expected after relaxation).
pub(crate) fn delaunay_edges(x: &[f64], y: &[f64]) -> Result<Vec<DelaunayEdge>, PackingError> {
    let centres: Vec<Centre> = (0..x.len())
        .map(|k| Centre {
            p: Point2::new(x[k], y[k]),
            id: k as u32,
        })
        .collect();
    let n = centres.len();
    let t: DelaunayTriangulation<Centre> = DelaunayTriangulation::bulk_load(centres)
        .map_err(|e| PackingError::Impossible(format!("triangulation of the centres: {e:?}")))?;
    if t.num_vertices() != n {
        return Err(PackingError::Impossible(format!(
            "triangulation of the centres: {} of {n} centres coincide with another",
            n - t.num_vertices()
        )));
    }
    let mut edges: Vec<DelaunayEdge> = t
        .undirected_edges()
        .map(|e| {
            let [a, b] = e.vertices();
            let d = e.as_directed();
            let opp = |v: Option<spade::handles::VertexHandle<'_, Centre>>| {
                v.map_or(NO_VERTEX, |v| v.data().id)
            };
            let (o1, o2) = (opp(d.opposite_vertex()), opp(d.rev().opposite_vertex()));
            let (i, j) = (a.data().id, b.data().id);
            DelaunayEdge {
                i: i.min(j),
                j: i.max(j),
                opposite: [o1.min(o2), o1.max(o2)],
            }
        })
        .collect();
    edges.sort_unstable_by_key(|e| (e.i, e.j));
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_centre() {
        let x = [0.0, 1.0, 1.0, 0.0, 0.5];
        let y = [0.0, 0.0, 1.0, 1.0, 0.5];
        let e = delaunay_edges(&x, &y).unwrap();
        // Four hull edges and four spokes.
        assert_eq!(e.len(), 8);
        let hull = e.iter().filter(|e| e.opposite[1] == NO_VERTEX).count();
        assert_eq!(hull, 4);
        assert!(e.iter().all(|e| e.i < e.j));
    }
}
