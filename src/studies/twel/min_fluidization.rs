//! `octograin validate min-fluidization`: the inflow under a bed of grains
//! stepped up through minimum fluidization and down again, in the meso model;
//! the bed's u_mf against Wen & Yu's (1966) correlation.
//!
//! The case (`cases/twel_min_fluidization.toml`): 1500 glass beads, d = 1 mm,
//! ρ_p = 2500 kg/m³, in water (ρ_f = 10³ kg/m³, ν = 10⁻⁶ m²/s), poured onto
//! the floor of a 10 × 10 × 25 d box, periodic across x and y, the fluid blown
//! in uniformly through the floor (an inlet, whose velocity is the superficial
//! one); Gaussian kernel (σ = 1.5 d) on cells of 1.25 d, Esteghamatian et al.'s
//! (2017) drag. Ar = ρ_f (ρ_p − ρ_f) g d³/μ² = 14 715 and Wen & Yu (AIChE J.
//! 12:610, 1966),
//!
//!   Re_mf = √(33.7² + 0.0408 Ar) − 33.7 = 7.966,   u_mf = 7.97 mm/s.
//!
//! The schedule: `POUR` s with no inflow (the grains settle), then plateaus of
//! `PLATEAU` s at u_in/u_mf,WY = 0.25 … 2 up and back down to 0.25; on each the
//! pressure drop Δp (`bed`) and the superficial inflow U are time means over
//! the plateau's last `WINDOW` s. The bed's u_mf is, as defined by Kunii &
//! Levenspiel (1991, ch. 3), where the fixed-bed branch of the
//! decreasing-velocity curve meets the buoyant weight per area W = Σ(m_p −
//! ρ_f V_p) g/A: the plateaus of that curve with Δp < 0.9 W fitted by least
//! squares to Δp = a U + b U² (Ergun's form; b = 0 if there is one, or if the
//! fit's b < 0), solved for Δp = W. Gate: within 15 % of Wen & Yu. Reported:
//! the same from the increasing curve, Ergun's (1952) u_mf at the poured bed's
//! height and ε (Δp = H · Ergun(U, ε) = W), the fixed bed's Δp over Ergun's
//! on the lowest plateau, and Δp/W on the fluidized plateaus.
//! `--out DIR`: the PNG of Δp against U, up and down, with W and Ergun's line.
//! `--quick`: plateaus at 0.5, 1, 2 and down at 1, 0.5 of u_mf,WY, 0.3 s each,
//! not gated. `min-fluidization-CLOSURE` runs the case with another closure
//! (`twel.closure`), the same gate: u_mf follows the fixed bed's drag, which
//! the closures put from 25 % below to 20 % above Ergun's at ε ≈ 0.4
//! (`packed-bed`).

use super::bed::{self, Grains, Layers};
use super::packed_bed::ergun;
use crate::studies::report::{Figure, Report};
use math::Real;
use parallel::Comm;
use std::path::Path;
use std::time::Instant;

const FILE: &str = "cases/twel_min_fluidization.toml";
const TEXT: &str = include_str!("../../../cases/twel_min_fluidization.toml");
const Z_FLOOR: Real = 0.0;
const POUR: Real = 0.4;
const PLATEAU: Real = 0.5;
const WINDOW: Real = 0.2;
const UP: &[Real] = &[0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0];
const DOWN: &[Real] = &[1.5, 1.25, 1.0, 0.75, 0.5, 0.25];
const SOURCE: &str = "Wen & Yu 1966 (docs/validation.md §8)";

/// One plateau: u_in/u_mf,WY, U (m/s), Δp (Pa), going up or not.
#[derive(Clone, Copy, Debug)]
struct Plateau {
    u: Real,
    dp: Real,
    up: bool,
}

/// u_mf of the fixed-bed plateaus `fixed` (Δp = a U + b U² = w), NaN if none.
fn crossing(fixed: &[Plateau], w: Real) -> Real {
    let s = |f: &dyn Fn(&Plateau) -> Real| fixed.iter().map(f).sum::<Real>();
    let (s2, s3, s4) = (
        s(&|p| p.u.powi(2)),
        s(&|p| p.u.powi(3)),
        s(&|p| p.u.powi(4)),
    );
    let (t1, t2) = (s(&|p| p.u * p.dp), s(&|p| p.u * p.u * p.dp));
    let det = s2 * s4 - s3 * s3;
    let linear = w * s2 / t1;
    if fixed.len() < 2 || det <= 0.0 {
        return if fixed.is_empty() { Real::NAN } else { linear };
    }
    let a = (t1 * s4 - t2 * s3) / det;
    let b = (s2 * t2 - s3 * t1) / det;
    if b < 0.0 || a <= 0.0 {
        return linear;
    }
    // the root of b U² + a U − w in the form that holds as b → 0
    2.0 * w / (a + (a * a + 4.0 * b * w).sqrt())
}

/// U of the last plateau (the lowest of the decreasing curve).
fn down_u0(done: &[Plateau]) -> Real {
    done.last().map_or(Real::NAN, |p| p.u)
}

/// u with H · Ergun(u, ε) = w, by bisection.
fn ergun_umf(w: Real, h: Real, eps: Real, d: Real, rho: Real, mu: Real) -> Real {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if h * ergun(mid, eps, d, rho, mu) < w {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

pub fn validate(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
) -> Result<Report, crate::Error> {
    let start = Instant::now();
    let text = match name.strip_prefix("min-fluidization-") {
        Some(closure) => {
            let from = "closure = \"esteghamatian_2017\"";
            debug_assert_eq!(TEXT.matches(from).count(), 1);
            TEXT.replacen(from, &format!("closure = \"{closure}\""), 1)
        }
        None => TEXT.to_string(),
    };
    let case = crate::setup::parse(&text, FILE)?;
    let (Some(f), Some(dc), Some(tc)) = (&case.flow, &case.dem, &case.twel) else {
        return Err(crate::Error::UnknownCase(format!(
            "{FILE}: a meso case with [flow], [dem] and [twel]"
        )));
    };
    let rho_f = tc.fluid_density;
    let mu = rho_f * f.nu;
    let grain = &dc.insert[0];
    let d = 2.0 * grain.radius.unwrap_or(0.0);
    let g = math::vec3::norm(dc.gravity);
    let u_wy = bed::wen_yu(grain.density, rho_f, mu, d, g);
    let (up, down, plateau, window) = if quick {
        (&[0.5, 1.0, 2.0][..], &[1.0, 0.5][..], 0.3, 0.1)
    } else {
        (UP, DOWN, PLATEAU, WINDOW)
    };
    let (mut flow, mut dem, mut meso) = crate::run::twel::build(comm, &case)?;
    let layers = Layers::of(&flow);
    let area = bed::area(&flow);
    let w = Grains::of(comm, &dem, rho_f, area).weight_per_area;
    bed::set_inlet_velocity(&mut flow, 0.0)?;
    while flow.t < POUR * (1.0 - 1e-12) {
        meso.step(comm, &mut flow, &mut dem)?;
    }
    let (h0, eps0) = Grains::of(comm, &dem, rho_f, area).bed(Z_FLOOR, area);
    let mut done = Vec::new();
    for (k, &r) in up.iter().chain(down).enumerate() {
        bed::set_inlet_velocity(&mut flow, r * u_wy)?;
        let t_end = POUR + (k + 1) as Real * plateau;
        let (mut n, mut sp) = (0.0, 0.0);
        while flow.t < t_end * (1.0 - 1e-12) {
            meso.step(comm, &mut flow, &mut dem)?;
            if flow.t >= (t_end - window) * (1.0 - 1e-12) {
                n += 1.0;
                sp += bed::pressure_drop(comm, &flow, &layers, rho_f);
            }
        }
        done.push(Plateau {
            u: r * u_wy,
            dp: sp / n,
            up: k < up.len(),
        });
    }
    let wall = start.elapsed().as_secs_f64();
    let (cells, steps) = (flow.tree.len(), flow.step);
    let branch = |up: bool| -> Vec<Plateau> {
        done.iter()
            .filter(|p| p.up == up && p.dp < 0.9 * w)
            .copied()
            .collect()
    };
    let u_down = crossing(&branch(false), w);
    let u_up = crossing(&branch(true), w);
    let u_ergun = ergun_umf(w, h0, eps0, d, rho_f, mu);
    let fig = |metric: &str, value: Real, reference: Real, gate: Real, source: &str| {
        Figure::against(
            name.to_string(),
            metric,
            value,
            reference,
            gate,
            source,
            cells,
            steps,
            wall,
        )
    };
    let gate = if quick { Real::INFINITY } else { 0.15 };
    let mut figures = vec![
        fig("u_mf (m/s), decreasing curve", u_down, u_wy, gate, SOURCE),
        fig(
            "u_mf (m/s), increasing curve",
            u_up,
            u_wy,
            Real::INFINITY,
            "Wen & Yu 1966 (reported)",
        ),
        fig(
            "Ergun's u_mf at the poured bed (m/s)",
            u_ergun,
            u_wy,
            Real::INFINITY,
            "Ergun 1952 at H, eps of the bed (reported)",
        ),
        fig(
            "fixed-bed dp / Ergun's, lowest plateau down",
            done.last().map_or(Real::NAN, |p| p.dp)
                / (h0 * ergun(down_u0(&done), eps0, d, rho_f, mu)),
            1.0,
            Real::INFINITY,
            "Ergun 1952 at H, eps of the bed (reported)",
        ),
        fig(
            "poured bed height H (d)",
            h0 / d,
            0.0,
            Real::INFINITY,
            "reported",
        ),
        fig("poured bed mean eps", eps0, 0.0, Real::INFINITY, "reported"),
    ];
    for p in done.iter().filter(|p| p.u > 1.4 * u_wy) {
        figures.push(fig(
            &format!(
                "dp/W at U = {:.4} m/s ({})",
                p.u,
                if p.up { "up" } else { "down" }
            ),
            p.dp / w,
            1.0,
            Real::INFINITY,
            "the buoyant weight per area (reported)",
        ));
    }
    if let (Some(dir), true) = (out, comm.is_root()) {
        plot(dir, name, &done, w, (h0, eps0, d, rho_f, mu))?;
    }
    Ok(Report::of(name, figures))
}

/// The PNG of Δp against U: the increasing and decreasing curves, W and
/// Ergun's line at the poured bed's height and ε.
fn plot(
    dir: &Path,
    name: &str,
    done: &[Plateau],
    w: Real,
    (h, eps, d, rho, mu): (Real, Real, Real, Real, Real),
) -> Result<(), crate::Error> {
    use io::plot::{write_png, Curve, Plot};
    let mm = |p: &Plateau| (1e3 * p.u, p.dp);
    let up: Vec<(Real, Real)> = done.iter().filter(|p| p.up).map(mm).collect();
    let down: Vec<(Real, Real)> = done.iter().filter(|p| !p.up).map(mm).collect();
    let u_max = done.iter().map(|p| p.u).fold(0.0, Real::max);
    let level = [(0.0, w), (1e3 * u_max, w)];
    let line: Vec<(Real, Real)> = (0..=40)
        .map(|k| k as Real / 40.0 * u_max)
        .map(|u| (1e3 * u, (h * ergun(u, eps, d, rho, mu)).min(1.5 * w)))
        .collect();
    let curves = [
        Curve {
            label: "increasing u_in",
            points: &up,
            reference: false,
        },
        Curve {
            label: "decreasing u_in",
            points: &down,
            reference: false,
        },
        Curve {
            label: "buoyant weight per area",
            points: &level,
            reference: true,
        },
        Curve {
            label: "Ergun at the poured bed",
            points: &line,
            reference: true,
        },
    ];
    write_png(
        &dir.join(format!("{name}.png")),
        &Plot {
            title: "pressure drop across the meso bed against the superficial inflow",
            x_label: "U (mm/s)",
            y_label: "dp (Pa)",
            curves: &curves,
            log_x: false,
            log_y: false,
        },
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{crossing, Plateau};

    /// Reference: exact, plateaus on Δp = 3 U + 2 U² meet w = 5 at U = 1
    /// (3 + 2 = 5); on a line through the origin Δp = 4 U, w = 2 at U = 1/2.
    #[test]
    fn the_fixed_bed_fit_meets_the_weight() {
        let on = |f: fn(f64) -> f64| -> Vec<Plateau> {
            [0.2, 0.4, 0.7]
                .iter()
                .map(|&u| Plateau {
                    u,
                    dp: f(u),
                    up: false,
                })
                .collect()
        };
        let u = crossing(&on(|u| 3.0 * u + 2.0 * u * u), 5.0);
        assert!((u - 1.0).abs() < 1e-12, "{u}");
        let u = crossing(&on(|u| 4.0 * u), 2.0);
        assert!((u - 0.5).abs() < 1e-12, "{u}");
    }
}
