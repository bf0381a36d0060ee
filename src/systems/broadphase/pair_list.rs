//! The half Verlet list of the small (bed-sized) particles, built from the cell grid.
//!
//! Row i (storage order) holds the partners j found in i's own cell (after i) and in the 13
//! forward neighbour cells, with the periodic image code of j, for all pairs closer than
//! R_i + R_j + skin. Within a row the partners in i's force block come first (`nin[i]` of
//! them), then the partners in other blocks ("cross" pairs). A cross pair's force on j goes
//! through a buffer slot and is gathered per particle in slot order afterwards, so that the
//! summation order of every force is fixed by the list alone, not by the thread count.

use super::cell_grid::CellGrid;
use glam::DVec3;

/// j index bits of a list entry; the top 4 bits hold the image code.
pub const J_MASK: u32 = (1 << 28) - 1;
/// Image code of "no shift".
pub const NO_SHIFT: u32 = 4;

/// Image code of shifts (sx, sz) ∈ {−1, 0, 1}².
#[inline]
pub fn shift_code(sx: i32, sz: i32) -> u32 {
    ((sx + 1) * 3 + (sz + 1)) as u32
}

/// The 9 image shift vectors, by code.
pub fn shift_table(lx: f64, lz: f64) -> [DVec3; 9] {
    let mut t = [DVec3::ZERO; 9];
    for sx in -1..=1 {
        for sz in -1..=1 {
            t[shift_code(sx, sz) as usize] = DVec3::new(sx as f64 * lx, 0.0, sz as f64 * lz);
        }
    }
    t
}

/// The small–small list in CSR form.
#[derive(Debug, Default, Clone)]
pub struct SsList {
    /// Row starts, `n_small + 1`.
    pub start: Vec<u32>,
    /// In-block entries at the head of each row.
    pub nin: Vec<u32>,
    /// `j | code << 28`.
    pub nbr: Vec<u32>,
    /// ξ per entry (empty for laws without history).
    pub hist: Vec<DVec3>,
    /// Row (slot i) of each entry, so the force scan runs over entries without a loop per
    /// row (short rows made the inner loop's exit mispredict once per particle).
    pub owner: Vec<u32>,
    /// First cross slot of each row, `n_small + 1`.
    pub cross_start: Vec<u32>,
    /// Per particle j: the cross slots whose force acts on j, `n_small + 1` starts.
    pub gather_start: Vec<u32>,
    pub gather_slot: Vec<u32>,
    /// Cross-pair force on the row particle (the partner receives −f) [N].
    pub cross_f: Vec<DVec3>,
    /// Cross-pair torque on the partner [N m].
    pub cross_t: Vec<DVec3>,
    tmp: Vec<u32>,
}

/// Forward half of the 26 neighbour offsets: (dy > 0) or (dy = 0, dz > 0) or (dy = dz = 0, dx > 0).
const FORWARD: [(i32, i32, i32); 13] = [
    (1, 0, 0),
    (-1, 0, 1),
    (0, 0, 1),
    (1, 0, 1),
    (-1, 1, -1),
    (0, 1, -1),
    (1, 1, -1),
    (-1, 1, 0),
    (0, 1, 0),
    (1, 1, 0),
    (-1, 1, 1),
    (0, 1, 1),
    (1, 1, 1),
];

impl SsList {
    pub fn n_pairs(&self) -> usize {
        self.nbr.len()
    }
    pub fn n_cross(&self) -> usize {
        self.cross_f.len()
    }

    /// Build from the sorted small particles `x` (wrapped, storage order = cell order).
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &mut self,
        grid: &CellGrid,
        x: &[DVec3],
        radius: &[f64],
        skin: f64,
        lx: f64,
        lz: f64,
        block: usize,
        history: bool,
    ) {
        let n = x.len();
        self.start.clear();
        self.nin.clear();
        self.nbr.clear();
        self.cross_start.clear();
        self.start.reserve(n + 1);
        self.cross_start.reserve(n + 1);
        let mut n_cross = 0u32;
        let (nx, ny, nz) = (grid.nx as i32, grid.ny as i32, grid.nz as i32);
        // the particles are stored in cell order: walk the cells, find each cell's forward
        // neighbour ranges once, then the rows of its particles
        let mut hood: Vec<(usize, usize, u32, DVec3)> = Vec::with_capacity(13);
        let mut i = 0usize;
        while i < n {
            let lin = grid.cell_of[i] as usize;
            let (_, cell_end) = grid.range(lin);
            let (ix, iy, iz) = grid.unlinear(lin);
            hood.clear();
            for &(dx, dy, dz) in &FORWARD {
                let jy = iy as i32 + dy;
                if jy < 0 || jy >= ny {
                    continue;
                }
                let (mut jx, mut jz, mut sx, mut sz) = (ix as i32 + dx, iz as i32 + dz, 0, 0);
                if jx < 0 {
                    jx += nx;
                    sx = -1;
                } else if jx >= nx {
                    jx -= nx;
                    sx = 1;
                }
                if jz < 0 {
                    jz += nz;
                    sz = -1;
                } else if jz >= nz {
                    jz -= nz;
                    sz = 1;
                }
                let (a, b) = grid.range(grid.linear(jx as usize, jy as usize, jz as usize));
                if b > a {
                    hood.push((
                        a,
                        b,
                        shift_code(sx, sz),
                        DVec3::new(sx as f64 * lx, 0.0, sz as f64 * lz),
                    ));
                }
            }
            while i < cell_end {
                self.start.push(self.nbr.len() as u32);
                self.cross_start.push(n_cross);
                self.tmp.clear();
                let bi = i / block;
                let (b_lo, b_hi) = (bi * block, (bi + 1) * block);
                let xi = x[i];
                let ri = radius[i] + skin;
                let mut nin = 0u32;
                let mut take =
                    |j: usize, code: u32, shift: DVec3, nbr: &mut Vec<u32>, tmp: &mut Vec<u32>| {
                        // SAFETY: j comes from a cell range, within 0..n
                        let (xj, rj) = unsafe { (*x.get_unchecked(j), *radius.get_unchecked(j)) };
                        let r = xi - xj - shift;
                        let c = ri + rj;
                        if r.length_squared() < c * c {
                            let e = j as u32 | (code << 28);
                            if j >= b_lo && j < b_hi {
                                nbr.push(e);
                                nin += 1;
                            } else {
                                tmp.push(e);
                            }
                        }
                    };
                for j in (i + 1)..cell_end {
                    take(j, NO_SHIFT, DVec3::ZERO, &mut self.nbr, &mut self.tmp);
                }
                for &(a, b, code, shift) in &hood {
                    for j in a..b {
                        take(j, code, shift, &mut self.nbr, &mut self.tmp);
                    }
                }
                self.nin.push(nin);
                n_cross += self.tmp.len() as u32;
                self.nbr.extend_from_slice(&self.tmp);
                i += 1;
            }
        }
        self.start.push(self.nbr.len() as u32);
        self.cross_start.push(n_cross);
        // gather index: cross slots by target particle, in slot order
        self.gather_start.clear();
        self.gather_start.resize(n + 1, 0);
        for i in 0..n {
            let p0 = (self.start[i] + self.nin[i]) as usize;
            for p in p0..self.start[i + 1] as usize {
                let j = (self.nbr[p] & J_MASK) as usize;
                self.gather_start[j + 1] += 1;
            }
        }
        for j in 0..n {
            self.gather_start[j + 1] += self.gather_start[j];
        }
        self.gather_slot.clear();
        self.gather_slot.resize(n_cross as usize, 0);
        let mut fill = self.gather_start.clone();
        for i in 0..n {
            let p0 = (self.start[i] + self.nin[i]) as usize;
            for (k, p) in (p0..self.start[i + 1] as usize).enumerate() {
                let j = (self.nbr[p] & J_MASK) as usize;
                self.gather_slot[fill[j] as usize] = self.cross_start[i] + k as u32;
                fill[j] += 1;
            }
        }
        self.cross_f.clear();
        self.cross_f.resize(n_cross as usize, DVec3::ZERO);
        self.cross_t.clear();
        self.cross_t.resize(n_cross as usize, DVec3::ZERO);
        self.owner.clear();
        self.owner.reserve(self.nbr.len());
        for i in 0..self.start.len().saturating_sub(1) {
            let len = (self.start[i + 1] - self.start[i]) as usize;
            self.owner.extend(std::iter::repeat_n(i as u32, len));
        }
        self.hist.clear();
        if history {
            self.hist.resize(self.nbr.len(), DVec3::ZERO);
        }
    }
}
