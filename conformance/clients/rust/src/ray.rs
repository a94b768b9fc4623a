//! Rays P + D t, t >= 0 (spec/02-ray.md).
use crate::error::{require_finite, InvalidArgument, Result};
use crate::real::{Real, PRECISION};
use crate::vec3::Vec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    origin: Vec3,
    direction: Vec3,
}

impl Ray {
    /// A ray from `origin` along `direction`; `normalize` makes |direction| = 1.
    pub fn new(origin: Vec3, direction: Vec3, normalize: bool) -> Result<Ray> {
        let origin = origin.require_finite("origin")?;
        let direction = direction.require_finite("direction")?;
        // Checked even without normalization: a zero direction is no ray.
        if direction.is_zero() {
            return Err(InvalidArgument::new(
                "direction",
                "must not be the zero vector",
            ));
        }
        let direction = if normalize {
            direction.normalized("direction")?
        } else {
            direction
        };
        Ok(Ray { origin, direction })
    }

    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// P + D t; t must be finite and >= 0 (NO_HIT is not a place on the ray).
    pub fn point_at(&self, t: Real) -> Result<Vec3> {
        let t = require_finite(t, "t")?;
        if t < 0.0 {
            return Err(InvalidArgument::new("t", format!("must be >= 0, got {t}")));
        }
        let (p, d) = (self.origin, self.direction);
        let x = Vec3::new(p.x + d.x * t, p.y + d.y * t, p.z + d.z * t);
        if !x.is_finite() {
            return Err(InvalidArgument::new(
                "t",
                format!("point_at({t}) overflows {PRECISION}"),
            ));
        }
        Ok(x)
    }
}
