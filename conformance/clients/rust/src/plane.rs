//! Infinite planes X.N + d = 0 (spec/04-plane.md).
use crate::color::Color;
use crate::error::{require_finite, Result};
use crate::object::{valid_t, SceneObject};
use crate::ray::Ray;
use crate::vec3::Vec3;

#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    distance: f64,
    normal: Vec3, // as given, not normalized: rounding N/|N| would move the plane (decision 4)
    unit_normal: Vec3,
    color: Color,
}

impl Plane {
    pub fn new(distance: f64, normal: Vec3) -> Result<Plane> {
        let distance = require_finite(distance, "distance")?;
        let normal = normal.require_finite("normal")?;
        let unit_normal = normal.normalized("normal")?;
        Ok(Plane {
            distance,
            normal,
            unit_normal,
            color: Color::GRAY,
        })
    }

    pub fn with_color(self, color: Color) -> Plane {
        Plane { color, ..self }
    }

    pub fn distance(&self) -> f64 {
        self.distance
    }

    pub fn normal(&self) -> Vec3 {
        self.normal
    }
}

impl SceneObject for Plane {
    /// t = -(P.N + d) / (D.N); none when D.N = 0, the ray in the plane
    /// included (decision 8).  D is not scaled: chapter 4 shows binary64
    /// needs no guard here, and scaling could flush a component of D that
    /// is all of D.N.
    fn intersection(&self, ray: &Ray) -> Option<f64> {
        let m = ray.direction().dot(self.normal);
        if m == 0.0 {
            return None;
        }
        valid_t(-(ray.origin().dot(self.normal) + self.distance) / m)
    }

    /// N/|N| at every point, on the plane or not (decision 7).
    fn normal_at(&self, point: Vec3) -> Result<Vec3> {
        point.require_finite("point")?;
        Ok(self.unit_normal)
    }

    fn color(&self) -> Color {
        self.color
    }
}
