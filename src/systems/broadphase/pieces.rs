//! The pieces of the end-of-step pass, planned at every list build from the force blocks and
//! their cross-block spans: which slot ranges a thread finishes after its own contacts (far)
//! and which wait for every block (near). Used by `integrate` and the fused end of step.

/// Most particles per piece of the end-of-step pass. Pieces follow the force blocks (a
/// block's slots in runs of this length, then the large particles), so a thread finishes
/// the particles whose contacts it just computed, and the MeanFlow sum, merged piece by
/// piece, does not depend on the thread count.
const FINISH_CHUNK: usize = 4096;

/// The pieces of the end-of-step pass over `n` particles (`ns` small ones in force blocks
/// `bounds`, block b' reading and sending shares to the slots `spans[b']`): `pieces` their
/// slot ranges in order, `near[k]` whether piece k lies in another block's span (its
/// particles may get cross shares, and another block's contacts read their x, v, ω), the
/// rest of each block being *far* (nothing but its own block touches it); `first[b]` the
/// first piece of block b, `first[nb]` that of the large particles, `first[nb + 1]` the
/// count. Made at every list build (the blocks change only there), from the lists alone, so
/// the pieces, and the grouping of the MeanFlow sum by piece, are the same for every thread
/// count and whether or not the far pieces are done in the contact pass
/// (`systems::contact_pass::fused_end`).
#[allow(clippy::too_many_arguments)]
pub fn plan(
    bounds: &[u32],
    spans: &[(u32, u32)],
    ns: usize,
    n: usize,
    pieces: &mut Vec<(u32, u32)>,
    first: &mut Vec<u32>,
    near: &mut Vec<bool>,
    tmp: &mut Vec<(u32, u32)>,
) {
    assert!(bounds.len() >= 2 && bounds.last() == Some(&(ns as u32)));
    pieces.clear();
    first.clear();
    near.clear();
    let mut cut = |a: usize, b: usize, is_near: bool, pieces: &mut Vec<(u32, u32)>| {
        let mut s = a;
        while s < b {
            let e = (s + FINISH_CHUNK).min(b);
            pieces.push((s as u32, e as u32));
            near.push(is_near);
            s = e;
        }
    };
    let nb = bounds.len() - 1;
    for b in 0..nb {
        first.push(pieces.len() as u32);
        let (i0, i1) = (bounds[b] as usize, bounds[b + 1] as usize);
        // the other blocks' spans inside this one, in slot order, merged
        tmp.clear();
        tmp.extend(spans.iter().enumerate().filter_map(|(o, &(lo, hi))| {
            let (lo, hi) = ((lo as usize).max(i0), (hi as usize).min(i1));
            (o != b && lo < hi).then_some((lo as u32, hi as u32))
        }));
        tmp.sort_unstable();
        let mut at = i0;
        let mut k = 0;
        while k < tmp.len() {
            let (lo, mut hi) = (tmp[k].0 as usize, tmp[k].1 as usize);
            k += 1;
            while k < tmp.len() && tmp[k].0 as usize <= hi {
                hi = hi.max(tmp[k].1 as usize);
                k += 1;
            }
            let lo = lo.max(at);
            cut(at, lo, false, pieces);
            cut(lo, hi, true, pieces);
            at = at.max(hi);
        }
        cut(at, i1, false, pieces);
    }
    first.push(pieces.len() as u32);
    cut(ns, n, true, pieces);
    first.push(pieces.len() as u32);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Whether slot `i` of block `b` lies in another block's span.
    fn in_other_span(i: usize, b: usize, spans: &[(u32, u32)]) -> bool {
        spans
            .iter()
            .enumerate()
            .any(|(o, &(lo, hi))| o != b && (lo as usize..hi as usize).contains(&i))
    }

    fn check(bounds: &[u32], spans: &[(u32, u32)], n: usize) -> (Vec<(u32, u32)>, Vec<bool>) {
        let ns = *bounds.last().unwrap() as usize;
        let (mut pieces, mut first, mut near, mut tmp) = (vec![], vec![], vec![], vec![]);
        plan(
            bounds,
            spans,
            ns,
            n,
            &mut pieces,
            &mut first,
            &mut near,
            &mut tmp,
        );
        let nb = bounds.len() - 1;
        assert_eq!((first.len(), near.len()), (nb + 2, pieces.len()));
        // the pieces tile [0, n) in order, none longer than a chunk, each within one block
        let mut at = 0;
        for (k, &(a, e)) in pieces.iter().enumerate() {
            assert!(
                a as usize == at && e > a && (e - a) as usize <= FINISH_CHUNK,
                "{k}"
            );
            at = e as usize;
        }
        assert_eq!(at, n);
        for b in 0..nb {
            let ks = first[b] as usize..first[b + 1] as usize;
            let (i0, i1) = (bounds[b], bounds[b + 1]);
            assert!(ks.clone().all(|k| pieces[k].0 >= i0 && pieces[k].1 <= i1));
            // a piece is near exactly when every one of its slots is in another block's
            // span, far when none is
            for k in ks {
                for i in pieces[k].0 as usize..pieces[k].1 as usize {
                    assert_eq!(in_other_span(i, b, spans), near[k], "block {b} slot {i}");
                }
            }
        }
        // the large particles: near (the serial pass reaches them), after the blocks
        let large = first[nb] as usize..first[nb + 1] as usize;
        assert!(large.clone().all(|k| near[k] && pieces[k].0 as usize >= ns));
        assert_eq!(large.is_empty(), n == ns);
        (pieces, near)
    }

    #[test]
    fn two_blocks_split_into_far_and_near_pieces() {
        // block 0's partners at the bottom of block 1, block 1's at the top of block 0
        let (pieces, near) = check(&[0, 10000, 20000], &[(10000, 10500), (9800, 10000)], 20010);
        let got: Vec<_> = pieces
            .iter()
            .zip(&near)
            .map(|(p, &m)| (p.0, p.1, m))
            .collect();
        assert_eq!(
            got,
            vec![
                (0, 4096, false),
                (4096, 8192, false),
                (8192, 9800, false),
                (9800, 10000, true),
                (10000, 10500, true),
                (10500, 14596, false),
                (14596, 18692, false),
                (18692, 20000, false),
                (20000, 20010, true),
            ]
        );
    }

    #[test]
    fn overlapping_and_empty_spans_give_exact_near_ranges() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for _ in 0..200 {
            let nb = rng.random_range(1..6usize);
            let mut bounds: Vec<u32> = (0..nb - 1).map(|_| rng.random_range(0..30000)).collect();
            bounds.push(0);
            bounds.push(30000);
            bounds.sort_unstable();
            let spans: Vec<(u32, u32)> = (0..nb)
                .map(|_| {
                    if rng.random_bool(0.2) {
                        (u32::MAX, 0) // no cross entries
                    } else {
                        let a = rng.random_range(0..30000);
                        (a, (a + rng.random_range(1..12000)).min(30000))
                    }
                })
                .collect();
            let large = if rng.random_bool(0.5) { 0 } else { 5000 };
            check(&bounds, &spans, 30000 + large);
        }
    }
}
