//! What every object in a scene provides (spec/03-scene-objects.md).
use crate::color::Color;
use crate::error::Result;
use crate::ray::Ray;
use crate::real::Real;
use crate::vec3::Vec3;

/// The lab's "no intersection" t, used where the lab's (count, t1, t2) form
/// needs a number; every valid t is >= 0.
pub const NO_HIT: Real = -1.0;

pub trait SceneObject {
    /// The lowest t >= 0 where `ray` meets the surface.  An Option rather
    /// than NO_HIT, so that a scan cannot take -1 for the closest hit.
    fn intersection(&self, ray: &Ray) -> Option<Real>;

    /// The outward unit normal of the surface through `point`.
    fn normal_at(&self, point: Vec3) -> Result<Vec3>;

    /// The surface color.
    fn color(&self) -> Color;

    /// The color at `point`: the surface color everywhere, for now.
    fn color_at(&self, point: Vec3) -> Result<Color> {
        point.require_finite("point")?;
        Ok(self.color())
    }
}

/// A t >= 0 that names a point: t past the largest binary64 is no hit
/// (decision 10); + 0.0 turns -0.0 into +0.0 (decision 2).
pub(crate) fn valid_t(t: Real) -> Option<Real> {
    (0.0..Real::INFINITY).contains(&t).then_some(t + 0.0)
}
