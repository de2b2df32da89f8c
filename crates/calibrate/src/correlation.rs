//! The correlation time T of C′ from its autocorrelation ρ(τₖ), τₖ = k Δt.
//! For the Ornstein–Uhlenbeck process of the meso model (Uhlenbeck & Ornstein
//! 1930) ρ(τ) = exp(−τ/T) exactly (its stationary autocorrelation; Gillespie 1996), so ln ρ is a line
//! through the origin of slope −1/T and
//!
//!   1/T = −Σₖ τₖ ln ρₖ / Σₖ τₖ²   (least squares through the origin),
//!
//! over the lags k = 1, 2, … up to (not including) the first with ρ ≤ e⁻².
//! Why e⁻²: the standard error of ρ(k) grows with k (Bartlett 1946) while ρ
//! falls, so the relative error of ln ρ blows up past a few T; the lags above
//! e⁻² reach τ ≈ 2T, enough to fix the slope, and stopping at the first one
//! below keeps a noisy tail that wanders up again out of the fit. Lag 0 is left
//! out: ρ(0) = 1 is the constraint, not data. Lag 1 always enters when ρ(1) > 0
//! (then T < Δt/2 is still estimated from the one lag, −Δt/ln ρ(1), exact for an
//! OU process sampled at Δt); ρ(1) ≤ 0 is T = 0, white noise at this sampling.
//! For an exact OU process the lag-1 estimate alone is the efficient one (its
//! error is about half this fit's on the test series of `tests/ou.rs`); the
//! fit over the lags to e⁻² is chosen because filtered drag is not exactly OU:
//! a smooth C′ has ρ flat near τ = 0, where lag 1 alone would give a T too long,
//! and the slope over the whole decay is the time the meso model needs.
//!
//! *Not resolved*: when ρ stays above e⁻¹ over every lag available (at most the
//! longest series, at most `max_lag`), the data hold τ < T only; a fit would
//! extrapolate a made-up T, so the result is the bound T > τ_max instead (fixed
//! particles in steady flow: C′ constant in time, ρ ≡ 1).

use math::Real;

/// What the autocorrelation says about T.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Correlation {
    /// T fitted from the lags where ρ > e⁻²
    Resolved { t: Real },
    /// ρ > e⁻¹ up to the longest lag: only T > tau_max is known
    LowerBound { tau_max: Real },
    /// nothing to correlate: no samples, or σ = 0
    Undefined,
    /// one sample per series (fixed particles sampled once in steady flow): no
    /// lag, so nothing is known of T; it needs series in time (free particles)
    Unmeasured,
}

impl Correlation {
    pub fn time(&self) -> Option<Real> {
        match *self {
            Correlation::Resolved { t } => Some(t),
            _ => None,
        }
    }
}

/// T from ρ(k) (ρ[0] = 1, lags spaced by `dt`).
pub fn fit(rho: &[Real], dt: Real) -> Correlation {
    if rho.is_empty() {
        return Correlation::Undefined;
    }
    if rho.len() == 1 {
        return Correlation::Unmeasured;
    }
    let tau_max = (rho.len() - 1) as Real * dt;
    let lags = &rho[1..];
    if !lags.iter().any(|&r| r <= (-1.0 as Real).exp()) {
        return Correlation::LowerBound { tau_max };
    }
    if !(lags[0] > 0.0) {
        return Correlation::Resolved { t: 0.0 };
    }
    let cut = (-2.0 as Real).exp();
    let (mut num, mut den) = (0.0, 0.0);
    for (i, &r) in lags.iter().enumerate() {
        if i > 0 && !(r > cut) {
            break;
        }
        let tau = (i + 1) as Real * dt;
        num += tau * r.ln();
        den += tau * tau;
    }
    if !(num < 0.0) {
        // ln ρ ≥ 0 on average over the fitted lags: no decay seen in them
        return Correlation::LowerBound { tau_max };
    }
    Correlation::Resolved { t: -den / num }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact: ρ = exp(−τ/T) sampled at Δt gives back T (to rounding), for T above
    /// and below Δt.
    #[test]
    fn an_exact_exponential_gives_back_its_time() {
        for (t, dt) in [(0.5, 0.05), (2.0, 0.1), (0.02, 0.05)] {
            let rho: Vec<Real> = (0..100).map(|k| (-(k as Real) * dt / t).exp()).collect();
            let Correlation::Resolved { t: got } = fit(&rho, dt) else {
                panic!("T = {t} unresolved");
            };
            assert!((got - t).abs() < 1e-12 * t, "{got} vs {t}");
        }
    }

    /// ρ ≡ 1 (constant C′) or a decay slower than the lags reach: T > τ_max.
    #[test]
    fn no_decay_below_one_over_e_is_a_lower_bound() {
        assert_eq!(
            fit(&[1.0; 11], 0.1),
            Correlation::LowerBound {
                tau_max: 10.0 * 0.1
            }
        );
        let slow: Vec<Real> = (0..20).map(|k| (-(k as Real) / 50.0).exp()).collect();
        assert_eq!(fit(&slow, 1.0), Correlation::LowerBound { tau_max: 19.0 });
        // one sample per series: no lag, nothing known of T
        assert_eq!(fit(&[1.0], 1.0), Correlation::Unmeasured);
        assert_eq!(fit(&[], 1.0), Correlation::Undefined);
        // white noise at this sampling
        assert_eq!(
            fit(&[1.0, -0.01, 0.02], 1.0),
            Correlation::Resolved { t: 0.0 }
        );
    }
}
