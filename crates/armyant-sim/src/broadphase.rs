//! A uniform grid of obstacle indices: the broadphase that lets a query touch
//! only the obstacles near it.
//!
//! Each cell lists the obstacles whose bounding box overlaps it (compressed
//! sparse rows: `starts` / `items`). A query over a box visits the cells the
//! box overlaps. An obstacle listed in several of those cells is reported
//! once, by the "reference point" rule: only the cell that holds the min
//! corner of (query box ∩ obstacle box) reports it. No scratch memory, no
//! sorting, no per-query allocation.

use armyant_core::Real;
use parry2d_f64::bounding_volume::Aabb;

/// Most cells along one axis; bounds memory for huge, sparse worlds.
const MAX_CELLS_PER_AXIS: usize = 1024;

/// An axis-aligned query box `[min_x, max_x] × [min_y, max_y]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct QueryBox {
    pub(crate) min_x: Real,
    pub(crate) min_y: Real,
    pub(crate) max_x: Real,
    pub(crate) max_y: Real,
}

impl QueryBox {
    #[inline]
    pub(crate) fn overlaps(&self, a: &Aabb) -> bool {
        a.mins.x <= self.max_x
            && a.maxs.x >= self.min_x
            && a.mins.y <= self.max_y
            && a.maxs.y >= self.min_y
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Grid {
    min_x: Real,
    min_y: Real,
    max_x: Real,
    max_y: Real,
    inv_cell: Real,
    cell: Real,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// A grid over `extent` (or the union of the boxes when `None`) holding
    /// every box's index. `cell` overrides the automatic cell size.
    pub(crate) fn build(aabbs: &[Aabb], extent: Option<QueryBox>, cell: Option<Real>) -> Grid {
        let mut ext = extent.unwrap_or(QueryBox {
            min_x: Real::INFINITY,
            min_y: Real::INFINITY,
            max_x: Real::NEG_INFINITY,
            max_y: Real::NEG_INFINITY,
        });
        for a in aabbs {
            ext.min_x = ext.min_x.min(a.mins.x);
            ext.min_y = ext.min_y.min(a.mins.y);
            ext.max_x = ext.max_x.max(a.maxs.x);
            ext.max_y = ext.max_y.max(a.maxs.y);
        }
        if !(ext.min_x.is_finite()
            && ext.min_y.is_finite()
            && ext.max_x.is_finite()
            && ext.max_y.is_finite())
        {
            ext = QueryBox {
                min_x: 0.0,
                min_y: 0.0,
                max_x: 1.0,
                max_y: 1.0,
            };
        }
        let w = (ext.max_x - ext.min_x).max(Real::MIN_POSITIVE);
        let h = (ext.max_y - ext.min_y).max(Real::MIN_POSITIVE);
        let cell = match cell {
            Some(c) if c.is_finite() && c > 0.0 => c,
            _ => auto_cell_size(aabbs, w, h),
        };
        let cell = cell
            .max(w / MAX_CELLS_PER_AXIS as Real)
            .max(h / MAX_CELLS_PER_AXIS as Real);
        let nx = ((w / cell).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let ny = ((h / cell).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let mut grid = Grid {
            min_x: ext.min_x,
            min_y: ext.min_y,
            max_x: ext.max_x,
            max_y: ext.max_y,
            inv_cell: 1.0 / cell,
            cell,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        // Two passes (count, then fill) give the compressed rows directly.
        let mut counts = vec![0u32; nx * ny];
        for a in aabbs {
            grid.for_cells_of(a, |c| counts[c] += 1);
        }
        let mut acc = 0u32;
        for (c, n) in counts.iter().enumerate() {
            grid.starts[c] = acc;
            acc += n;
        }
        grid.starts[nx * ny] = acc;
        grid.items = vec![0; acc as usize];
        let mut fill: Vec<u32> = grid.starts[..nx * ny].to_vec();
        for (i, a) in aabbs.iter().enumerate() {
            let mut cells = Vec::new();
            grid.for_cells_of(a, |c| cells.push(c));
            for c in cells {
                grid.items[fill[c] as usize] = i as u32;
                fill[c] += 1;
            }
        }
        grid
    }

    /// The cell edge length in metres.
    pub(crate) fn cell_size(&self) -> Real {
        self.cell
    }

    fn for_cells_of(&self, a: &Aabb, mut f: impl FnMut(usize)) {
        let q = QueryBox {
            min_x: a.mins.x,
            min_y: a.mins.y,
            max_x: a.maxs.x,
            max_y: a.maxs.y,
        };
        if let Some((x0, y0, x1, y1)) = self.range(&q) {
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    f(iy * self.nx + ix);
                }
            }
        }
    }

    #[inline]
    fn cell_x(&self, x: Real) -> usize {
        // `as` saturates (negative → 0), `min` clamps the far side.
        (((x - self.min_x) * self.inv_cell) as usize).min(self.nx - 1)
    }

    #[inline]
    fn cell_y(&self, y: Real) -> usize {
        (((y - self.min_y) * self.inv_cell) as usize).min(self.ny - 1)
    }

    /// The inclusive cell range a box overlaps, or `None` when it misses the
    /// grid (or holds NaN).
    #[inline]
    fn range(&self, q: &QueryBox) -> Option<(usize, usize, usize, usize)> {
        if !(q.max_x >= self.min_x
            && q.min_x <= self.max_x
            && q.max_y >= self.min_y
            && q.min_y <= self.max_y)
        {
            return None;
        }
        Some((
            self.cell_x(q.min_x),
            self.cell_y(q.min_y),
            self.cell_x(q.max_x),
            self.cell_y(q.max_y),
        ))
    }

    /// Calls `f(index)` once for every box (of those given to `build`) that
    /// overlaps `q`. `f` returns `false` to stop early.
    #[inline]
    pub(crate) fn query(&self, aabbs: &[Aabb], q: &QueryBox, mut f: impl FnMut(usize) -> bool) {
        let Some((x0, y0, x1, y1)) = self.range(q) else {
            return;
        };
        for iy in y0..=y1 {
            let row = iy * self.nx;
            for ix in x0..=x1 {
                let c = row + ix;
                let (s, e) = (self.starts[c] as usize, self.starts[c + 1] as usize);
                for &id in &self.items[s..e] {
                    let id = id as usize;
                    let a = &aabbs[id];
                    if !q.overlaps(a) {
                        continue;
                    }
                    // Reference-point dedupe: report only from the cell holding
                    // the min corner of the overlap.
                    if self.cell_x(q.min_x.max(a.mins.x)) != ix
                        || self.cell_y(q.min_y.max(a.mins.y)) != iy
                    {
                        continue;
                    }
                    if !f(id) {
                        return;
                    }
                }
            }
        }
    }

    /// Visits cells in rings of growing Chebyshev radius around the cell of
    /// `(x, y)`; `f(ids, ring_min_distance)` sees each ring's items (possibly
    /// repeated across cells) and returns `false` to stop. Returns `false`
    /// when the point is outside the grid (the caller then scans everything).
    pub(crate) fn rings(&self, x: Real, y: Real, mut f: impl FnMut(&[u32], Real) -> bool) -> bool {
        if !(x >= self.min_x && x <= self.max_x && y >= self.min_y && y <= self.max_y) {
            return false;
        }
        let (cx, cy) = (self.cell_x(x) as isize, self.cell_y(y) as isize);
        let max_ring = self.nx.max(self.ny) as isize;
        for k in 0..=max_ring {
            // Every cell of ring k is at least (k − 1)·cell away from the point.
            let lower = ((k - 1).max(0) as Real) * self.cell;
            let mut cells_seen = false;
            for iy in (cy - k).max(0)..=(cy + k).min(self.ny as isize - 1) {
                for ix in (cx - k).max(0)..=(cx + k).min(self.nx as isize - 1) {
                    if (iy - cy).abs() != k && (ix - cx).abs() != k {
                        continue;
                    }
                    let c = iy as usize * self.nx + ix as usize;
                    let ids = &self.items[self.starts[c] as usize..self.starts[c + 1] as usize];
                    cells_seen = true;
                    if !f(ids, lower) {
                        return true;
                    }
                }
            }
            if !cells_seen {
                break;
            }
        }
        true
    }
}

/// Automatic cell size: about two obstacles' worth of area per cell, but no
/// smaller than the typical obstacle, so most obstacles sit in 1–4 cells.
fn auto_cell_size(aabbs: &[Aabb], w: Real, h: Real) -> Real {
    if aabbs.is_empty() {
        return w.max(h);
    }
    let mut sizes: Vec<Real> = aabbs
        .iter()
        .map(|a| (a.maxs.x - a.mins.x).max(a.maxs.y - a.mins.y))
        .collect();
    sizes.sort_by(Real::total_cmp);
    let median = sizes[sizes.len() / 2];
    let per_obstacle = (w * h / aabbs.len() as Real).sqrt();
    (0.5 * per_obstacle).max(median).max(Real::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry2d_f64::math::Vector;

    fn boxes() -> Vec<Aabb> {
        (0..60)
            .map(|i| {
                let (x, y) = ((i * 37 % 100) as Real, (i * 53 % 100) as Real);
                let s = 0.5 + (i % 7) as Real * 1.3;
                Aabb::new(Vector::new(x, y), Vector::new(x + s, y + 0.7 * s))
            })
            .collect()
    }

    #[test]
    fn a_query_reports_every_overlapping_box_exactly_once() {
        let aabbs = boxes();
        let grid = Grid::build(&aabbs, None, Some(3.0));
        for k in 0..200 {
            let (x, y) = ((k * 13 % 110) as Real - 5.0, (k * 29 % 110) as Real - 5.0);
            let q = QueryBox {
                min_x: x,
                min_y: y,
                max_x: x + (k % 9) as Real,
                max_y: y + (k % 5) as Real,
            };
            let mut got = Vec::new();
            grid.query(&aabbs, &q, |id| {
                got.push(id);
                true
            });
            let mut sorted = got.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), got.len(), "duplicates in {got:?}");
            let want: Vec<usize> = (0..aabbs.len())
                .filter(|&i| q.overlaps(&aabbs[i]))
                .collect();
            assert_eq!(sorted, want);
        }
    }

    #[test]
    fn a_query_outside_the_grid_or_with_nan_reports_nothing() {
        let aabbs = boxes();
        let grid = Grid::build(&aabbs, None, None);
        for q in [
            QueryBox {
                min_x: 500.0,
                min_y: 500.0,
                max_x: 501.0,
                max_y: 501.0,
            },
            QueryBox {
                min_x: Real::NAN,
                min_y: 0.0,
                max_x: 1.0,
                max_y: 1.0,
            },
        ] {
            grid.query(&aabbs, &q, |id| panic!("reported {id}"));
        }
    }
}
