//! Pairs that involve a sphere outside the cell list: glued spheres (the rough base) and
//! large mobile spheres (the intruder, up to 10 d_p). Each such sphere scans the cells its
//! reach covers, so the cells stay sized for the bed; large–large and large–glued pairs are
//! found by brute force (there are few of them).

use super::cell_grid::CellGrid;
use super::pair_list::shift_code;
use crate::scene::resolve::{Model, WallSpec};
use crate::state::State;
use glam::DVec3;

/// A pair outside the small–small list. `a` is a mobile slot; `b` is a mobile slot or, if
/// `glued`, an index into the glued set. r = x_a − (x_b + shift[code]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtraPair {
    pub a: u32,
    pub b: u32,
    pub glued: bool,
    pub code: u8,
    /// Index into `Model::pair` (mobile b) or `Model::pair_glued` (glued b).
    pub pp: u32,
}

/// Minimum-image displacement a − b and the image code of b.
#[inline]
pub fn min_image(a: DVec3, b: DVec3, lx: f64, lz: f64) -> (DVec3, u8) {
    let d = a - b;
    let sx = (d.x / lx).round().clamp(-1.0, 1.0);
    let sz = (d.z / lz).round().clamp(-1.0, 1.0);
    (
        DVec3::new(d.x - sx * lx, d.y, d.z - sz * lz),
        shift_code(sx as i32, sz as i32) as u8,
    )
}

/// Visit every small slot in the cells within `reach` of `c` (wrapped point), each once.
pub fn for_cells_within(grid: &CellGrid, c: DVec3, reach: f64, mut visit: impl FnMut(usize)) {
    if grid.ncells() == 0 {
        return;
    }
    let iy0 = ((c.y - reach - grid.y0) / grid.cy).floor();
    let iy1 = ((c.y + reach - grid.y0) / grid.cy).floor();
    if iy1 < 0.0 {
        return;
    }
    let iy0 = iy0.max(0.0) as usize;
    let iy1 = (iy1 as usize).min(grid.ny - 1);
    if iy0 > iy1 {
        return;
    }
    let span = |cc: f64, cs: f64, n: usize| -> (i64, i64) {
        let a = ((cc - reach) / cs).floor() as i64;
        let b = ((cc + reach) / cs).floor() as i64;
        if b - a + 1 >= n as i64 {
            (0, n as i64 - 1)
        } else {
            (a, b)
        }
    };
    let (x0, x1) = span(c.x, grid.cx, grid.nx);
    let (z0, z1) = span(c.z, grid.cz, grid.nz);
    for iy in iy0..=iy1 {
        for iz in z0..=z1 {
            let jz = iz.rem_euclid(grid.nz as i64) as usize;
            for ix in x0..=x1 {
                let jx = ix.rem_euclid(grid.nx as i64) as usize;
                let (a, b) = grid.range(grid.linear(jx, iy, jz));
                for j in a..b {
                    visit(j);
                }
            }
        }
    }
}

/// Build the extra pairs from the (wrapped) reference positions: first the pairs of small
/// particles with glued spheres, ordered by small particle (then glued sphere), then the
/// pairs of each large sphere. Returns the number of the former.
///
/// The glued pairs are ordered by particle so that the contact pass can evaluate each force
/// block's glued pairs in the block's task, right after its sphere pairs, where its particles
/// are in cache (and on its thread): a particle's glued pairs keep their order, and they come
/// after all its block pairs and before the large-sphere and wall pairs either way, so each
/// particle's force is summed in the same order as by one serial pass after the blocks.
pub fn build_extra(
    out: &mut Vec<ExtraPair>,
    grid: &CellGrid,
    st: &State,
    model: &Model,
    skin: f64,
) -> usize {
    out.clear();
    let ns = model.ns();
    let (lx, lz) = (model.lx, model.lz);
    let ns_small = st.n_small;
    let rmax_small = st.radius[..ns_small].iter().copied().fold(0.0, f64::max);
    // glued sphere against small particles
    for g in 0..st.glued.len() {
        let cg = st.glued.x[g];
        let rg = st.glued.radius[g];
        let sg = st.glued.species[g] as usize;
        for_cells_within(grid, cg, rg + rmax_small + skin, |j| {
            let (r, code) = min_image(st.x_ref[j], cg, lx, lz);
            let c = rg + st.radius[j] + skin;
            if r.length_squared() < c * c {
                let sj = st.species[j] as usize;
                out.push(ExtraPair {
                    a: j as u32,
                    b: g as u32,
                    glued: true,
                    code,
                    pp: (sj * ns + sg) as u32,
                });
            }
        });
    }
    // (a, g) is unique: each slot is visited once per glued sphere
    out.sort_unstable_by_key(|e| (e.a, e.b));
    let n_glued_small = out.len();
    // large mobile spheres
    for a in ns_small..st.n() {
        let ca = st.x_ref[a];
        let ra = st.radius[a];
        let sa = st.species[a] as usize;
        for_cells_within(grid, ca, ra + rmax_small + skin, |j| {
            let (r, code) = min_image(ca, st.x_ref[j], lx, lz);
            let c = ra + st.radius[j] + skin;
            if r.length_squared() < c * c {
                let sj = st.species[j] as usize;
                out.push(ExtraPair {
                    a: a as u32,
                    b: j as u32,
                    glued: false,
                    code,
                    pp: (sa * ns + sj) as u32,
                });
            }
        });
        for b in (a + 1)..st.n() {
            let (r, code) = min_image(ca, st.x_ref[b], lx, lz);
            let c = ra + st.radius[b] + skin;
            if r.length_squared() < c * c {
                let sb = st.species[b] as usize;
                out.push(ExtraPair {
                    a: a as u32,
                    b: b as u32,
                    glued: false,
                    code,
                    pp: (sa * ns + sb) as u32,
                });
            }
        }
        for g in 0..st.glued.len() {
            let (r, code) = min_image(ca, st.glued.x[g], lx, lz);
            let c = ra + st.glued.radius[g] + skin;
            if r.length_squared() < c * c {
                let sg = st.glued.species[g] as usize;
                out.push(ExtraPair {
                    a: a as u32,
                    b: g as u32,
                    glued: true,
                    code,
                    pp: (sa * ns + sg) as u32,
                });
            }
        }
    }
    n_glued_small
}

/// Estimated cost of a glued or wall pair in the block balance, in units of a list entry of
/// the branch-free scan: every pair is a scalar distance test and a history reset
/// ([`EXTRA_WORK`]); a touching one runs the contact law alone rather than in a batch of
/// eight ([`EXTRA_CONTACT_WORK`] more). Fitted on chute25's two blocks with the glued pairs
/// (one thread, 3000 steps from a developed flow, each block timed): without them in the
/// balance the bottom block, which holds all of them, took 3.4 % longer than the top one;
/// with 2 and 16 the top one 2.6 % longer; with 1 and 9 they agree within 0.5 %. The plate's
/// pairs (no square root) are counted alike.
pub const EXTRA_WORK: u32 = 1;
pub const EXTRA_CONTACT_WORK: u32 = 9;

/// Add the estimated work of the small particles' glued pairs `glued` (those of
/// [`build_extra`]) and of the wall pairs `walls` that their blocks evaluate to `work`,
/// indexed by particle slot, for the block balance.
pub fn add_block_work(
    glued: &[ExtraPair],
    walls: &[WallPair],
    st: &State,
    model: &Model,
    work: &mut [u32],
) {
    for e in glued {
        let (a, g) = (e.a as usize, e.b as usize);
        let (r, _) = min_image(st.x_ref[a], st.glued.x[g], model.lx, model.lz);
        let rs = st.radius[a] + st.glued.radius[g];
        let touching = r.length_squared() < rs * rs;
        work[a] += EXTRA_WORK + EXTRA_CONTACT_WORK * touching as u32;
    }
    for p in walls {
        let a = p.a as usize;
        let touching = wall_distance(&model.walls[p.wall as usize], st.x_ref[a].y) < st.radius[a];
        work[a] += EXTRA_WORK + EXTRA_CONTACT_WORK * touching as u32;
    }
}

/// Distance of a particle centre at height `y` from `wall`, positive on the particles' side.
#[inline]
pub fn wall_distance(wall: &WallSpec, y: f64) -> f64 {
    let h = y - wall.y;
    if wall.up { h } else { -h }
}

/// Where each force block's pairs start in `pairs` (ordered by particle slot `slot_of`),
/// blocks + 1 entries: for the glued pairs of the small particles and the wall pairs the
/// blocks evaluate.
pub fn by_block<T>(
    pairs: &[T],
    slot_of: impl Fn(&T) -> u32,
    block_start: &[u32],
    out: &mut Vec<u32>,
) {
    out.clear();
    out.extend(
        block_start
            .iter()
            .map(|&s| pairs.partition_point(|e| slot_of(e) < s) as u32),
    );
}

/// A sphere–wall candidate: mobile slot `a` against wall `wall`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WallPair {
    pub a: u32,
    pub wall: u32,
}

/// Sphere–wall candidates: particles on the wall's side closer than R + skin. First those
/// the force blocks evaluate (small particles without a pair with a large sphere), ordered by
/// (particle, wall), then the others in (wall, particle) order for the serial pass; returns
/// the count of the first. Either way a particle's walls come by wall index, after its
/// glued pairs and before its cross shares (the blocks) or after its large-sphere pairs
/// (the serial pass), so its sum has the order of the serial pass for every particle.
/// `large_partner` is workspace.
pub fn build_walls(
    out: &mut Vec<WallPair>,
    st: &State,
    model: &Model,
    skin: f64,
    extra: &[ExtraPair],
    large_partner: &mut Vec<bool>,
) -> usize {
    out.clear();
    for (k, w) in model.walls.iter().enumerate() {
        for a in 0..st.n() {
            let h = wall_distance(w, st.x_ref[a].y);
            if h > 0.0 && h < st.radius[a] + skin {
                out.push(WallPair {
                    a: a as u32,
                    wall: k as u32,
                });
            }
        }
    }
    let ns = st.n_small;
    large_partner.clear();
    large_partner.resize(ns, false);
    for e in extra.iter().filter(|e| !e.glued && (e.b as usize) < ns) {
        large_partner[e.b as usize] = true;
    }
    let in_block = |p: &WallPair| (p.a as usize) < ns && !large_partner[p.a as usize];
    out.sort_unstable_by_key(|p| {
        if in_block(p) {
            (0, p.a, p.wall)
        } else {
            (1, p.wall, p.a)
        }
    });
    out.partition_point(in_block)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glued_pairs_split_at_the_block_starts() {
        let pair = |a| ExtraPair {
            a,
            b: 0,
            glued: true,
            code: 4,
            pp: 0,
        };
        let extra: Vec<_> = [0, 0, 2, 3, 6, 6, 9].into_iter().map(pair).collect();
        let mut out = vec![];
        let slot = |e: &ExtraPair| e.a;
        by_block(&extra, slot, &[0, 3, 7, 10], &mut out);
        assert_eq!(out, vec![0, 3, 6, 7]);
        // a block without glued pairs gets an empty range
        by_block(&extra, slot, &[0, 1, 2, 10], &mut out);
        assert_eq!(out, vec![0, 2, 2, 7]);
    }
}
