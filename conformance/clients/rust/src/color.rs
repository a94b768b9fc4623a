//! Colors: three channels, finite and >= 0 (a light may exceed 1).
use crate::error::{require_finite, InvalidArgument, Result};
use crate::real::Real;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    pub r: Real,
    pub g: Real,
    pub b: Real,
}

impl Color {
    /// The lab's default surface color.
    pub const GRAY: Color = Color {
        r: 0.5,
        g: 0.5,
        b: 0.5,
    };

    pub fn new(r: Real, g: Real, b: Real, name: &str) -> Result<Color> {
        for (i, value) in [r, g, b].into_iter().enumerate() {
            let channel = format!("{name}[{i}]");
            if require_finite(value, &channel)? < 0.0 {
                return Err(InvalidArgument::new(
                    channel,
                    format!("must be >= 0, got {value}"),
                ));
            }
        }
        Ok(Color { r, g, b })
    }
}
