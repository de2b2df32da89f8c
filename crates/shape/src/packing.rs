//! Random packings of equal spheres in a periodic box: the fixed random arrays
//! of the particle-resolved drag studies (Hill, Koch & Ladd 2001; Tenneti, Garg
//! & Subramaniam 2011) and the start of a free one.
//!
//! Random sequential addition jams near a solid fraction of 0.38 (Widom 1966),
//! short of the dense arrays (up to φ ≈ 0.5) the drag studies need. The centres
//! are therefore drawn uniformly and *inflated* while being shaken, a Monte
//! Carlo form of the compression of Lubachevsky & Stillinger (1990): the hard
//! diameter σ is the closest pair's distance under the minimum image (the
//! centres start with σ small), a sweep moves every centre by a uniform
//! displacement in a cube of half-width δ and keeps it only if no pair comes
//! closer than σ, so that the closest distance never shrinks and, as the
//! shaking separates the closest pairs, grows; σ is raised to it after each
//! sweep, until σ = d + gap. Then `settle` more sweeps at that σ (Metropolis
//! hard-sphere moves, Metropolis et al. 1953) forget the inflation. δ follows
//! the acceptance towards one half.
//!
//! Every draw comes from one ChaCha stream seeded by `seed`, in sweep and
//! centre order: the same parameters give the same bits on every machine.

use super::error::PackingError;
use math::{Real, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// What to pack.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PackingParams {
    /// number of spheres
    pub n: usize,
    pub diameter: Real,
    /// the periodic box's edges (its lower corner at the origin)
    pub box_size: Vec3,
    /// the smallest surface-to-surface distance between two spheres
    pub gap: Real,
    pub seed: u64,
    /// Monte Carlo sweeps after the inflation
    pub settle: usize,
    /// sweeps the inflation may take before the packing is refused as jammed
    pub max_sweeps: usize,
}

impl PackingParams {
    /// The solid fraction n π d³ / (6 V).
    pub fn solid_fraction(&self) -> Real {
        let v: Real = self.box_size.iter().product();
        self.n as Real * PI * self.diameter.powi(3) / 6.0 / v
    }

    fn check(&self) -> Result<(), PackingError> {
        let bad = |key, value: Real, allowed| {
            Err(PackingError::Param {
                key,
                value,
                allowed,
            })
        };
        if self.n == 0 {
            return bad("n", 0.0, "at least one sphere");
        }
        if !(self.diameter.is_finite() && self.diameter > 0.0) {
            return bad("diameter", self.diameter, "finite, > 0");
        }
        if !(self.gap.is_finite() && self.gap >= 0.0) {
            return bad("gap", self.gap, "finite, >= 0");
        }
        let sigma = self.diameter + self.gap;
        for &l in &self.box_size {
            if !(l.is_finite() && l > 2.0 * sigma) {
                return bad(
                    "box_size",
                    l,
                    "finite, > 2 (diameter + gap): a sphere may not meet its own image",
                );
            }
        }
        // random close packing of equal spheres, φ ≈ 0.64 (Scott & Kilgour 1969),
        // at the hard diameter d + gap
        let phi_hard = self.solid_fraction() * (sigma / self.diameter).powi(3);
        if phi_hard > 0.6 {
            return bad(
                "solid_fraction",
                self.solid_fraction(),
                "the spheres grown by the gap must stay below 0.6 (random close packing is 0.64)",
            );
        }
        Ok(())
    }
}

/// The squared distance from `a` to `b` under the minimum image of `l`.
fn dist2(a: Vec3, b: Vec3, l: Vec3) -> Real {
    (0..3)
        .map(|k| {
            let mut d = a[k] - b[k];
            d -= l[k] * (d / l[k]).round();
            d * d
        })
        .sum()
}

/// Centres binned on a periodic grid of cells no smaller than the target hard
/// diameter σ_t, so that every centre within σ_t of a point lies in the 27
/// cells around it: a closest distance below σ_t is exact, one above it is
/// only known to exceed σ_t, which is all the sweeps ask (the same bits as
/// comparing every pair).
struct Grid {
    n: [usize; 3],
    cell: Vec3,
    bins: Vec<Vec<usize>>,
}

impl Grid {
    fn new(centres: &[Vec3], l: Vec3, sigma: Real) -> Grid {
        let n: [usize; 3] = std::array::from_fn(|k| ((l[k] / sigma).floor() as usize).max(1));
        let cell = std::array::from_fn(|k| l[k] / n[k] as Real);
        let mut g = Grid {
            n,
            cell,
            bins: vec![Vec::new(); n[0] * n[1] * n[2]],
        };
        for (i, &c) in centres.iter().enumerate() {
            let b = g.bin(c);
            g.bins[b].push(i);
        }
        g
    }

    fn coords(&self, x: Vec3) -> [usize; 3] {
        std::array::from_fn(|k| ((x[k] / self.cell[k]) as usize).min(self.n[k] - 1))
    }

    fn bin(&self, x: Vec3) -> usize {
        let c = self.coords(x);
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }

    fn moved(&mut self, i: usize, from: Vec3, to: Vec3) {
        let (a, b) = (self.bin(from), self.bin(to));
        if a != b {
            self.bins[a].retain(|&j| j != i);
            self.bins[b].push(i);
        }
    }

    /// The closest distance from `x` to a centre other than `i`, exact below σ_t.
    fn closest_to(&self, x: Vec3, i: usize, centres: &[Vec3], l: Vec3) -> Real {
        let c = self.coords(x);
        let mut cells: Vec<usize> = Vec::with_capacity(27);
        for dz in [-1i64, 0, 1] {
            for dy in [-1i64, 0, 1] {
                for dx in [-1i64, 0, 1] {
                    let w =
                        |k: usize, d: i64| (c[k] as i64 + d).rem_euclid(self.n[k] as i64) as usize;
                    cells.push((w(2, dz) * self.n[1] + w(1, dy)) * self.n[0] + w(0, dx));
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        cells
            .iter()
            .flat_map(|&b| self.bins[b].iter())
            .filter(|&&j| j != i)
            .map(|&j| dist2(x, centres[j], l))
            .fold(Real::INFINITY, Real::min)
            .sqrt()
    }

    fn closest_pair(&self, centres: &[Vec3], l: Vec3) -> Real {
        (0..centres.len())
            .map(|i| self.closest_to(centres[i], i, centres, l))
            .fold(Real::INFINITY, Real::min)
    }
}

/// One sweep at hard diameter `sigma`: the fraction of moves kept.
fn sweep(
    centres: &mut [Vec3],
    grid: &mut Grid,
    sigma: Real,
    delta: Real,
    l: Vec3,
    rng: &mut ChaCha8Rng,
) -> Real {
    let mut kept = 0usize;
    for i in 0..centres.len() {
        let trial: Vec3 = std::array::from_fn(|k| {
            let x = centres[i][k] + rng.random_range(-delta..delta);
            x.rem_euclid(l[k])
        });
        if grid.closest_to(trial, i, centres, l) >= sigma {
            grid.moved(i, centres[i], trial);
            centres[i] = trial;
            kept += 1;
        }
    }
    kept as Real / centres.len() as Real
}

/// The centres of `p.n` spheres, no two surfaces closer than `p.gap`.
pub fn random_spheres(p: &PackingParams) -> Result<Vec<Vec3>, PackingError> {
    p.check()?;
    let l = p.box_size;
    let target = p.diameter + p.gap;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let mut centres: Vec<Vec3> = (0..p.n)
        .map(|_| std::array::from_fn(|k| rng.random_range(0.0..l[k])))
        .collect();
    if p.n == 1 {
        return Ok(centres);
    }
    let mut grid = Grid::new(&centres, l, target);
    let mut sigma = grid.closest_pair(&centres, l).min(target);
    let mut delta = 0.25 * target;
    let mut sweeps = 0;
    let adapt =
        |delta: Real, kept: Real| (delta * if kept > 0.5 { 1.1 } else { 0.9 }).min(0.5 * target);
    while sigma < target {
        if sweeps == p.max_sweeps {
            return Err(PackingError::Jammed {
                n: p.n,
                diameter: p.diameter,
                gap: p.gap,
                fraction: p.solid_fraction(),
                sweeps,
                reached: sigma,
            });
        }
        let kept = sweep(&mut centres, &mut grid, sigma, delta, l, &mut rng);
        delta = adapt(delta, kept);
        sigma = grid.closest_pair(&centres, l).min(target);
        sweeps += 1;
    }
    for _ in 0..p.settle {
        let kept = sweep(&mut centres, &mut grid, target, delta, l, &mut rng);
        delta = adapt(delta, kept);
    }
    Ok(centres)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair compared: the check the grid must agree with.
    fn brute_closest_pair(c: &[Vec3], l: Vec3) -> Real {
        let mut m = Real::INFINITY;
        for i in 0..c.len() {
            for j in 0..i {
                m = m.min(dist2(c[i], c[j], l).sqrt());
            }
        }
        m
    }

    fn params(n: usize, l: Real, seed: u64) -> PackingParams {
        PackingParams {
            n,
            diameter: 1.0,
            box_size: [l; 3],
            gap: 0.05,
            seed,
            settle: 50,
            max_sweeps: 20_000,
        }
    }

    /// Exact: every pair, under the minimum image, at least d + gap apart, and
    /// every centre in the box; at φ = 0.5, beyond random sequential addition's
    /// jamming limit 0.38 (Widom 1966).
    #[test]
    fn a_dense_packing_has_no_pair_closer_than_the_gap() {
        // 61 spheres of d = 1 in a box of 4: φ = 61 π / 384 = 0.499
        let p = params(61, 4.0, 3);
        assert!((p.solid_fraction() - 0.499).abs() < 1e-3);
        let c = random_spheres(&p).unwrap();
        assert_eq!(c.len(), 61);
        let closest = brute_closest_pair(&c, p.box_size);
        assert!(closest >= 1.05, "closest pair {closest}");
        assert!(c.iter().flatten().all(|&x| (0.0..4.0).contains(&x)));
    }

    /// The same parameters give the same bits; another seed another packing.
    #[test]
    fn the_seed_decides_the_packing() {
        let a = random_spheres(&params(20, 4.0, 1)).unwrap();
        let b = random_spheres(&params(20, 4.0, 1)).unwrap();
        let c = random_spheres(&params(20, 4.0, 2)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    /// A packing past random close packing is refused before any sweep.
    #[test]
    fn too_dense_is_refused() {
        let e = random_spheres(&params(80, 4.0, 1)).unwrap_err();
        assert!(
            matches!(
                e,
                PackingError::Param {
                    key: "solid_fraction",
                    ..
                }
            ),
            "{e}"
        );
        let e = random_spheres(&params(2, 2.0, 1)).unwrap_err();
        assert!(
            matches!(
                e,
                PackingError::Param {
                    key: "box_size",
                    ..
                }
            ),
            "{e}"
        );
    }
}
