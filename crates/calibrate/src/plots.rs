//! The two figures of a calibration, one panel per bin with samples (`plotters`,
//! bitmap backend), each written atomically (NAME.tmp.png drawn, then renamed):
//!
//! - `histograms`: the density of (C′ − ⟨C′⟩)/σ as bars against the standard
//!   normal φ(z) (the Gaussian C′ of the Ornstein–Uhlenbeck model);
//! - `autocorrelations`: ρ(τ) against exp(−τ/T) for the fitted T, or against the
//!   level e⁻¹ it never crossed when T is only bounded.
//!
//! Text needs a system sans-serif font (fontconfig); without one the error
//! says so and no file is left behind.

use crate::correlation::Correlation;
use crate::error::Error;
use crate::fit::Fit;
use crate::histogram::normal_density;
use math::Real;
use plotters::prelude::*;
use std::path::Path;

const PANEL: (u32, u32) = (360, 260);

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// The bins with samples, and the panel grid (columns, rows) for them.
fn layout(fit: &Fit) -> (Vec<usize>, (usize, usize)) {
    let bins: Vec<usize> = (0..fit.fits.len())
        .filter(|&b| fit.fits[b].count > 0 && fit.fits[b].sigma > 0.0)
        .collect();
    let cols = (bins.len() as Real).sqrt().ceil().max(1.0) as usize;
    let rows = bins.len().div_ceil(cols).max(1);
    (bins, (cols, rows))
}

fn title(fit: &Fit, b: usize) -> String {
    let ((r0, r1), (e0, e1)) = fit.bins.ranges(b);
    format!("Re [{r0}, {r1}) ε [{e0}, {e1}) n={}", fit.fits[b].count)
}

/// Draw with `draw` to `path`.tmp.png, then rename it over `path`.
fn atomically(
    path: &Path,
    fit: &Fit,
    draw: impl Fn(&Path, &Fit, &[usize], (usize, usize)) -> DrawResult,
) -> Result<(), Error> {
    let (bins, grid) = layout(fit);
    let fail = |detail: String| Error::Plot {
        path: path.to_path_buf(),
        detail,
    };
    if bins.is_empty() {
        return Err(fail("no bin has a fluctuation to plot".into()));
    }
    let tmp = path.with_extension("tmp.png");
    if let Err(e) = draw(&tmp, fit, &bins, grid) {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(format!("drawing the plot: {e}")));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(format!("renaming {} to it: {e}", tmp.display()))
    })
}

/// The histograms of C′/σ per bin against the standard normal density.
pub fn histograms(path: &Path, fit: &Fit) -> Result<(), Error> {
    atomically(path, fit, draw_histograms)
}

/// The autocorrelations per bin against exp(−τ/T).
pub fn autocorrelations(path: &Path, fit: &Fit) -> Result<(), Error> {
    atomically(path, fit, draw_autocorrelations)
}

fn draw_histograms(tmp: &Path, fit: &Fit, bins: &[usize], (c, r): (usize, usize)) -> DrawResult {
    let size = (PANEL.0 * c as u32, PANEL.1 * r as u32);
    let root = BitMapBackend::new(tmp, size).into_drawing_area();
    root.fill(&WHITE)?;
    let range = fit.params.histogram_range;
    for (&b, area) in bins.iter().zip(root.split_evenly((r, c))) {
        let bars = fit.fits[b].histogram.bars();
        let top = bars
            .iter()
            .map(|x| x.2)
            .fold(normal_density(0.0), Real::max)
            * 1.1;
        let mut chart = ChartBuilder::on(&area)
            .caption(title(fit, b), ("sans-serif", 14))
            .margin(6)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(-range..range, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc("(C′ − ⟨C′⟩)/σ")
            .y_desc("density")
            .draw()?;
        chart
            .draw_series(bars.iter().map(|&(lo, hi, d)| {
                Rectangle::new([(lo, 0.0), (hi, d)], BLUE.mix(0.4).filled())
            }))?;
        let n = 200;
        let normal = (0..=n).map(|i| {
            let z = -range + 2.0 * range * i as Real / n as Real;
            (z, normal_density(z))
        });
        chart.draw_series(LineSeries::new(normal, RED.stroke_width(2)))?;
    }
    root.present()?;
    Ok(())
}

fn draw_autocorrelations(
    tmp: &Path,
    fit: &Fit,
    bins: &[usize],
    (c, r): (usize, usize),
) -> DrawResult {
    let size = (PANEL.0 * c as u32, PANEL.1 * r as u32);
    let root = BitMapBackend::new(tmp, size).into_drawing_area();
    root.fill(&WHITE)?;
    let dt = fit.dt;
    for (&b, area) in bins.iter().zip(root.split_evenly((r, c))) {
        let f = &fit.fits[b];
        // out to 5 T where T is fitted (the decay, not the noise floor), else every lag
        let mut tau_max = ((f.rho.len().max(2) - 1) as Real * dt).max(Real::MIN_POSITIVE);
        if let Correlation::Resolved { t } = f.correlation {
            if t > 0.0 {
                tau_max = tau_max.min(5.0 * t).max(dt);
            }
        }
        let shown = ((tau_max / dt.max(Real::MIN_POSITIVE)) as usize + 1).min(f.rho.len());
        let low = f.rho[..shown].iter().copied().fold(0.0, Real::min) - 0.05;
        let caption = match f.correlation {
            Correlation::Resolved { t } => format!("{}  T={t:.3e}", title(fit, b)),
            Correlation::LowerBound { tau_max } => format!("{}  T>{tau_max:.3e}", title(fit, b)),
            Correlation::Undefined => title(fit, b),
            Correlation::Unmeasured => format!("{}  T not measured", title(fit, b)),
        };
        let mut chart = ChartBuilder::on(&area)
            .caption(caption, ("sans-serif", 14))
            .margin(6)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(0.0..tau_max, low..1.05)?;
        chart
            .configure_mesh()
            .x_desc("τ  (dashed: exp(−τ/T), or the level e⁻¹)")
            .y_desc("ρ(τ)")
            .draw()?;
        let pts = f.rho[..shown]
            .iter()
            .enumerate()
            .map(|(k, &p)| (k as Real * dt, p));
        chart.draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))?;
        let n = 200;
        let grid = (0..=n).map(move |i| tau_max * i as Real / n as Real);
        match f.correlation {
            Correlation::Resolved { t } if t > 0.0 => {
                let model = grid.map(|x| (x, (-x / t).exp()));
                chart.draw_series(DashedLineSeries::new(model, 6, 4, RED.stroke_width(2)))?;
            }
            _ => {
                let level = grid.map(|x| (x, (-1.0 as Real).exp()));
                chart.draw_series(DashedLineSeries::new(level, 6, 4, BLACK.into()))?;
            }
        }
    }
    root.present()?;
    Ok(())
}
