//! Spheres |X - C| = r, by chapter 5's stable formulation (spec/05-sphere.md,
//! 'A formulation that keeps its accuracy').
use crate::color::Color;
use crate::error::{require_finite, InvalidArgument, Result};
use crate::object::{valid_t, SceneObject, NO_HIT};
use crate::pow2::{exponent, ldexp};
use crate::ray::Ray;
use crate::real::Real;
use crate::vec3::Vec3;

#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    center: Vec3,
    radius: Real,
    color: Color,
}

impl Sphere {
    /// radius must be > 0 (decision 5): a point has no normal.
    pub fn new(center: Vec3, radius: Real) -> Result<Sphere> {
        let center = center.require_finite("center")?;
        let radius = require_finite(radius, "radius")?;
        if radius <= 0.0 {
            return Err(InvalidArgument::new(
                "radius",
                format!("must be > 0, got {radius}"),
            ));
        }
        Ok(Sphere {
            center,
            radius,
            color: Color::GRAY,
        })
    }

    pub fn with_color(self, color: Color) -> Sphere {
        Sphere { color, ..self }
    }

    pub fn center(&self) -> Vec3 {
        self.center
    }

    pub fn radius(&self) -> Real {
        self.radius
    }

    /// (count, t1, t2) with the lab's conventions: t1 < t2 when two,
    /// t2 = NO_HIT when one, both NO_HIT when none.
    pub fn intersections(&self, ray: &Ray) -> (usize, Real, Real) {
        // Scale the direction by a power of two: D = 2^e D', a = D'.D' in [1/4, 3).
        let (d, e) = ray.direction().split_exponent();
        // Scale the sphere about its center by 2^-s, and t with it: no square
        // below can overflow or underflow, whatever the scene's size.
        let (f, p) = difference(ray.origin(), self.center);
        let s = exponent(f.max_abs().max(ldexp(self.radius, -p)));
        let (f, r) = (f.scaled(-s), ldexp(self.radius, -p - s));
        // The quadratic's coefficients about the center.
        let a = d.dot(d);
        let b = 2.0 * f.dot(d);
        let c = f.dot(f) - r * r;
        // b^2 - 4ac = 4a (r - |l|)(r + |l|), l the center's offset from the
        // line: no cancellation of large terms (problem 1).
        let l = f - d * (b / (2.0 * a));
        let l_len = l.dot(l).sqrt();
        let discrim = 4.0 * a * (r + l_len) * (r - l_len);
        if discrim < 0.0 {
            return (0, NO_HIT, NO_HIT);
        }
        // The roots without -b + sqrt(.): q never cancels, and the small root
        // comes from c by Vieta (problem 3).
        let (mut roots, n) = if discrim == 0.0 {
            ([-b / (2.0 * a), 0.0], 1)
        } else {
            let q = -0.5 * (b + discrim.sqrt().copysign(b));
            let (t0, t1) = (q / a, c / q);
            (if t0 <= t1 { [t0, t1] } else { [t1, t0] }, 2)
        };
        for t in &mut roots[..n] {
            *t = ldexp(*t, s + p - e); // t = 2^(s+p-e) tau, exact or inf (then no hit)
        }
        lab_convention(&roots[..n])
    }
}

/// ((P - C) 2^-p, p): p = 0 unless a component of P - C overflows; then
/// P/2 - C/2, which fits (spec/05, 'The top of the range'), and p = 1.
fn difference(p: Vec3, c: Vec3) -> (Vec3, i32) {
    let f = p - c;
    if f.is_finite() {
        (f, 0)
    } else {
        (p * 0.5 - c * 0.5, 1)
    }
}

/// (count, t1, t2) from the real roots in increasing order: only valid t
/// count, and two that round to the same t are one point (decision 1).
fn lab_convention(roots: &[Real]) -> (usize, Real, Real) {
    let mut valid = roots.iter().filter_map(|&t| valid_t(t));
    let t1 = valid.next();
    match (t1, valid.next().filter(|&t2| Some(t2) != t1)) {
        (None, _) => (0, NO_HIT, NO_HIT),
        (Some(t1), None) => (1, t1, NO_HIT),
        (Some(t1), Some(t2)) => (2, t1, t2),
    }
}

impl SceneObject for Sphere {
    fn intersection(&self, ray: &Ray) -> Option<Real> {
        match self.intersections(ray) {
            (0, _, _) => None,
            (_, t1, _) => Some(t1),
        }
    }

    /// (X - C)/|X - C|, the outward normal (decision 3); the center has none.
    fn normal_at(&self, point: Vec3) -> Result<Vec3> {
        let x = point.require_finite("point")?;
        if x == self.center {
            return Err(InvalidArgument::new(
                "point",
                "is the sphere's center, where no normal is defined",
            ));
        }
        difference(x, self.center).0.normalized("point - center")
    }

    fn color(&self) -> Color {
        self.color
    }
}
