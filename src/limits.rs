//! The allowed range of every number of a scene: the physical bounds (a length is positive,
//! a restitution in (0, 1], an angle within ±90°) and sanity bounds that keep every derived
//! quantity finite and every allocation bounded (a box of 1e308 m would ask for more
//! neighbour cells than `usize` holds). `docs/scenes.md` lists them per field.

use std::fmt;

/// Largest length or coordinate [m]: boxes, diameters, heights, positions, skins, bins.
/// Positions are f64: at 1e3 m a 1 µm particle still has 1e-7 of its diameter resolved.
pub const MAX_LENGTH: f64 = 1e3;
/// Largest particle or intruder diameter [m].
pub const MAX_DIAMETER: f64 = 1.0;
/// Largest material density [kg/m³] (osmium, the densest element, is 22,590).
pub const MAX_DENSITY: f64 = 1e5;
/// Largest |g| [m/s²] (100 g: centrifuge studies).
pub const MAX_G: f64 = 1e3;
/// Largest spring constant [N/m] (k_n, k_t, k_s): steel spheres of 1 m have k_n ~ 1e11.
pub const MAX_STIFFNESS: f64 = 1e15;
/// Largest damping coefficient (γ_n, γ_t [(N/m)^(1/2)], η_t [kg/s]).
pub const MAX_DAMPING: f64 = 1e12;
/// Largest friction coefficient μ (μ ≫ 1 is "never slides"; μ = 1e3 already is).
pub const MAX_MU: f64 = 1e3;
/// Largest speed of an initial velocity [m/s].
pub const MAX_SPEED: f64 = 1e4;
/// Largest initial angular velocity [rad/s].
pub const MAX_OMEGA: f64 = 1e9;
/// Most time steps a run may take (duration / dt); u64 step counters stay exact.
pub const MAX_STEPS: f64 = 1e15;
/// Most neighbour-cell columns (l_x/cell × l_z/cell): cell indices are u32 with up to
/// 2^8 layers, and the grid is allocated whole.
pub const MAX_COLUMNS: f64 = (1u64 << 24) as f64;
/// Most CG centres per direction (`centres² ` positions per height per sample).
pub const MAX_CENTRES: usize = 64;
/// Smallest slab width in bed diameters (the slab grid has height / bin bins).
pub const MIN_BIN_D: f64 = 0.01;
/// Histogram bin range for the point-probe pressure [Pa] (the histogram has range / bin bins).
pub const HIST_BIN_PA: (f64, f64) = (0.1, 1e9);
/// Largest checkpoint interval [wall-clock s] (a checkpoint is always written at the end).
pub const MAX_WALL_S: f64 = 1e7;
/// Catch-all bound on the magnitude of any floating-point field of a scene that has no
/// tighter range of its own (fields added later are covered by it).
pub const MAX_ANY: f64 = 1e15;

/// An interval of allowed values, printed as `(0, 1000]` with its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    /// `lo` itself is not allowed.
    pub lo_open: bool,
    /// `hi` itself is not allowed.
    pub hi_open: bool,
    pub unit: &'static str,
}

impl Range {
    /// `(0, hi]`.
    pub const fn positive(hi: f64, unit: &'static str) -> Range {
        Range {
            lo: 0.0,
            hi,
            lo_open: true,
            hi_open: false,
            unit,
        }
    }
    /// `[0, hi]`.
    pub const fn non_negative(hi: f64, unit: &'static str) -> Range {
        Range {
            lo: 0.0,
            hi,
            lo_open: false,
            hi_open: false,
            unit,
        }
    }
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64, unit: &'static str) -> Range {
        Range {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
            unit,
        }
    }
    /// `[lo, hi)`.
    pub const fn half_open(lo: f64, hi: f64, unit: &'static str) -> Range {
        Range {
            lo,
            hi,
            lo_open: false,
            hi_open: true,
            unit,
        }
    }
    /// Whether `v` is finite and inside.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_open {
                v > self.lo
            } else {
                v >= self.lo
            })
            && (if self.hi_open {
                v < self.hi
            } else {
                v <= self.hi
            })
    }
}

/// The message for a value that must lie in `(0, hi]` (`None` when it does).
pub fn positive_error(v: f64, what: &str, hi: f64, unit: &'static str) -> Option<String> {
    let r = Range::positive(hi, unit);
    (!r.contains(v)).then(|| {
        format!(
            "{what} must be a positive number, found {}; allowed: {r}",
            Num(v)
        )
    })
}

/// The message for a value that must lie in `[0, hi]` (`None` when it does).
pub fn non_negative_error(v: f64, what: &str, hi: f64, unit: &'static str) -> Option<String> {
    let r = Range::non_negative(hi, unit);
    (!r.contains(v)).then(|| {
        format!(
            "{what} must be zero or positive, found {}; allowed: {r}",
            Num(v)
        )
    })
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_open { '(' } else { '[' },
            Num(self.lo),
            Num(self.hi),
            if self.hi_open { ')' } else { ']' }
        )?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number as messages print it: plain when moderate, in exponent form when huge or tiny
/// (so `1e308` is not printed as 309 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_non_finite_values_and_respect_open_ends() {
        let r = Range::positive(10.0, "m");
        assert!(r.contains(10.0) && r.contains(1e-300));
        for v in [0.0, -1.0, 10.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!r.contains(v), "{v}");
        }
        assert!(!Range::half_open(0.0, 1.0, "").contains(1.0));
        assert_eq!(r.to_string(), "(0, 10] m");
        assert_eq!(Range::half_open(-1.0, 2.5, "").to_string(), "[-1, 2.5)");
        assert_eq!(Num(1e308).to_string(), "1e308");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(-2.5).to_string(), "-2.5");
    }
}
