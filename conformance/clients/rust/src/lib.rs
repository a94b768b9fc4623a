//! The lab's ray/scene classes in Rust, in binary64 (or binary32 with the
//! `binary32` feature), with chapter 5's stable sphere formulation
//! (spec/05-sphere.md).  Bad input is an `Err` naming the
//! argument (decision 9), never a panic or a NaN.
pub mod color;
pub mod error;
pub mod hexfloat;
pub mod light;
pub mod object;
pub mod plane;
pub mod pow2;
pub mod ray;
pub mod real;
pub mod scene;
pub mod sphere;
pub mod vec3;

pub use color::Color;
pub use error::InvalidArgument;
pub use light::PointLight;
pub use object::{SceneObject, NO_HIT};
pub use plane::Plane;
pub use ray::Ray;
pub use real::{Real, PRECISION};
pub use scene::{Hit, Scene};
pub use sphere::Sphere;
pub use vec3::Vec3;
