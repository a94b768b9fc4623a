//! Colors: three channels, finite and >= 0 (a light may exceed 1).
use crate::error::{require_finite, InvalidArgument, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
}

impl Color {
    /// The lab's default surface color.
    pub const GRAY: Color = Color {
        r: 0.5,
        g: 0.5,
        b: 0.5,
    };

    pub fn new(r: f64, g: f64, b: f64, name: &str) -> Result<Color> {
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
