//! A precomputed signed distance field over a box of space, queried by trilinear
//! interpolation (as GPMP2's `SignedDistanceField`), exact beyond the box.

mod distance_field;
mod grid;

pub use distance_field::DistanceField;
pub use grid::Grid;
