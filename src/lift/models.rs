//! The lift-force models of the paper, as pure functions of measured inputs.
//!
//! Symbols: D = d_I/d_p, x = −ΔT/T0 + ΔP/P0 (ΔT = T1 − T0, ΔP = P1 − P0 at the intruder
//! position, intruder run minus reference run), φ the bulk solid fraction, ρ_p, ρ_I the bed and
//! intruder densities [kg/m³], g_y = |g| cos θ [m/s²], V_I = π d_I³/6 [m³]. Normalised lift
//! L = F_lift / (ρ_I V_I g_y); L > 1 rises, L < 1 sinks.

use std::f64::consts::PI;

/// x = −ΔT/T0 + ΔP/P0, the exponent of Eq. (28)–(33).
pub fn exponent(dt_over_t0: f64, dp_over_p0: f64) -> f64 {
    -dt_over_t0 + dp_over_p0
}

/// Eq. (28): net buoyancy on the control volume, F_bn = (1 − e^x) ρ_p φ g_y V_I [N].
pub fn f_bn(x: f64, rho_p: f64, phi: f64, g_y: f64, v_i: f64) -> f64 {
    (1.0 - x.exp()) * rho_p * phi * g_y * v_i
}

/// Eq. (30): the spring force (net upward force beyond the weight), F_s = (1 − e^x) ρ_p g_y V_I
/// [N] (Eq. 29 with a = φ).
pub fn f_s_eq30(x: f64, rho_p: f64, g_y: f64, v_i: f64) -> f64 {
    (1.0 - x.exp()) * rho_p * g_y * v_i
}

/// Eq. (32): L = 2 − e^x (ρ_I = ρ_p).
pub fn eq32(x: f64) -> f64 {
    2.0 - x.exp()
}

/// Eq. (33): L = (2 − e^x) ρ_p/ρ_I.
pub fn eq33(x: f64, rho_p_over_rho_i: f64) -> f64 {
    (2.0 - x.exp()) * rho_p_over_rho_i
}

/// Neutral buoyancy of Eq. (33): the density ratio ρ_I/ρ_p = 2 − e^x at which L = 1; `None`
/// when 2 − e^x ≤ 0 (the intruder sinks at any density).
pub fn neutral_density_ratio(x: f64) -> Option<f64> {
    let r = 2.0 - x.exp();
    (r > 0.0).then_some(r)
}

/// Jing et al. Eq. (7): f(D) = (1 − 1.43 e^(−D/0.92)) (1 + 3.55 e^(−D/2.94)).
pub fn jing_f(d: f64) -> f64 {
    (1.0 - 1.43 * (-d / 0.92).exp()) * (1.0 + 3.55 * (-d / 2.94).exp())
}

/// Jing et al.: L = f(D) φ ρ_p/ρ_I.
pub fn jing(d: f64, phi: f64, rho_p_over_rho_i: f64) -> f64 {
    jing_f(d) * phi * rho_p_over_rho_i
}

/// Archimedes, Eq. (3): L = φ ρ_p/ρ_I.
pub fn archimedes(phi: f64, rho_p_over_rho_i: f64) -> f64 {
    phi * rho_p_over_rho_i
}

/// The constants of van der Vaart et al.'s Saffman-type term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VdvSaffman {
    pub a0: f64,
    pub b0: f64,
    /// The missing force-per-length scale, written S = Σ ρ_p g_y d_p² [N/m]: the term as
    /// printed has units of length. Σ = π/6 reads it in simulation units (forces in m_p g_y,
    /// lengths in d_p). Reported with every result.
    pub sigma: f64,
}

impl VdvSaffman {
    /// Paper's a0 = 0.24 with van der Vaart's b0 = 130, Σ = π/6.
    pub const VDV: VdvSaffman = VdvSaffman {
        a0: 0.24,
        b0: 130.0,
        sigma: PI / 6.0,
    };
    /// Paper's refit b0 = 93.
    pub const REFIT: VdvSaffman = VdvSaffman {
        a0: 0.24,
        b0: 93.0,
        sigma: PI / 6.0,
    };

    /// The printed term −a0 b0 I_θ μ^(−1/2) (d_p/d_I − 1) d_I² / d_p [m] (sgn γ̇ = +1).
    pub fn length(&self, d: f64, d_p: f64, i_theta: f64, mu: f64) -> f64 {
        let d_i = d * d_p;
        -self.a0 * self.b0 * i_theta * mu.powf(-0.5) * (1.0 / d - 1.0) * d_i * d_i / d_p
    }

    /// F_saff / (ρ_I V_I g_y) = Σ (6/π) a0 b0 I_θ μ^(−1/2) (D − 1)/D² · ρ_p/ρ_I.
    pub fn normalised(&self, d: f64, i_theta: f64, mu: f64, rho_p_over_rho_i: f64) -> f64 {
        self.sigma * (6.0 / PI) * self.a0 * self.b0 * i_theta * mu.powf(-0.5) * (d - 1.0) / (d * d)
            * rho_p_over_rho_i
    }
}

/// van der Vaart et al. Eq. (5)–(6): L = (φ/φ_I) ρ_p/ρ_I + F_saff/(ρ_I V_I g_y), with φ_I =
/// V_I / (the intruder's radical Voronoi volume).
pub fn van_der_vaart(
    d: f64,
    phi: f64,
    phi_i: f64,
    i_theta: f64,
    mu: f64,
    rho_p_over_rho_i: f64,
    s: &VdvSaffman,
) -> f64 {
    phi / phi_i * rho_p_over_rho_i + s.normalised(d, i_theta, mu, rho_p_over_rho_i)
}

/// Eq. (29): least-squares a of F_s = F_bn / a through the origin over (F_bn, F_s) pairs,
/// with its standard error: slope b = Σ F_bn F_s / Σ F_bn², a = 1/b,
/// SE(b) = sqrt(Σ (F_s − b F_bn)² / ((n − 1) Σ F_bn²)), SE(a) = SE(b)/b².
pub fn fit_a(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    if points.len() < 2 {
        return None;
    }
    let sxx: f64 = points.iter().map(|p| p.0 * p.0).sum();
    let sxy: f64 = points.iter().map(|p| p.0 * p.1).sum();
    if sxx <= 0.0 || sxy == 0.0 {
        return None;
    }
    let b = sxy / sxx;
    let res: f64 = points.iter().map(|p| (p.1 - b * p.0).powi(2)).sum();
    let se_b = (res / ((points.len() - 1) as f64 * sxx)).sqrt();
    Some((1.0 / b, se_b / (b * b)))
}

/// Intruder volume V_I = π d_I³/6 [m³].
pub fn volume(d_i: f64) -> f64 {
    PI * d_i * d_i * d_i / 6.0
}
