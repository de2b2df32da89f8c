//! The (Re, ε) bins of a calibration: edges Re₀ < Re₁ < … and ε₀ < ε₁ < …,
//! bin (i, j) = [Reᵢ, Reᵢ₊₁) × [εⱼ, εⱼ₊₁), half-open except that the last edge
//! of each axis is closed (a sample at ε = 1 on the edge ε = 1 is in). Bins are
//! numbered re-major, i·(number of ε bins) + j: the order of the rows of
//! `twel::stochastic::Table` (sorted by re, then eps), so the fit, the file
//! and the meso model's table share one index.
//!
//! A bin stands for its centre ((Reᵢ + Reᵢ₊₁)/2, (εⱼ + εⱼ₊₁)/2), the node of
//! the meso model's bilinear table. Re ≥ 0 and 0 ≤ ε ≤ 1 are the physical
//! ranges; edges outside them are refused, so every centre is a valid row.

use crate::error::Error;
use math::Real;

/// The checked edges.
#[derive(Clone, Debug, PartialEq)]
pub struct Bins {
    re: Vec<Real>,
    eps: Vec<Real>,
}

fn check(
    key: &'static str,
    edges: &[Real],
    lo: Real,
    hi: Real,
    range: &'static str,
) -> Result<(), Error> {
    let fail = |allowed| {
        Err(Error::Edges {
            key,
            value: edges.to_vec(),
            allowed,
        })
    };
    if edges.len() < 2 {
        return fail("at least 2 edges (one bin)");
    }
    if !edges.iter().all(|&e| e.is_finite() && e >= lo && e <= hi) {
        return fail(range);
    }
    if !edges.windows(2).all(|w| w[1] > w[0]) {
        return fail("edges must be strictly increasing");
    }
    Ok(())
}

impl Bins {
    /// Bins from the edges in Re (`re_edges`) and in ε (`eps_edges`).
    pub fn new(re_edges: &[Real], eps_edges: &[Real]) -> Result<Bins, Error> {
        check(
            "re_edges",
            re_edges,
            0.0,
            Real::INFINITY,
            "edges must be finite and >= 0",
        )?;
        check("eps_edges", eps_edges, 0.0, 1.0, "edges must lie in [0, 1]")?;
        Ok(Bins {
            re: re_edges.to_vec(),
            eps: eps_edges.to_vec(),
        })
    }

    pub fn re_edges(&self) -> &[Real] {
        &self.re
    }

    pub fn eps_edges(&self) -> &[Real] {
        &self.eps
    }

    /// Number of bins along Re and along ε.
    pub fn shape(&self) -> (usize, usize) {
        (self.re.len() - 1, self.eps.len() - 1)
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        let (a, b) = self.shape();
        a * b
    }

    /// Never: there is at least one bin.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The bin holding (re, eps), or `None` outside every bin (or NaN).
    pub fn locate(&self, re: Real, eps: Real) -> Option<usize> {
        let i = axis(&self.re, re)?;
        let j = axis(&self.eps, eps)?;
        Some(i * (self.eps.len() - 1) + j)
    }

    /// The Re range [lo, hi) and the ε range of bin `b`.
    pub fn ranges(&self, b: usize) -> ((Real, Real), (Real, Real)) {
        let n = self.eps.len() - 1;
        let (i, j) = (b / n, b % n);
        ((self.re[i], self.re[i + 1]), (self.eps[j], self.eps[j + 1]))
    }

    /// The centre (re, eps) of bin `b`.
    pub fn centre(&self, b: usize) -> (Real, Real) {
        let ((r0, r1), (e0, e1)) = self.ranges(b);
        (0.5 * (r0 + r1), 0.5 * (e0 + e1))
    }
}

/// The interval of the sorted `edges` holding `x`: [eₖ, eₖ₊₁), the last closed.
fn axis(edges: &[Real], x: Real) -> Option<usize> {
    let last = edges.len() - 1;
    if !(x >= edges[0] && x <= edges[last]) {
        return None;
    }
    Some((edges.partition_point(|&e| e <= x) - 1).min(last - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each malformed axis is refused, the key and the allowed range named.
    #[test]
    fn bad_edges_are_refused_with_the_key() {
        let e = |r: &[Real], x: &[Real]| Bins::new(r, x).unwrap_err().to_string();
        let s = e(&[1.0], &[0.4, 0.6]);
        assert!(s.contains("re_edges") && s.contains("at least 2"), "{s}");
        let s = e(&[1.0, 10.0], &[0.4, 0.4, 0.6]);
        assert!(s.contains("eps_edges") && s.contains("strictly"), "{s}");
        let s = e(&[1.0, Real::NAN], &[0.4, 0.6]);
        assert!(s.contains("re_edges") && s.contains("finite"), "{s}");
        let s = e(&[-1.0, 1.0], &[0.4, 0.6]);
        assert!(s.contains("re_edges") && s.contains(">= 0"), "{s}");
        let s = e(&[0.0, 1.0], &[0.4, 1.2]);
        assert!(s.contains("eps_edges") && s.contains("[0, 1]"), "{s}");
        let s = e(&[10.0, 1.0], &[0.4, 0.6]);
        assert!(s.contains("re_edges") && s.contains("increasing"), "{s}");
    }

    /// Half-open bins, the last edge closed, outside (and NaN) in no bin;
    /// numbering re-major as the meso table's rows.
    #[test]
    fn samples_fall_in_half_open_bins_the_last_edge_closed() {
        let b = Bins::new(&[0.0, 10.0, 100.0], &[0.4, 0.6, 0.8, 1.0]).unwrap();
        assert_eq!((b.shape(), b.len()), ((2, 3), 6));
        assert_eq!(b.locate(0.0, 0.4), Some(0));
        assert_eq!(b.locate(10.0, 0.6), Some(4)); // a lower edge belongs to the bin above
        assert_eq!(b.locate(9.999, 0.5999), Some(0));
        assert_eq!(b.locate(100.0, 1.0), Some(5)); // the last edges are in
        assert_eq!(b.locate(100.0001, 0.5), None);
        assert_eq!(b.locate(5.0, 0.39), None);
        assert_eq!(b.locate(Real::NAN, 0.5), None);
        assert_eq!(b.centre(4), (55.0, 0.7));
        assert_eq!(b.ranges(2), ((0.0, 10.0), (0.8, 1.0)));
    }
}
