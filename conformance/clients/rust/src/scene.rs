//! Scenes: objects and lights, owned, in insertion order (spec/07-scene.md).
use crate::light::PointLight;
use crate::object::SceneObject;
use crate::ray::Ray;
use crate::real::Real;

/// Where a ray first meets a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub index: usize, // the object's position in insertion order
    pub t: Real,
}

/// The scene owns its objects (a Box cannot be null, so the lab's
/// null-pointer assert has nothing left to check).
#[derive(Default)]
pub struct Scene {
    objects: Vec<Box<dyn SceneObject>>,
    lights: Vec<PointLight>,
}

impl Scene {
    pub fn new() -> Scene {
        Scene::default()
    }

    pub fn add_object(&mut self, object: Box<dyn SceneObject>) {
        self.objects.push(object);
    }

    pub fn add_light(&mut self, light: PointLight) {
        self.lights.push(light);
    }

    pub fn objects(&self) -> &[Box<dyn SceneObject>] {
        &self.objects
    }

    pub fn lights(&self) -> &[PointLight] {
        &self.lights
    }

    /// The hit with the smallest t, or None.  Strict < keeps the first-added
    /// object on ties (decision 6).
    pub fn closest_hit(&self, ray: &Ray) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (index, object) in self.objects.iter().enumerate() {
            if let Some(t) = object.intersection(ray) {
                if best.is_none_or(|hit| t < hit.t) {
                    best = Some(Hit { index, t });
                }
            }
        }
        best
    }
}
