//! What can go wrong when calibrating.

use math::Real;

#[derive(Debug, thiserror::Error)]
pub enum FilterError {
    #[error("filter width {width} (level {level}) is finer than the micro tree's coarsest leaves (level {coarsest}): the tree carries root_size / 2^k for k in 0..={coarsest}, i.e. widths {allowed}")]
    Width {
        width: Real,
        level: u8,
        coarsest: u8,
        allowed: String,
    },
    #[error(
        "meso cell {cell} holds no fluid (every sub-sample inside a particle): a wider filter"
    )]
    NoFluid { cell: usize },
    #[error("micro field of length {got}, expected {expected} (the owned leaves)")]
    Length { got: usize, expected: usize },
    #[error(transparent)]
    Projection(#[from] twel::ProjectionError),
}
