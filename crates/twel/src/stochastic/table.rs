//! The parameters of the stochastic drag, σ(Re, ε) (the standard deviation of
//! C′_d) and T(Re, ε) (its correlation time), from a table on a full grid of
//! Reynolds numbers and fluid fractions, as Esteghamatian, Rahmani & Wachs 2017
//! extract them from filtered particle-resolved data.
//!
//! Rows (re, eps, sigma, t) must cover every grid point once, sorted by re then
//! eps (strictly increasing), with re ≥ 0, 0 < eps ≤ 1, σ ≥ 0, T ≥ 0, all finite.
//! Inside the grid σ and T are bilinear in (Re, ε); outside it they are
//! **clamped** to the nearest edge (the lookup says so), since the table is
//! data, not a law to extrapolate. A grid of one re (or one eps) value is
//! constant along that axis.
//!
//! A calibrated table (`octograin calibrate`) also says how many samples each
//! row was fitted to (`with_counts`): a lookup that gives weight to a row of
//! no samples says so (`Params::empty`), and the meso model refuses it, since
//! σ and T there are not data.

use super::super::error::TableError;
use math::Real;

/// One row of the table.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Row {
    pub re: Real,
    pub eps: Real,
    pub sigma: Real,
    pub t: Real,
}

/// σ and T at one (Re, ε).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub sigma: Real,
    pub t: Real,
    /// (Re, ε) was outside the table and the edge value was used
    pub clamped: bool,
    /// the (re, eps) of a row of no samples given weight in the bilinear
    /// lookup (`Table::with_counts`)
    pub empty: Option<(Real, Real)>,
}

/// The checked table.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    re: Vec<Real>,
    eps: Vec<Real>,
    /// row-major: re index × eps count + eps index
    sigma: Vec<Real>,
    t: Vec<Real>,
    /// samples per row, when calibrated
    counts: Option<Vec<u64>>,
}

fn check(
    row: usize,
    key: &'static str,
    value: Real,
    ok: bool,
    allowed: &'static str,
) -> Result<(), TableError> {
    if ok {
        Ok(())
    } else {
        Err(TableError::Value {
            row,
            key,
            value,
            allowed,
        })
    }
}

impl Table {
    pub fn from_rows(rows: &[Row]) -> Result<Table, TableError> {
        if rows.is_empty() {
            return Err(TableError::Empty);
        }
        for (i, r) in rows.iter().enumerate() {
            check(
                i,
                "re",
                r.re,
                r.re.is_finite() && r.re >= 0.0,
                "must be finite and >= 0",
            )?;
            check(
                i,
                "eps",
                r.eps,
                r.eps > 0.0 && r.eps <= 1.0,
                "must lie in (0, 1]",
            )?;
            check(
                i,
                "sigma",
                r.sigma,
                r.sigma.is_finite() && r.sigma >= 0.0,
                "must be finite and >= 0",
            )?;
            check(
                i,
                "t",
                r.t,
                r.t.is_finite() && r.t >= 0.0,
                "must be finite and >= 0",
            )?;
        }
        // the eps values of the first re, then the re values in steps of that count
        let n_eps = rows.iter().take_while(|r| r.re == rows[0].re).count();
        let eps: Vec<Real> = rows[..n_eps].iter().map(|r| r.eps).collect();
        let n_re = rows.len() / n_eps;
        let re: Vec<Real> = (0..n_re).map(|i| rows[i * n_eps].re).collect();
        for (i, r) in rows.iter().enumerate() {
            let (a, b) = (i / n_eps, i % n_eps);
            let expected_re = re.get(a).copied().unwrap_or(Real::NAN);
            // a row past the whole re values (a short last re) is a gap, not a panic
            let sorted =
                a < n_re && (a == 0 || re[a] > re[a - 1]) && (b == 0 || eps[b] > eps[b - 1]);
            if a >= n_re || r.re != expected_re || r.eps != eps[b] || !sorted {
                return Err(TableError::Grid {
                    row: i,
                    re: r.re,
                    eps: r.eps,
                    expected_re,
                    expected_eps: eps[b],
                    n_re,
                    n_eps,
                });
            }
        }
        if n_re * n_eps != rows.len() {
            return Err(TableError::Count {
                rows: rows.len(),
                n_re,
                n_eps,
            });
        }
        Ok(Table {
            re,
            eps,
            sigma: rows.iter().map(|r| r.sigma).collect(),
            t: rows.iter().map(|r| r.t).collect(),
            counts: None,
        })
    }

    /// The table with the samples each row was fitted to (one per row).
    pub fn with_counts(mut self, counts: Vec<u64>) -> Result<Table, TableError> {
        if counts.len() != self.sigma.len() {
            return Err(TableError::Counts {
                counts: counts.len(),
                rows: self.sigma.len(),
            });
        }
        self.counts = Some(counts);
        Ok(self)
    }

    /// σ and T at (re, eps): bilinear inside, clamped outside.
    pub fn lookup(&self, re: Real, eps: Real) -> Params {
        let (i, u, ca) = bracket(&self.re, re);
        let (j, v, cb) = bracket(&self.eps, eps);
        let n = self.eps.len();
        let at = |f: &[Real], a: usize, b: usize| f[a * n + b];
        let (i1, j1) = ((i + 1).min(self.re.len() - 1), (j + 1).min(n - 1));
        let bil = |f: &[Real]| {
            (1.0 - u) * ((1.0 - v) * at(f, i, j) + v * at(f, i, j1))
                + u * ((1.0 - v) * at(f, i1, j) + v * at(f, i1, j1))
        };
        let weights = [
            (i, j, (1.0 - u) * (1.0 - v)),
            (i, j1, (1.0 - u) * v),
            (i1, j, u * (1.0 - v)),
            (i1, j1, u * v),
        ];
        let empty = self.counts.as_ref().and_then(|c| {
            weights
                .iter()
                .find(|&&(a, b, w)| w > 0.0 && c[a * n + b] == 0)
                .map(|&(a, b, _)| (self.re[a], self.eps[b]))
        });
        Params {
            sigma: bil(&self.sigma),
            t: bil(&self.t),
            clamped: ca || cb,
            empty,
        }
    }
}

/// The cell of the sorted axis `xs` holding `x`: (lower index, fraction, clamped).
fn bracket(xs: &[Real], x: Real) -> (usize, Real, bool) {
    let n = xs.len();
    if n == 1 || x <= xs[0] {
        return (0, 0.0, x != xs[0]);
    }
    if x >= xs[n - 1] {
        return (n - 1, 0.0, x != xs[n - 1]);
    }
    let i = xs.partition_point(|&a| a <= x) - 1;
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]), false)
}
