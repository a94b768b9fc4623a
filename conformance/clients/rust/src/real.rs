//! The format the crate computes in: binary64, or binary32 (the lab's
//! `float`) with `--features binary32`.  One alias rather than generics, so
//! that the formulas read as the spec writes them, literals and all.
#[cfg(not(feature = "binary32"))]
pub type Real = f64;
#[cfg(feature = "binary32")]
pub type Real = f32;

/// The runner's name for it (`--precision`).
pub const PRECISION: &str = if cfg!(feature = "binary32") {
    "binary32"
} else {
    "binary64"
};
