//! Standard errors by the bootstrap over whole series (Efron & Tibshirani 1993,
//! ch. 6; resampling whole blocks of correlated data, Künsch 1989): B
//! replicates, each a draw with replacement of as many series as the bin has,
//! and the standard deviation of the estimates over the replicates.
//!
//! Why over series: the samples of one particle are correlated in time (over
//! ~T/Δt samples), so an error that treated them as independent would be too
//! small by ~√(2T/Δt); different particles are the independent units, and
//! resampling them whole keeps every correlation inside a series. Why the
//! bootstrap rather than batch means: σ and T are non-linear estimators (a
//! square root, a fitted slope of ln ρ), which the bootstrap handles as they
//! are, and batch means would need a batch length ≫ T chosen before T is known.
//! The particles of one run share a flow and may be correlated with each other;
//! the errors hold when that cross-correlation is weak (dilute or
//! well-mixed arrays), and are too small otherwise.
//!
//! The draws come from ChaCha8 (Bernstein 2008) seeded with `seed`, one stream
//! per bin, so a rerun gives the same bits and a bin's errors do not depend on
//! the other bins.

use crate::correlation::{self, Correlation};
use crate::sums::Sums;
use math::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The bootstrap standard errors of one bin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    pub mean: Real,
    pub sigma: Real,
    /// over the replicates where T is resolved; `None` if fewer than two are
    pub t: Option<Real>,
    /// the replicates where T is resolved
    pub t_resolved: usize,
}

/// The errors of the bin `bin` whose series have the sums `series`, from
/// `replicates` draws.
pub fn errors(series: &[Sums], replicates: usize, seed: u64, bin: usize, dt: Real) -> Errors {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(bin as u64);
    let n = series.len() as u32;
    let (mut means, mut sigmas, mut times) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..replicates {
        let mut s = Sums::new(series[0].lags.len() - 1, series[0].reference);
        for _ in 0..n {
            s.merge(&series[rng.random_range(0..n) as usize]);
        }
        let e = s.estimate();
        means.push(e.mean);
        sigmas.push(e.sigma);
        if let Correlation::Resolved { t } = correlation::fit(&e.rho, dt) {
            times.push(t);
        }
    }
    Errors {
        mean: spread(&means),
        sigma: spread(&sigmas),
        t: (times.len() >= 2).then(|| spread(&times)),
        t_resolved: times.len(),
    }
}

/// The standard deviation of `x` (divisor n − 1), in order.
fn spread(x: &[Real]) -> Real {
    if x.len() < 2 {
        return Real::NAN;
    }
    let n = x.len() as Real;
    let m = x.iter().sum::<Real>() / n;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<Real>() / (n - 1.0)).sqrt()
}
