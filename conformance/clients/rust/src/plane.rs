//! Infinite planes X.N + d = 0 (spec/04-plane.md).
use crate::color::Color;
use crate::error::{require_finite, Result};
use crate::object::{valid_t, SceneObject};
use crate::pow2::{exponent, ldexp};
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
        // spec/04, 'Range': n = P.N + d and m = D.N from frexp mantissas,
        // so that no product or sum leaves the range, at either precision.
        let (m, e_m) = scaled_dot(ray.direction(), self.normal, 0.0);
        if m == 0.0 {
            return None;
        }
        let (n, e_n) = scaled_dot(ray.origin(), self.normal, self.distance);
        let (h, g) = (exponent(n), exponent(m));
        let (n, m) = (ldexp(n, -h), ldexp(m, -g));
        valid_t(ldexp(-n / m, e_n + h - e_m - g))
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

/// (s, E) with u.v + extra = s 2^E: each product formed from frexp mantissas
/// (in [1/4, 1), no overflow or underflow), the terms scaled by 2^(e_i - E)
/// and summed left to right (spec/04, 'Range').
fn scaled_dot(u: Vec3, v: Vec3, extra: Real) -> (Real, i32) {
    let mantissa = |x: Real| (ldexp(x, -exponent(x)), exponent(x));
    let mut terms = [(0.0, 0); 4];
    for (i, (x, y)) in [(u.x, v.x), (u.y, v.y), (u.z, v.z)].into_iter().enumerate() {
        let ((mx, ex), (my, ey)) = (mantissa(x), mantissa(y));
        terms[i] = (mx * my, ex + ey);
    }
    terms[3] = mantissa(extra);
    // a zero term has no exponent worth scaling to
    let big = terms
        .iter()
        .filter(|t| t.0 != 0.0)
        .map(|t| t.1)
        .max()
        .unwrap_or(0);
    let total = terms
        .iter()
        .fold(0.0, |sum, &(m, e)| sum + ldexp(m, e - big));
    (total, big)
}
