//! The PNGs of `validate meso-bed --out DIR` (`io::plot`, plotters): the
//! granular temperatures θ_x(t) and θ_z(t) of every variant on one plot, the
//! window-mean ε(z) profiles, and Δp(t) over the buoyant weight per area with
//! the level 1 it must reach (docs/validation.md §8).

use super::bed::Variant;
use io::plot::{write_png, Curve, Plot};
use math::Real;
use std::path::Path;

/// The three PNGs NAME_theta.png, NAME_eps.png, NAME_dp.png in `dir`.
pub fn write(dir: &Path, name: &str, done: &[Variant], t_avg: Real) -> Result<(), crate::Error> {
    let col = |v: &Variant, k: usize| -> Vec<(Real, Real)> {
        v.series.iter().map(|r| (r[0], r[k])).collect()
    };
    let labels: Vec<[String; 2]> = done
        .iter()
        .map(|v| {
            [
                format!("{} theta_x", v.label),
                format!("{} theta_z", v.label),
            ]
        })
        .collect();
    let thetas: Vec<[Vec<(Real, Real)>; 2]> = done.iter().map(|v| [col(v, 2), col(v, 3)]).collect();
    let curves: Vec<Curve> = labels
        .iter()
        .zip(&thetas)
        .flat_map(|(l, p)| {
            (0..2).map(move |k| Curve {
                label: &l[k],
                points: &p[k],
                reference: false,
            })
        })
        .collect();
    write_png(
        &dir.join(format!("{name}_theta.png")),
        &Plot {
            title: "granular temperature of the grains (transverse x, vertical z)",
            x_label: "t (s)",
            y_label: "theta (m^2/s^2)",
            curves: &curves,
            log_x: false,
            log_y: false,
        },
    )?;
    let curves: Vec<Curve> = done
        .iter()
        .map(|v| Curve {
            label: v.label,
            points: &v.profile,
            reference: false,
        })
        .collect();
    write_png(
        &dir.join(format!("{name}_eps.png")),
        &Plot {
            title: &format!("fluid fraction of the cell layers, mean over t >= {t_avg} s"),
            x_label: "z above the floor (d)",
            y_label: "eps",
            curves: &curves,
            log_x: false,
            log_y: false,
        },
    )?;
    let dps: Vec<Vec<(Real, Real)>> = done.iter().map(|v| col(v, 1)).collect();
    let t_end = done
        .iter()
        .flat_map(|v| v.series.last())
        .map(|r| r[0])
        .fold(0.0, Real::max);
    let level = [(0.0, 1.0), (t_end, 1.0)];
    let mut curves: Vec<Curve> = done
        .iter()
        .zip(&dps)
        .map(|(v, p)| Curve {
            label: v.label,
            points: p,
            reference: false,
        })
        .collect();
    curves.push(Curve {
        label: "buoyant weight per area",
        points: &level,
        reference: true,
    });
    write_png(
        &dir.join(format!("{name}_dp.png")),
        &Plot {
            title: "pressure drop over the bed's buoyant weight per area",
            x_label: "t (s)",
            y_label: "dp / W",
            curves: &curves,
            log_x: false,
            log_y: false,
        },
    )?;
    Ok(())
}
