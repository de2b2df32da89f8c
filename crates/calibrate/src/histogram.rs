//! The histogram of the standardised fluctuation z = (C′ − ⟨C′⟩)/σ of one bin,
//! to set against the standard normal density φ(z) = e^(−z²/2)/√(2π): the
//! Ornstein–Uhlenbeck model of Esteghamatian, Rahmani & Wachs 2017 (§3) assumes
//! a Gaussian C′, and this is where a skewed or heavy-tailed one shows. Equal
//! bins on [−range, range]; the values beyond are counted, not dropped.

use math::Real;

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Histogram {
    /// the bins cover [−range, range]
    pub range: Real,
    pub counts: Vec<u64>,
    pub below: u64,
    pub above: u64,
}

impl Histogram {
    pub fn new(range: Real, bins: usize) -> Histogram {
        Histogram {
            range,
            counts: vec![0; bins],
            below: 0,
            above: 0,
        }
    }

    pub fn width(&self) -> Real {
        2.0 * self.range / self.counts.len() as Real
    }

    pub fn add(&mut self, z: Real) {
        if z < -self.range {
            self.below += 1;
        } else if z > self.range {
            self.above += 1;
        } else {
            let last = self.counts.len() - 1;
            let k = ((z + self.range) / self.width()) as usize;
            self.counts[k.min(last)] += 1;
        }
    }

    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.below + self.above
    }

    /// (lower edge, upper edge, density) of each bin: count / (total × width),
    /// which integrates to the fraction inside the range.
    pub fn bars(&self) -> Vec<(Real, Real, Real)> {
        let (w, n) = (self.width(), self.total().max(1) as Real);
        (0..self.counts.len())
            .map(|k| {
                let lo = -self.range + k as Real * w;
                (lo, lo + w, self.counts[k] as Real / (n * w))
            })
            .collect()
    }
}

/// The standard normal density.
pub fn normal_density(z: Real) -> Real {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts land in their bins, the tails outside, the edges inside; the
    /// densities integrate to the fraction inside (exact arithmetic).
    #[test]
    fn values_land_in_their_bins_and_the_tails_are_counted() {
        let mut h = Histogram::new(2.0, 4);
        for z in [-2.5, -2.0, -0.5, 0.0, 0.1, 1.99, 2.0, 3.0] {
            h.add(z);
        }
        assert_eq!(
            (h.counts.clone(), h.below, h.above),
            (vec![1, 1, 2, 2], 1, 1)
        );
        let inside: Real = h.bars().iter().map(|b| (b.1 - b.0) * b.2).sum();
        assert!((inside - 6.0 / 8.0).abs() < 1e-15);
        assert!((normal_density(0.0) - 0.398_942_280_401_432_7).abs() < 1e-15);
    }
}
