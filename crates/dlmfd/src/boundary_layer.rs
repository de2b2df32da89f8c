//! The surface level of a boundary layer (`dlmfd.refine.boundary_layer_cells`):
//! the laminar boundary layer on a body of diameter d at Re = U d / ν thins like
//!
//!   δ = C d Re^(−1/2),  C = 1                                         (1)
//!
//! (Prandtl's boundary-layer scaling, δ/l ~ (ν/(U l))^(1/2); Schlichting &
//! Gersten 2000, ch. 2). The constant: at the front stagnation point of a
//! sphere the outer flow is u = a s, a = 3U/d (the potential flow past a
//! sphere, u_θ = (3/2) U sin θ on its surface), and Homann's axisymmetric
//! stagnation-point layer (Homann 1936: f''' + 2 f f'' + 1 − f'² = 0, f(0) =
//! f'(0) = 0, f'(∞) = 1, u = a r f'(η), η = z √(a/ν)) has f''(0) = 1.312 and
//! reaches 99 % of the outer speed at η ≈ 1.95 (integrated by shooting), so
//! δ₉₉ ≈ 1.95/√3 · d Re^(−1/2) = 1.12 d Re^(−1/2) there; downstream the layer
//! thickens towards separation. C = 1 is that stagnation value rounded down by
//! 11 %, less than the factor of two between two levels.
//!
//! `cells` = N cells across δ: the surface level is the coarsest L whose cell
//! h_L = root size / 2^L satisfies h_L ≤ δ/N, never coarser than the level of
//! `cells_per_diameter` (the floor); the finest shell widens to `SHELL_DELTAS`
//! δ on each side of the surface (never narrower than the case's `shell`), the
//! existing grading beyond it.

use super::refine::SurfaceRefine;
use super::DlmfdError;
use math::Real;
use octree::Domain;

/// The half-width of the finest shell, in boundary-layer thicknesses (1): the
/// layer and as much again for its thickening towards separation.
pub const SHELL_DELTAS: Real = 2.0;

/// The finest surface level the rule may choose (the level of
/// `SurfaceRefine::for_diameter`'s limit).
pub const MAX_SURFACE_LEVEL: u8 = 15;

/// N cells across the boundary layer of a body of diameter `d` at `reynolds`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryLayer {
    pub cells: u32,
    pub reynolds: Real,
    pub diameter: Real,
}

impl BoundaryLayer {
    /// δ = d Re^(−1/2), eq. (1).
    pub fn thickness(&self) -> Real {
        self.diameter / self.reynolds.sqrt()
    }

    /// The coarsest level L ≥ `floor` with root size / 2^L ≤ δ/N.
    pub fn level(&self, domain: &Domain, floor: u8) -> Result<u8, DlmfdError> {
        if !(self.reynolds.is_finite() && self.reynolds > 0.0) {
            return Err(DlmfdError::Param {
                what: "Reynolds number U d / nu of the boundary layer",
                value: self.reynolds,
                allowed: "finite, > 0 (a speed and nu > 0)",
            });
        }
        if !(1..=8).contains(&self.cells) {
            return Err(DlmfdError::Param {
                what: "cells across the boundary layer",
                value: self.cells as Real,
                allowed: "1..=8",
            });
        }
        let h = self.thickness() / self.cells as Real;
        let mut level = floor;
        while domain.cell_size(level) > h {
            if level >= MAX_SURFACE_LEVEL {
                return Err(DlmfdError::Param {
                    what: "boundary-layer cell size d Re^-1/2 / N",
                    value: h,
                    allowed: "at least the cell of level 15 (fewer cells or a lower Re)",
                });
            }
            level += 1;
        }
        Ok(level)
    }

    /// `refine` with its surface level raised to `level` (never lowered) and
    /// its finest shell widened to `SHELL_DELTAS` δ.
    pub fn apply(&self, domain: &Domain, refine: &mut SurfaceRefine) -> Result<(), DlmfdError> {
        let level = self.level(domain, refine.max_level)?;
        refine.max_level = level;
        let width = SHELL_DELTAS * self.thickness() / domain.cell_size(level);
        refine.shell = refine.shell.max(width);
        Ok(())
    }
}
