//! The calibration as a TOML file (`serde`, `toml`): a `[calibration]` header
//! (what was filtered, how, from which build), the edges, one `[[bins]]` per
//! bin with its estimates and errors, and a `[twel.stochastic]` block for the
//! meso model:
//!
//! ```toml
//! [twel.stochastic]
//! table = [[re, eps, sigma, t], ...]   # the bin centres, sorted by re then eps
//! counts = [...]                       # the samples behind each row
//! t_resolved = [...]                   # false: t is the lower bound τ_max
//! ```
//!
//! in the row order `twel::stochastic::Table::from_rows` requires (the bins'
//! own order). An empty bin is written σ = 0, T = 0, count 0 (no fluctuation;
//! the meso side refuses to use a row of count 0). A bin whose T is not
//! resolved (`correlation`) is refused (`Unresolved::Refuse`, naming the bin and
//! τ_max) or written with T = τ_max, flagged `t_resolved = false` in both
//! places (`Unresolved::LowerBound`): the caller chooses. A bin with samples
//! but σ = 0 (C′ identically constant) is written σ = 0, T = 0, resolved: there
//! is no fluctuation to correlate.
//!
//! Floats are written in Rust's shortest round-trip form, so a file read back
//! gives the same bits, and the same fit gives the same file.

use crate::bins::Bins;
use crate::correlation::Correlation;
use crate::error::Error;
use crate::fit::{Fit, Params};
use math::Real;
use serde::{Deserialize, Serialize};
use std::path::Path;
use twel::stochastic::{Row, Table};

/// The strings that say what was calibrated, as the caller passes them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// the micro case (file or name)
    pub case: String,
    /// the deterministic closure c̄ is from (a `twel::DragLaw` name)
    pub closure: String,
    /// the filter kernel (bounding cube, Gaussian, …)
    pub kernel: String,
    /// the filter width, with its unit or in diameters
    pub filter_width: String,
    /// the commit and build that made the samples
    pub provenance: String,
}

/// What to do with a bin whose T is not resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unresolved {
    Refuse,
    LowerBound,
}

/// `[calibration]`: the header and how the fit was made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Section {
    #[serde(flatten)]
    pub header: Header,
    pub samples: usize,
    /// samples outside every bin
    pub outside: usize,
    pub dt: Real,
    pub fit: Params,
    /// how the errors were made
    pub errors: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Edges {
    pub re: Vec<Real>,
    pub eps: Vec<Real>,
}

/// One `[[bins]]` entry. The estimates are absent for an empty bin; `t` or
/// `t_lower_bound` is set as `t_resolved` says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bin {
    /// the centre
    pub re: Real,
    pub eps: Real,
    pub re_range: [Real; 2],
    pub eps_range: [Real; 2],
    pub count: usize,
    pub series: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_err: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_err: Option<Real>,
    pub t_resolved: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_lower_bound: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_err: Option<Real>,
}

/// `[twel.stochastic]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stochastic {
    /// [re, eps, sigma, t] per bin centre, sorted by re then eps
    pub table: Vec<[Real; 4]>,
    pub counts: Vec<usize>,
    pub t_resolved: Vec<bool>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Twel {
    pub stochastic: Stochastic,
}

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    pub calibration: Section,
    pub edges: Edges,
    pub bins: Vec<Bin>,
    pub twel: Twel,
}

const ERRORS: &str = "bootstrap over whole (run, particle) series, ChaCha8 draws";

/// A finite value, or none (NaN: an error the bootstrap could not make).
fn finite(x: Real) -> Option<Real> {
    x.is_finite().then_some(x)
}

impl Calibration {
    /// The file of `fit`, with `header`; a bin of unresolved T as `unresolved` says.
    pub fn from_fit(header: &Header, fit: &Fit, unresolved: Unresolved) -> Result<Self, Error> {
        let b: &Bins = &fit.bins;
        let (mut bins, mut table, mut counts, mut resolved) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, f) in fit.fits.iter().enumerate() {
            let ((r0, r1), (e0, e1)) = b.ranges(i);
            let (re, eps) = b.centre(i);
            let (t, bound) = match f.correlation {
                Correlation::Resolved { t } => (Some(t), None),
                Correlation::Undefined => (None, None),
                Correlation::Unmeasured => match unresolved {
                    Unresolved::Refuse => {
                        return Err(Error::Unmeasured {
                            bin: i,
                            re_lo: r0,
                            re_hi: r1,
                            eps_lo: e0,
                            eps_hi: e1,
                        })
                    }
                    Unresolved::LowerBound => (None, None),
                },
                Correlation::LowerBound { tau_max } => match unresolved {
                    Unresolved::Refuse => {
                        return Err(Error::Unresolved {
                            bin: i,
                            re_lo: r0,
                            re_hi: r1,
                            eps_lo: e0,
                            eps_hi: e1,
                            tau_max,
                        })
                    }
                    Unresolved::LowerBound => (None, Some(tau_max)),
                },
            };
            let filled = f.count > 0;
            bins.push(Bin {
                re,
                eps,
                re_range: [r0, r1],
                eps_range: [e0, e1],
                count: f.count,
                series: f.series,
                mean: filled.then_some(f.mean),
                mean_err: finite(f.mean_err),
                sigma: filled.then_some(f.sigma),
                sigma_err: finite(f.sigma_err),
                t_resolved: t.is_some(),
                t,
                t_lower_bound: bound,
                t_err: f.t_err,
            });
            let sigma = if filled { f.sigma } else { 0.0 };
            table.push([re, eps, sigma, t.or(bound).unwrap_or(0.0)]);
            counts.push(f.count);
            resolved.push(t.is_some());
        }
        Ok(Calibration {
            calibration: Section {
                header: header.clone(),
                samples: fit.samples,
                outside: fit.outside,
                dt: fit.dt,
                fit: fit.params,
                errors: ERRORS.to_string(),
            },
            edges: Edges {
                re: b.re_edges().to_vec(),
                eps: b.eps_edges().to_vec(),
            },
            bins,
            twel: Twel {
                stochastic: Stochastic {
                    table,
                    counts,
                    t_resolved: resolved,
                },
            },
        })
    }

    pub fn to_toml(&self) -> Result<String, Error> {
        toml::to_string(self).map_err(|e| Error::Toml {
            path: "(string)".into(),
            detail: e.to_string(),
        })
    }

    pub fn from_toml(text: &str, path: &Path) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| Error::Toml {
            path: path.to_path_buf(),
            detail: e.to_string(),
        })
    }

    /// Write the file atomically (`io::write_bytes`: PATH.tmp, then renamed).
    pub fn write(&self, path: &Path) -> Result<(), Error> {
        io::write_bytes(path, self.to_toml()?.as_bytes())?;
        Ok(())
    }

    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Toml {
            path: path.to_path_buf(),
            detail: format!("reading: {e}"),
        })?;
        Calibration::from_toml(&text, path)
    }

    /// The rows of `[twel.stochastic]` as the meso model's.
    pub fn rows(&self) -> Vec<Row> {
        let t = &self.twel.stochastic.table;
        t.iter()
            .map(|&[re, eps, sigma, t]| Row { re, eps, sigma, t })
            .collect()
    }

    /// The meso model's table from `[twel.stochastic]`.
    pub fn table(&self) -> Result<Table, twel::TableError> {
        Table::from_rows(&self.rows())
    }
}
