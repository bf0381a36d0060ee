//! Block series of figures derived from an accumulated profile (φ and h_c of the slab
//! profile; I_θ, μ and P at y0 of the CG profiles), so that they carry standard errors.
//!
//! The profile accumulators hold sums over samples, so the average over a block of B
//! consecutive samples is the difference of two cumulative copies, A(k+1) − A(k)
//! ([`Accumulated::since`]). Each complete block gives one value of every derived figure f;
//! the figure's SE is [`crate::stats::average`] of the block values (Δt = the block's
//! duration), which carries their correlation (Geyer's initial sequence). The quoted value
//! stays f of the whole average: to first order in the fluctuations the mean over blocks of
//! f(A_k) equals f(mean A), so the block SE is the SE of f(mean A) (the second-order bias is
//! of order var(f(A_k))/f, far below the SE for blocks of ≥ 5 samples of a dense flow).
//!
//! Invariant: block k covers the samples B k + 1 … B (k + 1) after the series started; a
//! series that starts late (a checkpoint written before block series existed) starts at the
//! first sample after the resume and says so through its first block time.

use serde::{Deserialize, Serialize};

/// Samples per block: 5 slab samples (every 100 steps: 5 ms) or 5 CG samples (every 1000
/// steps: 50 ms), short against the runs' averages (≥ 100 blocks in 5 s of slab profile) so
/// that Geyer's τ, not the block length, sets the SE.
pub const BLOCK_SAMPLES: u64 = 5;

/// An accumulator of samples whose block averages are differences of cumulative copies.
pub trait Accumulated: Clone {
    fn samples(&self) -> u64;
    /// Time of the last sample [s].
    fn t_last(&self) -> f64;
    /// The sums of the samples added since `mark` (a copy of `self` taken earlier).
    fn since(&self, mark: &Self) -> Self;
}

/// The block values of named figures, one column per figure.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct BlockSeries<A> {
    /// The accumulator at the end of the last complete block (`None` before the first).
    mark: Option<A>,
    /// Whether the series started with the accumulator's first sample.
    pub from_start: bool,
    /// End time of each block [s].
    pub t: Vec<f64>,
    /// `columns[j][k]`: figure j of block k (NaN where the block could not give it).
    #[serde(with = "nan_as_null")]
    pub columns: Vec<Vec<f64>>,
}

impl<A: Accumulated> BlockSeries<A> {
    /// Call after every sample added to `acc`; when a block completes, `derive` gets the
    /// block's own accumulator and returns its figures (always the same number of them).
    pub fn after_sample(&mut self, acc: &A, derive: impl FnOnce(&A) -> Vec<f64>) {
        let done = acc.samples() - self.mark.as_ref().map_or(0, |m| m.samples());
        if self.mark.is_none() && self.t.is_empty() && acc.samples() > BLOCK_SAMPLES {
            // resumed from a checkpoint without block series: start at the next sample
            self.mark = Some(acc.clone());
            return;
        }
        if done < BLOCK_SAMPLES {
            return;
        }
        let block = match &self.mark {
            Some(m) => acc.since(m),
            None => {
                self.from_start = true;
                acc.clone()
            }
        };
        let v = derive(&block);
        if self.columns.is_empty() {
            self.columns = vec![Vec::new(); v.len()];
        }
        for (c, x) in self.columns.iter_mut().zip(v) {
            c.push(x);
        }
        self.t.push(acc.t_last());
        self.mark = Some(acc.clone());
    }

    /// The average of column `j` over blocks ending in `[t0, t1]`, with its SE (`None` under
    /// 32 blocks or where a block value is not finite). Δt is the mean block duration.
    pub fn average(&self, j: usize, t0: f64, t1: f64) -> Option<crate::stats::Average> {
        let col = self.columns.get(j)?;
        let (k0, k1) = (
            self.t.partition_point(|&t| t < t0),
            self.t.partition_point(|&t| t <= t1),
        );
        let x = col.get(k0..k1)?;
        if x.len() < 2 || x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let dt = (self.t[k1 - 1] - self.t[k0]) / (x.len() - 1) as f64;
        crate::stats::average(x, dt)
    }
}

/// Fewest blocks a [`MergingBlocks`] keeps once it has that many samples; it holds between
/// this and twice as many.
pub const MIN_BLOCKS: usize = 64;

/// Block values of many figures (a whole profile: one column per quantity and height) in a
/// bounded number of blocks: blocks start one sample long, and whenever there are
/// 2 [`MIN_BLOCKS`] of them neighbours are merged in pairs (their values averaged: blocks hold
/// equal sample counts) and the block length doubles. So the memory stays bounded on runs of
/// any length while `average` of a column still sees 64–128 blocks, each of equal length;
/// blocks longer than the correlation time simply give τ ≈ 1/2 block (batch means).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct MergingBlocks<A> {
    mark: Option<A>,
    /// Samples per block (a power of two).
    pub per_block: u64,
    /// End time of each block [s].
    pub t: Vec<f64>,
    /// `columns[j][k]`: figure j of block k (NaN where the block could not give it).
    #[serde(with = "nan_as_null")]
    pub columns: Vec<Vec<f64>>,
}

impl<A: Accumulated> MergingBlocks<A> {
    /// Call after every sample added to `acc` (as [`BlockSeries::after_sample`]).
    pub fn after_sample(&mut self, acc: &A, derive: impl FnOnce(&A) -> Vec<f64>) {
        if self.per_block == 0 {
            self.per_block = 1;
            if acc.samples() > 1 {
                // resumed from a checkpoint without blocks: start at the next sample
                self.mark = Some(acc.clone());
                return;
            }
        }
        let done = acc.samples() - self.mark.as_ref().map_or(0, |m| m.samples());
        if done < self.per_block {
            return;
        }
        let block = match &self.mark {
            Some(m) => acc.since(m),
            None => acc.clone(),
        };
        let v = derive(&block);
        if self.columns.is_empty() {
            self.columns = vec![Vec::new(); v.len()];
        }
        for (c, x) in self.columns.iter_mut().zip(v) {
            c.push(x);
        }
        self.t.push(acc.t_last());
        self.mark = Some(acc.clone());
        if self.t.len() == 2 * MIN_BLOCKS {
            let pairs = |c: &[f64]| c.chunks(2).map(|p| 0.5 * (p[0] + p[1])).collect();
            for c in self.columns.iter_mut() {
                *c = pairs(c);
            }
            self.t = self.t.chunks(2).map(|p| p[1]).collect();
            self.per_block *= 2;
        }
    }

    /// The average of column `j` over every block (`None` under 32 blocks or where a block
    /// value is not finite); Δt is the block duration.
    pub fn average(&self, j: usize) -> Option<crate::stats::Average> {
        let x = self.columns.get(j)?;
        let n = x.len();
        if n < 2 || x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let dt = (self.t[n - 1] - self.t[0]) / (n - 1) as f64;
        crate::stats::average(x, dt)
    }
}

/// Block values through JSON (a checkpoint's metadata): JSON has no NaN, so a value that is
/// not finite is written as `null` and read back as NaN (serde_json would otherwise write
/// `null` and fail to read it into an f64).
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        let o: Vec<Vec<Option<f64>>> = v
            .iter()
            .map(|c| c.iter().map(|x| x.is_finite().then_some(*x)).collect())
            .collect();
        o.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let o: Vec<Vec<Option<f64>>> = Vec::deserialize(d)?;
        Ok(o.into_iter()
            .map(|c| c.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy accumulator: Σ x and the sample count.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    struct Sum {
        s: f64,
        n: u64,
        t: f64,
    }
    impl Accumulated for Sum {
        fn samples(&self) -> u64 {
            self.n
        }
        fn t_last(&self) -> f64 {
            self.t
        }
        fn since(&self, m: &Self) -> Self {
            Sum {
                s: self.s - m.s,
                n: self.n - m.n,
                t: self.t,
            }
        }
    }

    fn mean(a: &Sum) -> Vec<f64> {
        vec![a.s / a.n as f64]
    }

    #[test]
    fn blocks_are_the_means_of_consecutive_samples() {
        let (mut acc, mut bs) = (Sum::default(), BlockSeries::default());
        for k in 0..23 {
            acc.s += k as f64;
            acc.n += 1;
            acc.t = 0.01 * (k + 1) as f64;
            bs.after_sample(&acc, mean);
        }
        // blocks of samples 0–4, 5–9, 10–14, 15–19; 20–22 incomplete
        assert_eq!(bs.columns[0], vec![2.0, 7.0, 12.0, 17.0]);
        assert!(bs.from_start);
        assert!((bs.t[1] - 0.10).abs() < 1e-12);
    }

    #[test]
    fn a_late_start_skips_the_earlier_samples() {
        let mut acc = Sum {
            s: 1000.0,
            n: 12,
            t: 0.12,
        };
        let mut bs = BlockSeries::default();
        bs.after_sample(&acc, mean);
        for k in 0..5 {
            acc.s += k as f64;
            acc.n += 1;
            acc.t += 0.01;
            bs.after_sample(&acc, mean);
        }
        assert_eq!(bs.columns[0], vec![2.0]);
        assert!(!bs.from_start);
    }

    #[test]
    fn the_block_se_of_white_noise_matches_sigma_over_root_n() {
        // 64,000 samples of ±1 (a deterministic LCG): 12,800 blocks of 5; the SE of the
        // mean is 1/sqrt(64,000) = 0.00395 whatever the blocking; within 10 % (the SE of an
        // SE estimate from 12,800 values is under 1 %, plus Geyer's cut-off noise)
        let (mut acc, mut bs) = (Sum::default(), BlockSeries::default());
        let mut r: u64 = 12345;
        for k in 0..64_000 {
            r = r
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            acc.s += if r >> 63 == 1 { 1.0 } else { -1.0 };
            acc.n += 1;
            acc.t = 1e-3 * (k + 1) as f64;
            bs.after_sample(&acc, mean);
        }
        let a = bs.average(0, f64::NEG_INFINITY, f64::INFINITY).unwrap();
        let exact = 1.0 / 64_000f64.sqrt();
        assert!((a.se / exact - 1.0).abs() < 0.1, "{} vs {exact}", a.se);
        assert!((a.avg_s - 64.0).abs() < 0.01);
    }

    #[test]
    fn the_block_se_of_a_correlated_series_is_the_exact_one() {
        // AR(1), x_k = r x_{k−1} + e_k with r = 0.95 (τ = (1 + r)/(2(1 − r)) = 19.5 samples, so
        // ~4 blocks of 5 per τ): the exact SE of the mean of N samples is
        // (σ_e²/(1 − r²))^½ [(1 + r)/(1 − r)/N]^½ to O(1/N²). N = 400,000 gives ~10,000 τ; the
        // SE estimate's own scatter is ~2 % (the mean over 20 independent series' ratios is
        // checked within 5 %, each within 15 %)
        let mut r64: u64 = 2024;
        let mut u = move || {
            r64 = r64
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((r64 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (rho, n) = (0.95f64, 400_000u64);
        let exact = (1.0 / (1.0 - rho * rho) * (1.0 + rho) / (1.0 - rho) / n as f64).sqrt();
        let mut ratios = vec![];
        for _ in 0..20 {
            let (mut acc, mut bs) = (Sum::default(), BlockSeries::default());
            let mut x = 0.0;
            for k in 0..n {
                let g = (-2.0 * u().ln()).sqrt() * (2.0 * std::f64::consts::PI * u()).cos();
                x = rho * x + g;
                acc.s += x;
                acc.n += 1;
                acc.t = (k + 1) as f64;
                bs.after_sample(&acc, mean);
            }
            let a = bs.average(0, f64::NEG_INFINITY, f64::INFINITY).unwrap();
            assert!((a.se / exact - 1.0).abs() < 0.15, "{} vs {exact}", a.se);
            assert!((a.tau_s / 19.5 - 1.0).abs() < 0.25, "tau {}", a.tau_s);
            ratios.push(a.se / exact);
        }
        let m = ratios.iter().sum::<f64>() / 20.0;
        assert!((m - 1.0).abs() < 0.05, "mean ratio {m}");
    }

    #[test]
    fn merging_blocks_stay_bounded_and_keep_the_mean_and_the_se() {
        // 100,000 samples of an AR(1) (r = 0.9, τ = 9.5 samples): 64–128 blocks at the end,
        // of equal length, whose mean is the mean of the samples the blocks cover, and whose
        // SE is the exact one within 25 % (the scatter of an SE from ~100 blocks is ~7 %)
        let mut r64: u64 = 99;
        let mut u = move || {
            r64 = r64
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((r64 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (rho, n) = (0.9f64, 100_000u64);
        let (mut acc, mut mb) = (Sum::default(), MergingBlocks::default());
        let mut x = 0.0;
        let mut all = vec![];
        for k in 0..n {
            let g = (-2.0 * u().ln()).sqrt() * (2.0 * std::f64::consts::PI * u()).cos();
            x = rho * x + g;
            all.push(x);
            acc.s += x;
            acc.n += 1;
            acc.t = (k + 1) as f64;
            mb.after_sample(&acc, mean);
        }
        let nb = mb.t.len();
        assert!((MIN_BLOCKS..2 * MIN_BLOCKS).contains(&nb), "{nb} blocks");
        let covered = nb as u64 * mb.per_block;
        let m = all[..covered as usize].iter().sum::<f64>() / covered as f64;
        let a = mb.average(0).unwrap();
        assert!((a.mean - m).abs() < 1e-9, "{} vs {m}", a.mean);
        let exact = (1.0 / (1.0 - rho * rho) * (1.0 + rho) / (1.0 - rho) / covered as f64).sqrt();
        assert!((a.se / exact - 1.0).abs() < 0.25, "{} vs {exact}", a.se);
        assert!((a.avg_s - covered as f64).abs() < 1e-6 * covered as f64);
    }

    #[test]
    fn block_values_that_are_not_finite_survive_a_checkpoint() {
        let mut bs: BlockSeries<Sum> = BlockSeries::default();
        let mut acc = Sum::default();
        for k in 0..10 {
            acc.s += 1.0;
            acc.n += 1;
            acc.t = k as f64;
            bs.after_sample(&acc, |_| vec![f64::NAN, 2.0]);
        }
        let back: BlockSeries<Sum> =
            serde_json::from_value(serde_json::to_value(&bs).unwrap()).unwrap();
        assert!(back.columns[0].iter().all(|x| x.is_nan()));
        assert_eq!(back.columns[1], bs.columns[1]);
        assert_eq!(back.t, bs.t);
    }
}
