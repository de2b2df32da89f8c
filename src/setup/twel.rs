//! `[twel]` + `[flow]` + `[dem]` → `twel::MesoParams`: the kernel and its width
//! in grain diameters, the closure by name, the fluid (ρ_f and μ = ρ_f ν), the
//! stochastic table read by the model's own reader (which refuses a gap, a
//! disorder, a negative σ or T, naming the row). The mesh, the flow and the DEM
//! are built as in their own cases (`mesh`, `flow`, `dem`).

use case::{Case, CaseError, Checker, TwelSpec};
use twel::projection::{Kernel, ProjectionParams};
use twel::stochastic::{Row, Table};
use twel::{DragLaw, Fluid, MesoParams, Stochastic};

/// The stochastic table of `t` (its grid checked by `Table::from_rows`).
fn table(c: &Checker, t: &TwelSpec) -> Result<Option<Stochastic>, CaseError> {
    let Some(s) = &t.stochastic else {
        return Ok(None);
    };
    let rows: Vec<Row> = s
        .table
        .iter()
        .map(|r| Row {
            re: r[0],
            eps: r[1],
            sigma: r[2],
            t: r[3],
        })
        .collect();
    let counted = |table: Table| {
        if s.counts.is_empty() {
            Ok(table)
        } else {
            table.with_counts(s.counts.clone())
        }
    };
    if !s.t_resolved.is_empty() && s.t_resolved.len() != rows.len() {
        let key = "twel.stochastic.t_resolved";
        return Err(c.error(
            c.line_for(&[key, "twel.stochastic"]),
            key,
            format!("({} values)", s.t_resolved.len()),
            format!(
                "one boolean per row of twel.stochastic.table ({} rows)",
                rows.len()
            ),
        ));
    }
    let table = Table::from_rows(&rows).and_then(counted).map_err(|e| {
        let key = "twel.stochastic.table";
        c.error(
            c.line_for(&[key, "twel.stochastic"]),
            key,
            "(these rows)",
            format!("{e}"),
        )
    })?;
    Ok(Some(Stochastic {
        table,
        seed: s.seed,
    }))
}

/// The meso model's parameters of `case` (it has `[twel]`, `[flow]`, `[dem]`,
/// checked by the case reader); `c` names the lines of what the model refuses.
pub fn params(c: &Checker, case: &Case) -> Result<MesoParams, CaseError> {
    let t = case
        .twel
        .as_ref()
        .ok_or_else(|| c.error(None, "twel", "(absent)", "a [twel] table".into()))?;
    let nu = case.flow.as_ref().map_or(0.0, |f| f.nu);
    let d = case::twel_check::reference_diameter(case).unwrap_or(0.0);
    let law: DragLaw = t.closure.parse().map_err(|e: twel::DragError| {
        c.error(
            c.index.line_of("twel.closure"),
            "twel.closure",
            format!("{:?}", t.closure),
            e.to_string(),
        )
    })?;
    if !(nu > 0.0) {
        return Err(c.error(
            c.line_for(&["flow.nu", "flow"]),
            "flow.nu",
            case::real(nu),
            "> 0 in a meso case (the drag closures need the viscosity μ = ρ_f ν)".into(),
        ));
    }
    let kernel = match t.kernel.as_str() {
        "bounding_cube" => Kernel::BoundingCube,
        _ if t.diffusion == "explicit" => Kernel::GaussianExplicit {
            sigma: t.kernel_width,
        },
        _ => Kernel::Gaussian {
            sigma: t.kernel_width,
            steps: t.diffusion_steps as usize,
        },
    };
    let p = MesoParams {
        projection: ProjectionParams {
            kernel,
            diameter: d,
            tolerance: t.tolerance,
        },
        law,
        fluid: Fluid {
            density: t.fluid_density,
            viscosity: t.fluid_density * nu,
        },
        stochastic: table(c, t)?,
        eps_min: t.eps_min,
    };
    p.check().map_err(|e| {
        c.error(
            c.index.line_of("twel"),
            "twel",
            "(these keys)",
            e.to_string(),
        )
    })?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    /// Reference: the model's own list — the case's closure names are the
    /// model's, in its order.
    #[test]
    fn the_case_names_the_model_s_closures() {
        let model: Vec<&str> = twel::DragLaw::ALL.iter().map(|l| l.name()).collect();
        assert_eq!(model, case::CLOSURES);
    }
}
