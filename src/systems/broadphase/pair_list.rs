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
use crate::team::{self, Padded, SharedMut};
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
    /// Force block boundaries (slots), blocks + 1: `Neighbour::block` particles per block on
    /// average, placed at equal estimated work (see [`balanced_bounds`]).
    pub block_start: Vec<u32>,
    /// Per force block: the touching cross pairs of the last evaluation, in list order
    /// (capacity: the block's cross entries, so the step never allocates).
    pub shares: Vec<Padded<Vec<CrossShare>>>,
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
    hood: Vec<(usize, usize, u32, DVec3)>,
    offset: usize,
}

/// What the row search reads.
struct Geo<'a> {
    grid: &'a CellGrid,
    x: &'a [DVec3],
    radius: &'a [f64],
    skin: f64,
    lx: f64,
    lz: f64,
}

/// A periodic cell index `j` of `n` wrapped into the box, and the image shift it took.
#[inline]
fn wrap_cell(j: i32, n: i32) -> (i32, i32) {
    if j < 0 {
        (j + n, -1)
    } else if j >= n {
        (j - n, 1)
    } else {
        (j, 0)
    }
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
        let ((jx, sx), (jz, sz)) = (wrap_cell(ix as i32 + dx, nx), wrap_cell(iz as i32 + dz, nz));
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

/// Rows `i0 .. i0 + start.len()` into `part`, partners in scan order (own cell, then the
/// forward cells); `start` gets each row's start relative to the part and `work` its
/// estimated cost: entries + [`CONTACT_WORK`] × pairs touching now.
fn rows(g: &Geo, i0: usize, part: &mut RowPart, start: &mut [u32], work: &mut [u32]) {
    let (x, radius) = (g.x, g.radius);
    let i1 = i0 + start.len();
    part.nbr.clear();
    let mut hood = std::mem::take(&mut part.hood);
    // the particles are stored in cell order: walk the cells, find each cell's forward
    // neighbour ranges once, then the rows of its particles
    let mut i = i0;
    while i < i1 {
        let lin = g.grid.cell_of[i] as usize;
        let (_, cell_end) = g.grid.range(lin);
        forward_hood(g, lin, &mut hood);
        let hood_len: usize = hood.iter().map(|&(a, b, _, _)| b - a).sum();
        while i < cell_end.min(i1) {
            let a = part.nbr.len();
            start[i - i0] = a as u32;
            let xi = x[i];
            let ri = radius[i];
            // room for every candidate of the row, so each candidate is written to the next
            // free place and the length advances only for a neighbour (no branch to
            // mispredict on the one candidate in seven that is one)
            part.nbr.reserve(cell_end - i - 1 + hood_len);
            let base = part.nbr.as_mut_ptr();
            let mut len = a;
            let mut touching = 0u32;
            let mut take = |j: usize, code: u32, shift: DVec3| {
                // SAFETY: j comes from a cell range, within 0..n; at most one place is
                // taken per candidate, so len stays below a + the row's candidates, the
                // room reserved above.
                unsafe {
                    let (xj, rj) = (*x.get_unchecked(j), *radius.get_unchecked(j));
                    let r2 = (xi - xj - shift).length_squared();
                    let (c, t) = (ri + rj + g.skin, ri + rj);
                    base.add(len).write(j as u32 | (code << 28));
                    let near = r2 < c * c;
                    len += near as usize;
                    touching += (near & (r2 < t * t)) as u32;
                }
            };
            for j in (i + 1)..cell_end {
                take(j, NO_SHIFT, DVec3::ZERO);
            }
            for &(a, b, code, shift) in &hood {
                for j in a..b {
                    take(j, code, shift);
                }
            }
            // SAFETY: places [a, len) were written above, within the capacity reserved.
            unsafe { part.nbr.set_len(len) };
            work[i - i0] = (len - a) as u32 + CONTACT_WORK * touching;
            i += 1;
        }
    }
    part.hood = hood;
}

/// Extra cost of a contact over the list entry it also is (a row's work is its entries +
/// CONTACT_WORK × its contacts), for placing the block boundaries: the kernel and the force
/// sums against the branch-free scan; with it chute25's two blocks take equal time.
const CONTACT_WORK: u32 = 8;

/// Boundaries of `nblocks` blocks of consecutive rows with about equal total `work`
/// (block k starts at the first row whose preceding work reaches k/nblocks of the total).
fn balanced_bounds(work: &[u32], nblocks: usize, out: &mut Vec<u32>) {
    let n = work.len();
    out.clear();
    out.push(0);
    let total: u64 = work.iter().map(|&w| w as u64).sum();
    if total == 0 {
        // no pairs at all: equal particle counts
        out.extend((1..nblocks).map(|k| (k * n / nblocks) as u32));
    } else {
        let (mut cum, mut i) = (0u64, 0usize);
        for k in 1..nblocks {
            let target = total * k as u64 / nblocks as u64;
            while i < n && cum < target {
                cum += work[i] as u64;
                i += 1;
            }
            out.push(i as u32);
        }
    }
    out.push(n as u32);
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
    /// Number of force blocks.
    pub fn n_blocks(&self) -> usize {
        self.block_start.len().saturating_sub(1)
    }
    /// Slot range of force block `b`.
    #[inline]
    pub fn block(&self, b: usize) -> (usize, usize) {
        (
            self.block_start[b] as usize,
            self.block_start[b + 1] as usize,
        )
    }

    /// Build from the sorted small particles `x` (wrapped, storage order = cell order).
    /// `extra_work` adds to each row's estimated work (entries + `CONTACT_WORK` ×
    /// contacts) that of the row's pairs outside this list which its block evaluates too
    /// (glued and wall pairs), before the block boundaries are placed.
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
        extra_work: &dyn Fn(&mut [u32]),
    ) {
        let n = x.len();
        let nt = super::rows_threads(n);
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
        };
        // the cross_start array holds each row's work until the blocks are placed
        let (sp, np, wp) = (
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
                    wp.slice(r.start, r.end),
                )
            }
        };
        team::run_if(nt > 1, &find);
        // work of the rows' pairs outside this list that their block evaluates (glued, walls)
        extra_work(&mut self.cross_start[..n]);
        balanced_bounds(
            &self.cross_start[..n],
            n.div_ceil(block.max(1)),
            &mut self.block_start,
        );
        // offsets of the parts, in row order
        let mut total = 0usize;
        for part in &mut self.parts[..nt] {
            part.offset = total;
            total += part.nbr.len();
        }
        // every place is written by the placement below: only a grown tail is zeroed here
        self.nbr.truncate(total);
        self.nbr.resize(total, 0);
        self.owner.truncate(total);
        self.owner.resize(total, 0);
        // ξ: sized here (only a grown tail is written), zeroed by each thread for its rows
        // in the placement below
        let hist_len = if history { total } else { 0 };
        self.hist.truncate(hist_len);
        self.hist.resize(hist_len, DVec3::ZERO);
        let (ep, op, hp) = (
            SharedMut::new(&mut self.nbr),
            SharedMut::new(&mut self.owner),
            SharedMut::new(&mut self.hist),
        );
        let (parts, bounds) = (&self.parts[..nt], &self.block_start);
        // each row into place: its partners in its own block first, then the others, each
        // group in scan order
        let place = |tid: usize, m: usize| {
            let r = team::share(tid, m, n);
            let part = &parts[tid];
            let (off, len) = (part.offset, part.nbr.len());
            let mut blk = bounds
                .partition_point(|&b| b as usize <= r.start)
                .saturating_sub(1);
            unsafe {
                let (start, nin) = (sp.slice(r.start, r.end), np.slice(r.start, r.end));
                let (owner, nbr) = (op.slice(off, off + len), ep.slice(off, off + len));
                if history {
                    hp.slice(off, off + len).fill(DVec3::ZERO);
                }
                for (k, i) in r.clone().enumerate() {
                    while bounds[blk + 1] as usize <= i {
                        blk += 1;
                    }
                    let (lo, hi) = (bounds[blk], bounds[blk + 1]);
                    let a = start[k] as usize;
                    let b = if k + 1 < start.len() {
                        start[k + 1] as usize
                    } else {
                        len
                    };
                    owner[a..b].fill(i as u32);
                    let row = &part.nbr[a..b];
                    let mut q = a;
                    for &e in row.iter().filter(|&&e| (lo..hi).contains(&(e & J_MASK))) {
                        nbr[q] = e;
                        q += 1;
                    }
                    nin[k] = (q - a) as u32;
                    for &e in row.iter().filter(|&&e| !(lo..hi).contains(&(e & J_MASK))) {
                        nbr[q] = e;
                        q += 1;
                    }
                }
                for s in start.iter_mut() {
                    *s += off as u32;
                }
            }
        };
        team::run_if(nt > 1, &place);
        self.start[n] = total as u32;
        self.cross_start[0] = 0;
        for i in 0..n {
            self.cross_start[i + 1] =
                self.cross_start[i] + (self.start[i + 1] - self.start[i] - self.nin[i]);
        }
        // one share buffer per block, large enough for all its cross entries, and the span
        // of its partners (blocks shared by the threads)
        let nblocks = self.n_blocks();
        self.shares.resize_with(nblocks, Padded::default);
        self.shares.truncate(nblocks);
        self.share_span.resize(nblocks, (0, 0));
        let (shp, spp) = (
            SharedMut::new(&mut self.shares),
            SharedMut::new(&mut self.share_span),
        );
        let (start, nin, nbr, cross) = (&self.start, &self.nin, &self.nbr, &self.cross_start);
        let bounds = &self.block_start;
        let spans = |tid: usize, m: usize| {
            let r = team::share(tid, m, nblocks);
            // SAFETY: blocks r are this thread's alone.
            let (sh, sp) = unsafe { (shp.slice(r.start, r.end), spp.slice(r.start, r.end)) };
            for (k, b) in r.enumerate() {
                let (i0, i1) = (bounds[b] as usize, bounds[b + 1] as usize);
                let buf = &mut sh[k].0;
                buf.clear();
                buf.reserve((cross[i1] - cross[i0]) as usize);
                let (mut lo, mut hi) = (u32::MAX, 0);
                for i in i0..i1 {
                    for &e in &nbr[(start[i] + nin[i]) as usize..start[i + 1] as usize] {
                        lo = lo.min(e & J_MASK);
                        hi = hi.max((e & J_MASK) + 1);
                    }
                }
                sp[k] = (lo, hi);
            }
        };
        team::run_if(nt > 1 && nblocks > 1, &spans);
    }

    /// Exchange the rows (starts, entries, histories) with `prev`: before a rebuild, so that
    /// the old rows stay readable for [`super::history_carry::carry`] while the new ones are
    /// built in the buffers `prev` held.
    pub fn swap_rows(&mut self, prev: &mut super::history_carry::PrevRows) {
        std::mem::swap(&mut self.start, &mut prev.start);
        std::mem::swap(&mut self.nbr, &mut prev.nbr);
        std::mem::swap(&mut self.hist, &mut prev.hist);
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
                l.build(g, x, r, 0.002, 0.1, 0.1, 2048, true, &|_| {});
            }
            l
        })
    }

    /// Work added by the hook (the glued pairs of the first rows) counts in the block
    /// balance: the first block gets fewer rows, by the added work; every row keeps its
    /// entries (only their in-block/cross order follows the new boundaries).
    #[test]
    fn extra_work_moves_the_block_boundaries() {
        let (g, x, r) = bed();
        let plain = build(1, &g, &x, &r);
        let mut heavy = SsList::default();
        // the first 200 rows each carry 40 units more
        heavy.build(&g, &x, &r, 0.002, 0.1, 0.1, 2048, true, &|w| {
            w[..200].iter_mut().for_each(|v| *v += 40)
        });
        assert!(heavy.start == plain.start && heavy.nbr.len() == plain.nbr.len());
        assert_eq!(heavy.n_blocks(), plain.n_blocks());
        let (b0, h0) = (plain.block_start[1], heavy.block_start[1]);
        assert!(h0 < b0, "first boundary {h0} not before {b0}");
        // 200 × 40 = 8000 units are moved among the blocks; a row is ~5.9 entries + 8 × 1.2
        // contacts ≈ 16 units here, so the first block loses a few hundred rows, no more
        assert!(b0 - h0 > 50 && b0 - h0 < 600, "{b0} -> {h0}");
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
                let blk = |s: usize| l.block_start.partition_point(|&b| b as usize <= s);
                assert_eq!(k < l.nin[i] as usize, blk(i) == blk(j), "in-block first");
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
        assert_eq!(l.n_blocks(), 3);
        assert_eq!((l.block_start[0], l.block_start[3]), (0, n as u32));
        for (b, sh) in l.shares.iter().map(|s| &s.0).enumerate() {
            let (i0, i1) = l.block(b);
            assert!(i1 > i0 + 1000, "block {b}: {i0}..{i1}");
            assert!(
                sh.is_empty() && sh.capacity() >= (l.cross_start[i1] - l.cross_start[i0]) as usize
            );
            let (lo, hi) = l.share_span[b];
            for i in i0..i1 {
                for &e in &l.nbr[(l.start[i] + l.nin[i]) as usize..l.start[i + 1] as usize] {
                    assert!((lo..hi).contains(&(e & J_MASK)));
                }
            }
        }
        for threads in [2, 3] {
            let m = build(threads, &g, &x, &r);
            assert_eq!(
                (
                    &m.start,
                    &m.nin,
                    &m.nbr,
                    &m.owner,
                    &m.cross_start,
                    &m.block_start
                ),
                (
                    &l.start,
                    &l.nin,
                    &l.nbr,
                    &l.owner,
                    &l.cross_start,
                    &l.block_start
                ),
                "{threads} threads"
            );
            assert_eq!(m.hist.len(), m.nbr.len());
        }
    }

    /// Blocks hold equal work up to one row: rows of work 30 then 10 (a dense bottom, a
    /// dilute top) split in two at a quarter of the rows; no work at all splits by count.
    #[test]
    fn block_boundaries_balance_the_work() {
        let mut work = vec![30u32; 1000];
        work.extend(std::iter::repeat_n(10, 3000));
        let mut b = vec![];
        balanced_bounds(&work, 2, &mut b);
        assert_eq!(b, vec![0, 1000, 4000]);
        let sum = |r: std::ops::Range<usize>| work[r].iter().map(|&w| w as u64).sum::<u64>();
        balanced_bounds(&work, 3, &mut b);
        let (s0, s1, s2) = (
            sum(0..b[1] as usize),
            sum(b[1] as usize..b[2] as usize),
            sum(b[2] as usize..4000),
        );
        assert!(
            s0.abs_diff(s1) <= 30 && s1.abs_diff(s2) <= 30,
            "{s0} {s1} {s2}"
        );
        balanced_bounds(&[0; 10], 3, &mut b);
        assert_eq!(b, vec![0, 3, 6, 10]);
        balanced_bounds(&[], 1, &mut b);
        assert_eq!(b, vec![0, 0]);
    }
}
