//! Infinite planes X.N + d = 0 (spec/04-plane.md).
use crate::color::Color;
use crate::error::{require_finite, Result};
use crate::object::{valid_t, SceneObject};
use crate::pow2::ldexp;
use crate::ray::Ray;
use crate::real::Real;
use crate::vec3::Vec3;

#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    distance: Real,
    normal: Vec3, // as given, not normalized: rounding N/|N| would move the plane (decision 4)
    unit_normal: Vec3,
    color: Color,
}

impl Plane {
    pub fn new(distance: Real, normal: Vec3) -> Result<Plane> {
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

    pub fn distance(&self) -> Real {
        self.distance
    }

    pub fn normal(&self) -> Vec3 {
        self.normal
    }
}

impl SceneObject for Plane {
    /// t = -(P.N + d) / (D.N); none when D.N = 0, the ray in the plane
    /// included (decision 8).
    fn intersection(&self, ray: &Ray) -> Option<Real> {
        // binary64 uses D as given: chapter 4 shows it needs no guard for
        // binary32 inputs, and scaling could flush a component of D that is
        // all of D.N.  Computed in binary32 there is no such margin: an
        // unnormalized |D| of 1e-40 puts D.N among the subnormals, with few
        // digits left, and |D| near 1e38 can overflow it.  So there, as in
        // the C++ stable build, D = 2^e D' and t = 2^-e t'.
        let (d, e) = if cfg!(feature = "binary32") {
            ray.direction().split_exponent()
        } else {
            (ray.direction(), 0)
        };
        let m = d.dot(self.normal);
        if m == 0.0 {
            return None;
        }
        valid_t(ldexp(
            -(ray.origin().dot(self.normal) + self.distance) / m,
            -e,
        ))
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
