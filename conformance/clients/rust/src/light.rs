//! Point lights: a position and a color (spec/06-point-light.md).
use crate::color::Color;
use crate::error::Result;
use crate::vec3::Vec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLight {
    position: Vec3,
    color: Color,
}

impl PointLight {
    pub fn new(position: Vec3, color: Color) -> Result<PointLight> {
        Ok(PointLight {
            position: position.require_finite("position")?,
            color,
        })
    }

    pub fn position(&self) -> Vec3 {
        self.position
    }

    pub fn color(&self) -> Color {
        self.color
    }
}
