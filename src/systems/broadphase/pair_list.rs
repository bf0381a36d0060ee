//! The half Verlet list of the small (bed-sized) particles, built from the cell grid.
//!
//! Row i (storage order) holds the partners j found in i's own cell (after i) and in the 13
//! forward neighbour cells, with the periodic image code of j, for all pairs closer than
//! R_i + R_j + skin. Within a row the partners in i's force block come first (`nin[i]` of
//! them), then the partners in other blocks ("cross" pairs). A touching cross pair's force on
//! j is recorded by its block ([`CrossShare`], in list order) and added to j by the thread
//! that owns j at the end of the step, records in block order: each particle's sum runs in
//! list order whatever the thread count.

use super::cell_grid::CellGrid;
use crate::systems::team::{self, SharedMut};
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
    /// Cross entries before each row, `n_small + 1` (the last is the total).
    pub cross_start: Vec<u32>,
    /// Per force block: the touching cross pairs of the last evaluation, in list order
    /// (capacity: the block's cross entries, so the step never allocates).
    pub shares: Vec<Vec<CrossShare>>,
    /// Per force block: the smallest and one past the largest partner slot of its cross
    /// entries (its shares act only there; empty when it has none).
    pub share_span: Vec<(u32, u32)>,
    /// Per-thread row buffers of the parallel build (workspace).
    parts: Vec<RowPart>,
}

/// The force of a touching cross pair on its partner `j` (−f) and the torque on `j` [N, N m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossShare {
    pub j: u32,
    pub f: DVec3,
    pub t: DVec3,
}

/// The rows one thread found: entries with starts relative to the part.
#[derive(Debug, Default, Clone)]
struct RowPart {
    nbr: Vec<u32>,
    tmp: Vec<u32>,
    hood: Vec<(usize, usize, u32, DVec3)>,
    n_cross: u32,
    offset: usize,
    cross_offset: u32,
}

/// Rows per thread below which the list is built on one thread.
pub const PARALLEL_ROWS: usize = 4096;

/// What the row search reads.
struct Geo<'a> {
    grid: &'a CellGrid,
    x: &'a [DVec3],
    radius: &'a [f64],
    skin: f64,
    lx: f64,
    lz: f64,
    block: usize,
}

/// The 13 forward neighbour cells of cell `lin` that hold particles: (slot range, image
/// code, image shift).
fn forward_hood(g: &Geo, lin: usize, hood: &mut Vec<(usize, usize, u32, DVec3)>) {
    let grid = g.grid;
    let (nx, ny, nz) = (grid.nx as i32, grid.ny as i32, grid.nz as i32);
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
                DVec3::new(sx as f64 * g.lx, 0.0, sz as f64 * g.lz),
            ));
        }
    }
}

/// Rows `i0 .. i0 + start.len()` into `part` (in-block partners first, then cross ones);
/// `start`, `nin`, `cross` get each row's start, in-block count and first cross slot,
/// relative to the part.
fn rows(
    g: &Geo,
    i0: usize,
    part: &mut RowPart,
    start: &mut [u32],
    nin_out: &mut [u32],
    cross: &mut [u32],
) {
    let (x, radius, block) = (g.x, g.radius, g.block);
    let i1 = i0 + start.len();
    part.nbr.clear();
    part.n_cross = 0;
    let mut hood = std::mem::take(&mut part.hood);
    // the particles are stored in cell order: walk the cells, find each cell's forward
    // neighbour ranges once, then the rows of its particles
    let mut i = i0;
    while i < i1 {
        let lin = g.grid.cell_of[i] as usize;
        let (_, cell_end) = g.grid.range(lin);
        forward_hood(g, lin, &mut hood);
        while i < cell_end.min(i1) {
            start[i - i0] = part.nbr.len() as u32;
            cross[i - i0] = part.n_cross;
            part.tmp.clear();
            let bi = i / block;
            let (b_lo, b_hi) = (bi * block, (bi + 1) * block);
            let xi = x[i];
            let ri = radius[i] + g.skin;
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
                take(j, NO_SHIFT, DVec3::ZERO, &mut part.nbr, &mut part.tmp);
            }
            for &(a, b, code, shift) in &hood {
                for j in a..b {
                    take(j, code, shift, &mut part.nbr, &mut part.tmp);
                }
            }
            nin_out[i - i0] = nin;
            part.n_cross += part.tmp.len() as u32;
            part.nbr.extend_from_slice(&part.tmp);
            i += 1;
        }
    }
    part.hood = hood;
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
        self.cross_start.last().copied().unwrap_or(0) as usize
    }

    /// Build from the sorted small particles `x` (wrapped, storage order = cell order).
    ///
    /// The rows are found in parallel (thread `t` of the step's team takes a contiguous range
    /// of rows into its own buffer, then the buffers are concatenated in row order), so the
    /// list is the same for any thread count.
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
        let nt = if n >= PARALLEL_ROWS {
            team::threads()
        } else {
            1
        };
        self.start.clear();
        self.start.resize(n + 1, 0);
        self.nin.clear();
        self.nin.resize(n, 0);
        self.cross_start.clear();
        self.cross_start.resize(n + 1, 0);
        if self.parts.len() < nt {
            self.parts.resize_with(nt, RowPart::default);
        }
        let geo = Geo {
            grid,
            x,
            radius,
            skin,
            lx,
            lz,
            block,
        };
        let (sp, np, cp) = (
            SharedMut::new(&mut self.start),
            SharedMut::new(&mut self.nin),
            SharedMut::new(&mut self.cross_start),
        );
        let pp = SharedMut::new(&mut self.parts[..nt]);
        // SAFETY (both passes): part t and rows share(t, nt, n) belong to thread t alone.
        let find = |tid: usize, m: usize| {
            let r = team::share(tid, m, n);
            unsafe {
                rows(
                    &geo,
                    r.start,
                    &mut pp.slice(tid, tid + 1)[0],
                    sp.slice(r.start, r.end),
                    np.slice(r.start, r.end),
                    cp.slice(r.start, r.end),
                )
            }
        };
        super::run_rows(nt, &find);
        // offsets of the parts, in row order
        let (mut total, mut n_cross) = (0usize, 0u32);
        for part in &mut self.parts[..nt] {
            part.offset = total;
            part.cross_offset = n_cross;
            total += part.nbr.len();
            n_cross += part.n_cross;
        }
        self.nbr.clear();
        self.nbr.resize(total, 0);
        self.owner.clear();
        self.owner.resize(total, 0);
        let (ep, op) = (
            SharedMut::new(&mut self.nbr),
            SharedMut::new(&mut self.owner),
        );
        let parts = &self.parts[..nt];
        let place = |tid: usize, m: usize| {
            let r = team::share(tid, m, n);
            let part = &parts[tid];
            let (off, len) = (part.offset, part.nbr.len());
            unsafe {
                let (start, cross) = (sp.slice(r.start, r.end), cp.slice(r.start, r.end));
                let owner = op.slice(off, off + len);
                for (k, i) in r.clone().enumerate() {
                    let a = start[k] as usize;
                    let b = if k + 1 < start.len() {
                        start[k + 1] as usize
                    } else {
                        len
                    };
                    owner[a..b].fill(i as u32);
                }
                for s in start.iter_mut() {
                    *s += off as u32;
                }
                for c in cross.iter_mut() {
                    *c += part.cross_offset;
                }
                ep.slice(off, off + len).copy_from_slice(&part.nbr);
            }
        };
        super::run_rows(nt, &place);
        self.start[n] = total as u32;
        self.cross_start[n] = n_cross;
        // one share buffer per block, large enough for all its cross entries
        let nblocks = n.div_ceil(block);
        self.shares.resize_with(nblocks, Vec::new);
        self.shares.truncate(nblocks);
        self.share_span.clear();
        for (b, sh) in self.shares.iter_mut().enumerate() {
            let (i0, i1) = (b * block, ((b + 1) * block).min(n));
            sh.clear();
            sh.reserve((self.cross_start[i1] - self.cross_start[i0]) as usize);
            let (mut lo, mut hi) = (u32::MAX, 0);
            for i in i0..i1 {
                for &e in
                    &self.nbr[(self.start[i] + self.nin[i]) as usize..self.start[i + 1] as usize]
                {
                    lo = lo.min(e & J_MASK);
                    hi = hi.max((e & J_MASK) + 1);
                }
            }
            self.share_span.push((lo, hi));
        }
        self.hist.clear();
        if history {
            self.hist.resize(self.nbr.len(), DVec3::ZERO);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// 6000 random spheres (d = 5 mm) in a 0.1 m periodic box, sorted by cell.
    fn bed() -> (CellGrid, Vec<DVec3>, Vec<f64>) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let pts: Vec<DVec3> = (0..6000)
            .map(|_| {
                DVec3::new(
                    rng.random::<f64>() * 0.1,
                    rng.random::<f64>() * 0.05,
                    rng.random::<f64>() * 0.1,
                )
            })
            .collect();
        let mut g = CellGrid::default();
        g.resize(&pts, 0.1, 0.1, 0.007, 100);
        let (mut perm, mut counts) = (vec![], vec![]);
        g.sort(&pts, &mut perm, &mut counts);
        let x = perm.iter().map(|&p| pts[p as usize]).collect();
        (g, x, vec![0.0025; 6000])
    }

    fn build(threads: usize, g: &CellGrid, x: &[DVec3], r: &[f64]) -> SsList {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut l = SsList::default();
            // twice: the second build reuses the buffers of the first
            for _ in 0..2 {
                l.build(g, x, r, 0.002, 0.1, 0.1, 2048, true);
            }
            l
        })
    }

    /// Every pair closer than R_i + R_j + skin (nearest periodic image) is listed exactly once
    /// with its image code, in-block partners first; every block has room for shares of all its
    /// cross entries; and 2 or 3 threads build the same list as one.
    #[test]
    fn the_list_holds_every_close_pair_once_for_any_thread_count() {
        let (g, x, r) = bed();
        let l = build(1, &g, &x, &r);
        let n = x.len();
        let shifts = shift_table(0.1, 0.1);
        let mut listed = std::collections::HashSet::new();
        for i in 0..n {
            let (a, b) = (l.start[i] as usize, l.start[i + 1] as usize);
            for (k, p) in (a..b).enumerate() {
                let e = l.nbr[p];
                let j = (e & J_MASK) as usize;
                let d = x[i] - x[j] - shifts[(e >> 28) as usize];
                assert!(d.length() < 0.007, "pair {i}-{j} listed at {}", d.length());
                assert_eq!(l.owner[p] as usize, i);
                assert_eq!(
                    k < l.nin[i] as usize,
                    i / 2048 == j / 2048,
                    "in-block first"
                );
                assert!(listed.insert((i.min(j), i.max(j))), "pair {i}-{j} twice");
            }
        }
        let mut close = 0;
        for i in 0..n {
            for j in i + 1..n {
                if shifts.iter().any(|s| (x[i] - x[j] - *s).length() < 0.007) {
                    close += 1;
                    assert!(listed.contains(&(i, j)), "pair {i}-{j} missing");
                }
            }
        }
        assert_eq!(close, listed.len());
        assert!(l.n_cross() > 0 && l.n_cross() < l.n_pairs());
        for (b, sh) in l.shares.iter().enumerate() {
            let (i0, i1) = (b * 2048, ((b + 1) * 2048).min(n));
            assert!(
                sh.is_empty() && sh.capacity() >= (l.cross_start[i1] - l.cross_start[i0]) as usize
            );
        }
        for threads in [2, 3] {
            let m = build(threads, &g, &x, &r);
            assert_eq!(
                (&m.start, &m.nin, &m.nbr, &m.owner, &m.cross_start),
                (&l.start, &l.nin, &l.nbr, &l.owner, &l.cross_start),
                "{threads} threads"
            );
            assert_eq!(m.hist.len(), m.nbr.len());
        }
    }
}
