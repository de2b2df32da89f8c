//! The fit of every bin: the statistics of C′_d that the stochastic drag of
//! Esteghamatian, Rahmani & Wachs 2017 (§3, Fig. 4) needs, from filtered samples.
//!
//! Per bin, over its samples (`sums` has the formulas):
//!
//! - the mean correction m = ⟨c_d / c̄⟩ of the deterministic closure;
//! - the fluctuation C′ = c_d − m c̄ (the meso model's C_d^t = m C̄ + C′, or
//!   C̄ + C′ when m = 1) and σ, the standard deviation of C′;
//! - the autocorrelation ρ(τₖ) of (C′ − ⟨C′⟩)/σ over the pairs whose first
//!   sample lies in the bin, and the correlation time T from it (`correlation`);
//! - standard errors of m, σ and T by the bootstrap over whole series
//!   (`bootstrap`, which says why);
//! - the histogram of (C′ − ⟨C′⟩)/σ (`histogram`).
//!
//! Every sum runs in the order of the samples sorted by (run, particle, step),
//! then of the series, so the same samples in any order give the same bits.

use crate::bins::Bins;
use crate::bootstrap;
use crate::correlation::{self, Correlation};
use crate::error::Error;
use crate::histogram::Histogram;
use crate::sample::Sample;
use crate::series;
use crate::sums::Sums;
use math::Real;

/// How to fit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Params {
    /// bootstrap replicates B (≥ 2)
    pub replicates: usize,
    /// the seed of the bootstrap's draws
    pub seed: u64,
    /// the longest lag of the autocorrelation, in samples (≥ 1)
    pub max_lag: usize,
    /// the histogram's bins over [−histogram_range, histogram_range] of C′/σ
    pub histogram_bins: usize,
    pub histogram_range: Real,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            replicates: 200,
            seed: 2017,
            max_lag: 200,
            histogram_bins: 32,
            histogram_range: 4.0,
        }
    }
}

impl Params {
    fn check(&self) -> Result<(), Error> {
        let fail = |key, value: String, allowed| {
            Err(Error::Param {
                key,
                value,
                allowed,
            })
        };
        if self.replicates < 2 {
            return fail("replicates", self.replicates.to_string(), "must be >= 2");
        }
        if self.max_lag < 1 {
            return fail("max_lag", self.max_lag.to_string(), "must be >= 1");
        }
        if self.histogram_bins < 1 {
            return fail(
                "histogram_bins",
                self.histogram_bins.to_string(),
                "must be >= 1",
            );
        }
        if !(self.histogram_range > 0.0 && self.histogram_range.is_finite()) {
            return fail(
                "histogram_range",
                self.histogram_range.to_string(),
                "must be finite and > 0",
            );
        }
        Ok(())
    }
}

/// The fit of one bin. With no samples: count 0, the estimates NaN (σ written 0).
#[derive(Clone, Debug, PartialEq)]
pub struct BinFit {
    pub count: usize,
    /// distinct (run, particle) series with a sample in the bin
    pub series: usize,
    pub mean: Real,
    pub mean_err: Real,
    /// ⟨C′⟩, zero when c̄ is constant over the bin
    pub offset: Real,
    pub sigma: Real,
    pub sigma_err: Real,
    pub correlation: Correlation,
    /// the bootstrap error of T, when T and at least two replicates are resolved
    pub t_err: Option<Real>,
    /// how many of the replicates resolve T
    pub t_resolved_replicates: usize,
    /// ρ(k Δt), k = 0.. (the lags with pairs)
    pub rho: Vec<Real>,
    /// the pairs at each lag of `rho`
    pub pairs: Vec<Real>,
    pub histogram: Histogram,
}

/// The fit of all bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    pub bins: Bins,
    pub params: Params,
    /// the sample spacing (0 if no series has two samples)
    pub dt: Real,
    pub samples: usize,
    /// samples outside every bin
    pub outside: usize,
    /// one per bin, in the bins' order
    pub fits: Vec<BinFit>,
}

/// Fit every bin of `bins` to `samples`.
pub fn fit(samples: &[Sample], bins: &Bins, params: &Params) -> Result<Fit, Error> {
    params.check()?;
    let sorted = series::sort(samples)?;
    let s = &sorted.samples;
    let dt = sorted.dt.unwrap_or(0.0);
    let bin: Vec<Option<usize>> = s.iter().map(|x| bins.locate(x.re, x.eps)).collect();
    // the reference of each bin: its first sample
    let mut reference: Vec<Option<[Real; 2]>> = vec![None; bins.len()];
    for (x, b) in s.iter().zip(&bin) {
        if let Some(b) = *b {
            reference[b].get_or_insert([x.c_d, x.c_bar]);
        }
    }
    // per bin, the sums of each series that visits it, in series order
    let mut per_bin: Vec<Vec<Sums>> = vec![Vec::new(); bins.len()];
    for range in &sorted.series {
        let mut mine: Vec<(usize, Sums)> = Vec::new();
        for i in range.clone() {
            let Some(b) = bin[i] else { continue };
            let at = match mine.iter().position(|m| m.0 == b) {
                Some(p) => p,
                None => {
                    let r = reference[b].expect("a bin with a sample has a reference");
                    mine.push((b, Sums::new(params.max_lag, r)));
                    mine.len() - 1
                }
            };
            let sums = &mut mine[at].1;
            sums.add_ratio(s[i].c_d / s[i].c_bar);
            let x = sums.centred(s[i].c_d, s[i].c_bar);
            for k in 0..=params.max_lag.min(range.end - 1 - i) {
                let y = sums.centred(s[i + k].c_d, s[i + k].c_bar);
                sums.add_pair(k, x, y);
            }
        }
        mine.sort_by_key(|m| m.0);
        for (b, sums) in mine {
            per_bin[b].push(sums);
        }
    }
    let mut fits: Vec<BinFit> = per_bin
        .iter()
        .enumerate()
        .map(|(b, series)| fit_bin(series, b, dt, params))
        .collect();
    // the histograms: a second pass, with each bin's m, ⟨C′⟩ and σ
    for (x, b) in s.iter().zip(&bin) {
        if let Some(b) = *b {
            let f = &mut fits[b];
            if f.sigma > 0.0 {
                let z = (x.c_d - f.mean * x.c_bar - f.offset) / f.sigma;
                f.histogram.add(z);
            }
        }
    }
    Ok(Fit {
        bins: bins.clone(),
        params: *params,
        dt,
        samples: s.len(),
        outside: bin.iter().filter(|b| b.is_none()).count(),
        fits,
    })
}

fn fit_bin(series: &[Sums], b: usize, dt: Real, p: &Params) -> BinFit {
    let histogram = Histogram::new(p.histogram_range, p.histogram_bins);
    if series.is_empty() {
        return BinFit {
            count: 0,
            series: 0,
            mean: Real::NAN,
            mean_err: Real::NAN,
            offset: Real::NAN,
            sigma: Real::NAN,
            sigma_err: Real::NAN,
            correlation: Correlation::Undefined,
            t_err: None,
            t_resolved_replicates: 0,
            rho: Vec::new(),
            pairs: Vec::new(),
            histogram,
        };
    }
    let mut all = Sums::new(p.max_lag, series[0].reference);
    for s in series {
        all.merge(s);
    }
    let e = all.estimate();
    let correlation = correlation::fit(&e.rho, dt);
    let err = bootstrap::errors(series, p.replicates, p.seed, b, dt);
    BinFit {
        count: e.n as usize,
        series: series.len(),
        mean: e.mean,
        mean_err: err.mean,
        offset: e.offset,
        sigma: e.sigma,
        sigma_err: err.sigma,
        correlation,
        t_err: err.t.filter(|_| correlation.time().is_some()),
        t_resolved_replicates: err.t_resolved,
        rho: e.rho,
        pairs: e.pairs,
        histogram,
    }
}
