//! What can go wrong when building a shape.

#[derive(Debug, thiserror::Error)]
pub enum ShapeError {
    #[error("shape '{name}': {what} must be positive and finite, got {value}")]
    NonPositive {
        name: String,
        what: &'static str,
        value: f64,
    },
    #[error("shape '{name}': the {points} points given span no volume (need at least 4 points not in one plane)")]
    Degenerate { name: String, points: usize },
    #[error("shape '{name}': a composite needs at least one part")]
    NoParts { name: String },
}

/// What can go wrong when packing spheres at random (`packing`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PackingError {
    #[error("random packing: {key} = {value}: {allowed}")]
    Param {
        key: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("random packing: {n} spheres of diameter {diameter} (gap {gap}) at solid fraction {fraction:.4} not reached in {sweeps} sweeps (the closest pair stayed at {reached:.6}); a looser packing or a smaller gap")]
    Jammed {
        n: usize,
        diameter: f64,
        gap: f64,
        fraction: f64,
        sweeps: usize,
        reached: f64,
    },
}
