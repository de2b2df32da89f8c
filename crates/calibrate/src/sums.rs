//! The sufficient statistics of one bin over a set of series, from which the
//! estimates of a bin (and of each bootstrap replicate, a multiset of whole
//! series) follow without another pass over the samples.
//!
//! With r = c_d / c̄ and the bin's reference (d₀, b₀) (its first sample, to keep
//! the sums well conditioned), each sample carries x = (c_d − d₀, c̄ − b₀, 1) and
//! each lag k the sums Sₖ = Σ xᵢ xᵢ₊ₖᵀ over the pairs of one series whose first
//! sample lies in the bin (k = 0: the samples themselves). Then
//!
//!   m = Σ r / n,   C′ = c_d − m c̄,   μ = ⟨C′⟩,   w = (1, −m, −(Σx₁ − m Σx₂)/n),
//!   σ² = wᵀ S₀ w / n,   ρ(k) = wᵀ Sₖ w / (Pₖ σ²),   Pₖ = (Sₖ)₃₃ pairs at lag k,
//!
//! since wᵀxᵢ = C′ᵢ − μ exactly. ρ(k) is the autocorrelation of (C′ − μ)/σ
//! averaged over the series, each weighted by its number of pairs at lag k (the
//! pooled estimate, normalised by the bin's σ, not each series' own: a series
//! of constant C′ keeps ρ = 1, as it should). σ² divides by n, not n − 1: with
//! correlated samples the bias is ~1/N_eff, not 1/n, and is below the bootstrap
//! error for any bin worth fitting.

use math::Real;

/// Σ x xᵀ of one lag, row-major 3 × 3.
pub type Lag = [Real; 9];

/// The sums of one bin over some series.
#[derive(Clone, Debug, PartialEq)]
pub struct Sums {
    /// (d₀, b₀): the values x is centred on
    pub reference: [Real; 2],
    pub ratio: Real,
    /// index k = 0..=max lag
    pub lags: Vec<Lag>,
}

/// The estimates from some `Sums`.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub n: Real,
    pub mean: Real,
    /// ⟨C′⟩ (C′ = c_d − m c̄ has mean zero only when c̄ is constant)
    pub offset: Real,
    pub sigma: Real,
    /// ρ(k) for k = 0..: the lags with pairs (ρ(0) = 1); empty when σ = 0
    pub rho: Vec<Real>,
    /// the number of pairs at each lag of `rho`
    pub pairs: Vec<Real>,
}

/// A variance below this fraction of the mean square of the centred values is
/// rounding, not a fluctuation.
const ZERO_VARIANCE: Real = 1e-24;

impl Sums {
    pub fn new(max_lag: usize, reference: [Real; 2]) -> Sums {
        Sums {
            reference,
            ratio: 0.0,
            lags: vec![[0.0; 9]; max_lag + 1],
        }
    }

    /// The centred x of a sample (c_d, c̄).
    pub fn centred(&self, c_d: Real, c_bar: Real) -> [Real; 3] {
        [c_d - self.reference[0], c_bar - self.reference[1], 1.0]
    }

    /// A sample of the bin: its ratio r = c_d / c̄.
    pub fn add_ratio(&mut self, r: Real) {
        self.ratio += r;
    }

    /// A pair at lag k: the first sample's x and the later one's.
    pub fn add_pair(&mut self, k: usize, x: [Real; 3], y: [Real; 3]) {
        let s = &mut self.lags[k];
        for p in 0..3 {
            for q in 0..3 {
                s[3 * p + q] += x[p] * y[q];
            }
        }
    }

    /// Add another set of series' sums of the same bin (in the caller's order).
    pub fn merge(&mut self, o: &Sums) {
        self.ratio += o.ratio;
        for (a, b) in self.lags.iter_mut().zip(&o.lags) {
            for (u, v) in a.iter_mut().zip(b) {
                *u += v;
            }
        }
    }

    pub fn count(&self) -> Real {
        self.lags[0][8]
    }

    pub fn estimate(&self) -> Estimate {
        let n = self.count();
        let s0 = &self.lags[0];
        let mean = self.ratio / n;
        let shift = (s0[2] - mean * s0[5]) / n;
        let w = [1.0, -mean, -shift];
        let form = |s: &Lag| {
            let mut f = 0.0;
            for p in 0..3 {
                for q in 0..3 {
                    f += w[p] * s[3 * p + q] * w[q];
                }
            }
            f
        };
        let var = form(s0) / n;
        let scale = (s0[0] + mean * mean * s0[4]) / n;
        let sigma = if var > ZERO_VARIANCE * scale {
            var.sqrt()
        } else {
            0.0
        };
        let (mut rho, mut pairs) = (Vec::new(), Vec::new());
        if sigma > 0.0 {
            for s in self.lags.iter().take_while(|s| s[8] > 0.0) {
                rho.push(form(s) / (s[8] * var));
                pairs.push(s[8]);
            }
        }
        Estimate {
            n,
            mean,
            offset: shift + self.reference[0] - mean * self.reference[1],
            sigma,
            rho,
            pairs,
        }
    }
}
