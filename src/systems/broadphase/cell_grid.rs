//! The cell grid of the small particles: cells at least one cutoff (bed diameter + skin)
//! wide, periodic in x and z, covering the particles' height range in y (the top layer
//! collects everything above a cap, so a particle ejected far above the bed costs one tall
//! cell, not millions of empty ones). Cells are ranked along a Morton curve; sorting the
//! particles by cell rank gives the storage order, so every cell is a contiguous slot range.
//! Wide beds (at least [`COLUMN_ORDER_FROM`] columns) rank by column instead: a 2-D Morton
//! curve over (x, z), each column's cells bottom to top, so that a particle's partners above
//! and below lie within its own column (~60 particles on the chute) and fewer of them lie far
//! along the curve. The order depends on the grid only, never on the thread count.

use super::counting_sort::counting_sort;
use crate::team::{self, SharedMut};
use glam::DVec3;

/// Grid geometry and per-cell slot ranges.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    pub nx: usize,
    pub ny: usize,
    pub nz: usize,
    /// Cell sizes [m].
    pub cx: f64,
    pub cy: f64,
    pub cz: f64,
    /// Bottom of the lowest layer [m].
    pub y0: f64,
    /// Morton rank of each cell (linear index `(iy nz + iz) nx + ix`).
    pub rank: Vec<u32>,
    /// Slot range of each cell by rank: `start[r]..start[r + 1]`.
    pub start: Vec<u32>,
    /// Cell (linear index) of each small particle, storage order.
    pub cell_of: Vec<u32>,
    /// The cells in the order before the last sort (workspace).
    cell_ws: Vec<u32>,
    dims: (usize, usize, usize),
}

/// Spread the low 21 bits of `v` three apart.
fn spread3(mut v: u64) -> u64 {
    v &= 0x1f_ffff;
    v = (v | (v << 32)) & 0x1f00000000ffff;
    v = (v | (v << 16)) & 0x1f0000ff0000ff;
    v = (v | (v << 8)) & 0x100f00f00f00f00f;
    v = (v | (v << 4)) & 0x10c30c30c30c30c3;
    v = (v | (v << 2)) & 0x1249249249249249;
    v
}

/// Spread the low 32 bits of `v` two apart.
fn spread2(mut v: u64) -> u64 {
    v &= 0xffff_ffff;
    v = (v | (v << 16)) & 0x0000_ffff_0000_ffff;
    v = (v | (v << 8)) & 0x00ff_00ff_00ff_00ff;
    v = (v | (v << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
    v = (v | (v << 2)) & 0x3333_3333_3333_3333;
    v = (v | (v << 1)) & 0x5555_5555_5555_5555;
    v
}

/// Columns (nx nz) from which the cells are ranked by column. Measured on the chute scenes
/// (`bench scenes/scaling/chute_S.ron --tile-from RUN`, alternating with the Morton order):
/// 1M (17,689 columns) 1.062 / 1.005 on one / two threads (6 pairs each against the
/// committed binary; 1.025 / 1.025 in 4 pairs before), 256k (4,356) 1.003 / 1.004 on one
/// thread; on chute25 (256 columns) the column order ran 1.011 / 0.967 on one / two
/// threads (its two force blocks then meet on two full-height planes instead of one
/// horizontal one), so small beds keep the 3-D Morton curve.
pub const COLUMN_ORDER_FROM: usize = 4096;

impl CellGrid {
    pub fn ncells(&self) -> usize {
        self.nx * self.ny * self.nz
    }

    #[inline]
    pub fn linear(&self, ix: usize, iy: usize, iz: usize) -> usize {
        (iy * self.nz + iz) * self.nx + ix
    }

    /// Cell coordinates of a (wrapped) point.
    #[inline]
    pub fn coords(&self, p: DVec3) -> (usize, usize, usize) {
        let ix = ((p.x / self.cx) as isize).clamp(0, self.nx as isize - 1) as usize;
        let iz = ((p.z / self.cz) as isize).clamp(0, self.nz as isize - 1) as usize;
        let fy = ((p.y - self.y0) / self.cy).floor();
        let iy = if fy.is_nan() {
            0
        } else {
            (fy.max(0.0) as usize).min(self.ny - 1)
        };
        (ix, iy, iz)
    }

    /// Size the grid for cutoff `cut` over the wrapped points `x` (periodic lengths lx, lz).
    /// The number of layers is capped at `max_layers`; the top layer then reaches up to the
    /// highest point.
    pub fn resize(&mut self, x: &[DVec3], lx: f64, lz: f64, cut: f64, max_layers: usize) {
        let nx = ((lx / cut).floor() as usize).max(1);
        let nz = ((lz / cut).floor() as usize).max(1);
        let (mut ymin, mut ymax) = super::y_range(x);
        if !ymin.is_finite() {
            ymin = 0.0;
            ymax = 0.0;
        }
        let ny = (((ymax - ymin) / cut).floor() as usize + 1).clamp(1, max_layers.max(1));
        self.nx = nx;
        self.nz = nz;
        self.ny = ny;
        self.cx = lx / nx as f64;
        self.cz = lz / nz as f64;
        self.cy = cut;
        self.y0 = ymin;
        if self.dims != (nx, ny, nz) {
            self.dims = (nx, ny, nz);
            let columns = nx * nz >= COLUMN_ORDER_FROM;
            let mut order: Vec<(u64, u32)> = Vec::with_capacity(self.ncells());
            for iy in 0..ny {
                for iz in 0..nz {
                    for ix in 0..nx {
                        // column: the 2-D Morton code above the layer (ny < 2^20: at most
                        // 4 n / columns + 16 layers with n < 2^28 particles and at least
                        // 4096 columns)
                        let code = if columns {
                            ((spread2(ix as u64) | (spread2(iz as u64) << 1)) << 20) | iy as u64
                        } else {
                            spread3(ix as u64)
                                | (spread3(iy as u64) << 1)
                                | (spread3(iz as u64) << 2)
                        };
                        order.push((code, self.linear(ix, iy, iz) as u32));
                    }
                }
            }
            order.sort_unstable();
            self.rank = vec![0; self.ncells()];
            for (r, &(_, lin)) in order.iter().enumerate() {
                self.rank[lin as usize] = r as u32;
            }
        }
    }

    /// Counting sort of the points by cell rank: fills `perm` (new slot → old slot), the cell
    /// ranges, and `cell_of` in the new order. Stable, so equal cells keep their order. The
    /// cells and the sort run on the step's team for many points (same result).
    pub fn sort(&mut self, x: &[DVec3], perm: &mut Vec<u32>, counts: &mut Vec<u32>) {
        let n = x.len();
        let parallel = team::worth(n);
        // each point's cell, in the old order
        let mut cell_old = std::mem::take(&mut self.cell_ws);
        cell_old.clear();
        cell_old.resize(n, 0);
        let op = SharedMut::new(&mut cell_old);
        let g = &*self;
        let find = |tid: usize, m: usize| {
            let r = team::share(tid, m, n);
            // SAFETY: thread tid alone writes the cells of its share r.
            let c = unsafe { op.slice(r.start, r.end) };
            for (k, p) in c.iter_mut().zip(&x[r]) {
                let (ix, iy, iz) = g.coords(*p);
                *k = g.linear(ix, iy, iz) as u32;
            }
        };
        team::run_if(parallel, &find);
        let mut cell_new = std::mem::take(&mut self.cell_of);
        cell_new.clear();
        cell_new.resize(n, 0);
        perm.clear();
        perm.resize(n, 0);
        let (pp, np) = (SharedMut::new(perm), SharedMut::new(&mut cell_new));
        let (rank, old) = (&self.rank, &cell_old);
        let mut start = std::mem::take(&mut self.start);
        counting_sort(
            n,
            self.ncells(),
            parallel,
            &|i| rank[old[i] as usize] as usize,
            &mut start,
            counts,
            // SAFETY: each place k is handed out once (see `counting_sort`).
            &|i, k| unsafe {
                pp.slice(k, k + 1)[0] = i as u32;
                np.slice(k, k + 1)[0] = old[i];
            },
        );
        self.start = start;
        self.cell_of = cell_new;
        self.cell_ws = cell_old;
    }

    /// Slot range of the cell at linear index `lin`.
    #[inline]
    pub fn range(&self, lin: usize) -> (usize, usize) {
        let r = self.rank[lin] as usize;
        (self.start[r] as usize, self.start[r + 1] as usize)
    }

    /// Cell coordinates of a linear index.
    #[inline]
    pub fn unlinear(&self, lin: usize) -> (usize, usize, usize) {
        let ix = lin % self.nx;
        let rest = lin / self.nx;
        (ix, rest / self.nz, rest % self.nz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_grids_rank_cells_by_column_bottom_to_top() {
        for (side, columns) in [(64usize, true), (16, false)] {
            let mut g = CellGrid::default();
            let l = side as f64;
            // cells of 1 × 1 × 1 over a box of side × 12 × side
            let pts = [DVec3::new(0.5, 0.0, 0.5), DVec3::new(0.5, 11.5, 0.5)];
            g.resize(&pts, l, l, 1.0, 100);
            assert_eq!((g.nx, g.ny, g.nz), (side, 12, side));
            assert_eq!(g.nx * g.nz >= COLUMN_ORDER_FROM, columns);
            // a permutation of the cells
            let mut seen = vec![false; g.ncells()];
            for &r in &g.rank {
                assert!(!seen[r as usize]);
                seen[r as usize] = true;
            }
            // by column: a column's cells have consecutive ranks, bottom first
            let col = |ix, iz| (0..g.ny).map(move |iy| (ix, iy, iz));
            let by_column = (0..side).all(|ix| {
                (0..side).all(|iz| {
                    let r0 = g.rank[g.linear(ix, 0, iz)];
                    col(ix, iz).all(|(x, y, z)| g.rank[g.linear(x, y, z)] == r0 + y as u32)
                })
            });
            assert_eq!(by_column, columns);
            if columns {
                // the columns follow a 2-D Morton curve: (0, 0), (1, 0), (0, 1), (1, 1), (2, 0)
                let ny = g.ny as u32;
                let first = |ix, iz| g.rank[g.linear(ix, 0, iz)] / ny;
                let order = [(0, 0), (1, 0), (0, 1), (1, 1), (2, 0)].map(|(x, z)| first(x, z));
                assert_eq!(order, [0, 1, 2, 3, 4]);
            }
        }
    }

    #[test]
    fn sort_groups_points_by_cell() {
        let mut g = CellGrid::default();
        let pts: Vec<DVec3> = (0..200)
            .map(|i| {
                let f = i as f64;
                DVec3::new((f * 0.37) % 1.0, (f * 0.11) % 2.0, (f * 0.73) % 1.0)
            })
            .collect();
        g.resize(&pts, 1.0, 1.0, 0.3, 100);
        let (mut perm, mut counts) = (vec![], vec![]);
        g.sort(&pts, &mut perm, &mut counts);
        let mut seen = vec![false; pts.len()];
        for lin in 0..g.ncells() {
            let (a, b) = g.range(lin);
            for k in a..b {
                let p = pts[perm[k] as usize];
                let (ix, iy, iz) = g.coords(p);
                assert_eq!(g.linear(ix, iy, iz), lin);
                assert_eq!(g.cell_of[k] as usize, lin);
                seen[perm[k] as usize] = true;
            }
        }
        assert!(seen.iter().all(|&s| s));
    }
}
