//! Triples of binary64 with the arithmetic the intersection equations need.
use crate::error::{require_finite, InvalidArgument, Result};
use crate::pow2::{exponent, ldexp};
use crate::real::Real;
use std::ops::{Add, Div, Mul, Sub};

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vec3 {
    pub x: Real,
    pub y: Real,
    pub z: Real,
}

impl Vec3 {
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    pub const fn new(x: Real, y: Real, z: Real) -> Self {
        Vec3 { x, y, z }
    }

    /// Left to right, as spec/01's Vec3.dot: the roundings the tolerances assume.
    pub fn dot(self, v: Vec3) -> Real {
        self.x * v.x + self.y * v.y + self.z * v.z
    }

    pub fn is_zero(self) -> bool {
        self == Vec3::ZERO // -0.0 == 0.0, as in the reference
    }

    /// max |v_i|: the magnitude the power-of-two scalings are chosen from.
    pub fn max_abs(self) -> Real {
        self.x.abs().max(self.y.abs()).max(self.z.abs())
    }

    /// v * 2^k componentwise, exact unless a component leaves the normal range.
    pub fn scaled(self, k: i32) -> Vec3 {
        Vec3::new(ldexp(self.x, k), ldexp(self.y, k), ldexp(self.z, k))
    }

    /// (v', e) with v = v' * 2^e exactly and max |v'_i| in [1/2, 1); v != 0.
    pub fn split_exponent(self) -> (Vec3, i32) {
        let e = exponent(self.max_abs());
        (self.scaled(-e), e)
    }

    /// |v|, correctly rounded in all but the rarest cases, as the reference's
    /// `math.hypot` is (spec/01): sqrt(v.v) would add up to 1.5 ulps, and
    /// the answers would then differ from the reference's in a few ulps
    /// instead of not at all.  v.v is summed in double-double (exact products
    /// by fused multiply-add), and one Newton step corrects the square root.
    /// The squares must not overflow or underflow: call it on a scaled v.
    pub fn length(self) -> Real {
        let (mut hi, mut lo) = (0.0, 0.0);
        for x in [self.x, self.y, self.z] {
            let square = x * x;
            let square_error = x.mul_add(x, -square); // exact: x*x = square + square_error
            let (sum, sum_error) = two_sum(hi, square);
            hi = sum;
            lo += sum_error + square_error;
        }
        let (hi, lo) = two_sum(hi, lo);
        let h = hi.sqrt();
        let h2_error = h.mul_add(h, -(h * h)); // exact: h*h = (h*h) + h2_error
        let residual = ((hi - h * h) - h2_error) + lo; // v.v - h^2, nearly exact
        h + residual / (2.0 * h)
    }

    /// v/|v| without overflow or underflow of the squares: scaled first, so
    /// that w.w lies in [1/4, 3) (spec/01's `normalized`).
    pub fn normalized(self, name: &str) -> Result<Vec3> {
        if self.is_zero() {
            return Err(InvalidArgument::new(name, "must not be the zero vector"));
        }
        let (w, _) = self.split_exponent();
        Ok(w / w.length())
    }

    /// `self` if every component is finite, or an error naming the first that is not.
    pub fn require_finite(self, name: &str) -> Result<Vec3> {
        require_finite(self.x, &format!("{name}[0]"))?;
        require_finite(self.y, &format!("{name}[1]"))?;
        require_finite(self.z, &format!("{name}[2]"))?;
        Ok(self)
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

/// (s, e) with s = fl(a + b) and a + b = s + e exactly (Knuth's TwoSum).
fn two_sum(a: Real, b: Real) -> (Real, Real) {
    let s = a + b;
    let b_virtual = s - a;
    (s, (a - (s - b_virtual)) + (b - b_virtual))
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, v: Vec3) -> Vec3 {
        Vec3::new(self.x + v.x, self.y + v.y, self.z + v.z)
    }
}

impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, v: Vec3) -> Vec3 {
        Vec3::new(self.x - v.x, self.y - v.y, self.z - v.z)
    }
}

impl Mul<Real> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: Real) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}

impl Div<Real> for Vec3 {
    type Output = Vec3;
    fn div(self, s: Real) -> Vec3 {
        Vec3::new(self.x / s, self.y / s, self.z / s)
    }
}

#[cfg(all(test, not(feature = "binary32")))]
mod tests {
    use super::Vec3;

    #[test]
    fn length_is_correctly_rounded_where_sqrt_of_the_dot_product_is_not() {
        assert_eq!(Vec3::new(0.6, 0.8, 0.0).length(), 1.0);
        assert_eq!(Vec3::new(0.5, 0.5, 0.5).length(), 0.8660254037844386);
        // sqrt(v.v) rounds v.v first and lands one ulp above |v|
        // (1.04059817619188969... by exact arithmetic).
        let v = Vec3::new(0.5671821220562006, 0.6948674738744653, 0.5275492379532281);
        assert_eq!(v.dot(v).sqrt(), 1.0405981761918899);
        assert_eq!(v.length(), 1.0405981761918897);
    }
}
