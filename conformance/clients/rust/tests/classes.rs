//! The classes' contracts that the runner cannot see: which argument an
//! error names (the protocol answers only 'error'), ownership and the tie
//! rule through the trait object, the lab's (count, t1, t2) form.
use scenery::{Color, Plane, PointLight, Ray, Real, Scene, SceneObject, Sphere, Vec3, NO_HIT};

const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);

fn named(result: Result<impl std::fmt::Debug, scenery::InvalidArgument>) -> String {
    result.expect_err("the input must be refused").argument
}

#[test]
fn errors_name_the_argument() {
    assert_eq!(named(Sphere::new(Vec3::ZERO, 0.0)), "radius");
    assert_eq!(named(Sphere::new(Vec3::ZERO, -1.0)), "radius");
    assert_eq!(
        named(Sphere::new(Vec3::new(0.0, Real::NAN, 0.0), 1.0)),
        "center[1]"
    );
    assert_eq!(named(Plane::new(0.0, Vec3::ZERO)), "normal");
    assert_eq!(named(Plane::new(Real::INFINITY, X)), "distance");
    assert_eq!(named(Ray::new(Vec3::ZERO, Vec3::ZERO, false)), "direction");
    assert_eq!(
        named(Ray::new(Vec3::new(Real::NEG_INFINITY, 0.0, 0.0), X, true)),
        "origin[0]"
    );
    let ray = Ray::new(Vec3::ZERO, X, true).unwrap();
    assert_eq!(named(ray.point_at(NO_HIT)), "t");
    assert_eq!(named(ray.point_at(Real::NAN)), "t");
    let far = Ray::new(Vec3::new(Real::MAX, 0.0, 0.0), X, true).unwrap();
    assert_eq!(named(far.point_at(Real::MAX)), "t"); // overflows: no finite point
    let sphere = Sphere::new(Vec3::new(2.0, 0.0, 0.0), 1.0).unwrap();
    assert_eq!(named(sphere.normal_at(sphere.center())), "point");
    assert_eq!(named(Color::new(0.5, -0.25, 0.5, "color")), "color[1]");
    let gray = Color::new(0.5, 0.5, 0.5, "color").unwrap();
    assert_eq!(
        named(PointLight::new(Vec3::new(0.0, 0.0, Real::NAN), gray)),
        "position[2]"
    );
}

#[test]
fn the_labs_sphere_example_and_its_conventions() {
    let sphere = Sphere::new(Vec3::new(2.0, 0.0, 0.0), 1.0).unwrap();
    let ray = |p: Vec3| Ray::new(p, Vec3::new(3.0, 0.0, 0.0), true).unwrap();
    assert_eq!(sphere.intersections(&ray(Vec3::ZERO)), (2, 1.0, 3.0));
    assert_eq!(
        sphere.intersections(&ray(Vec3::new(2.0, 0.0, 0.0))),
        (1, 1.0, NO_HIT)
    ); // from inside
    assert_eq!(
        sphere.intersections(&ray(Vec3::new(4.0, 0.0, 0.0))),
        (0, NO_HIT, NO_HIT)
    ); // behind
    assert_eq!(
        sphere.intersections(&ray(Vec3::new(0.0, 1.0, 0.0))),
        (1, 2.0, NO_HIT)
    ); // tangent: once
    assert_eq!(
        sphere.normal_at(Vec3::new(1.0, 0.0, 0.0)).unwrap(),
        Vec3::new(-1.0, 0.0, 0.0)
    ); // outward
       // A root of -0.0 is +0.0 (decision 2): the origin on the surface.
    let (count, t1, _) = sphere.intersections(&ray(Vec3::new(1.0, 0.0, 0.0)));
    assert!(count == 2 && t1 == 0.0 && t1.is_sign_positive());
}

#[test]
fn planes_keep_their_normal_and_miss_when_parallel() {
    let floor = Plane::new(0.0, Vec3::new(0.0, 2.0, 0.0)).unwrap();
    assert_eq!(floor.normal(), Vec3::new(0.0, 2.0, 0.0)); // as given (decision 4)
    assert_eq!(
        floor.normal_at(Vec3::new(5.0, 7.0, 0.0)).unwrap(),
        Vec3::new(0.0, 1.0, 0.0)
    );
    let down = Ray::new(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, -1.0, 0.0), true).unwrap();
    assert_eq!(floor.intersection(&down), Some(2.0));
    let along = Ray::new(Vec3::ZERO, X, true).unwrap(); // in the plane (decision 8)
    assert_eq!(floor.intersection(&along), None);
}

#[test]
fn the_scene_owns_trait_objects_and_ties_go_to_the_first_added() {
    let mut scene = Scene::new();
    scene.add_object(Box::new(Plane::new(-5.0, X).unwrap())); // x = 5, behind the spheres
    scene.add_object(Box::new(
        Sphere::new(Vec3::new(3.0, 0.0, 0.0), 1.0).unwrap(),
    ));
    scene.add_object(Box::new(
        Sphere::new(Vec3::new(3.0, 0.0, 0.0), 1.0).unwrap(),
    )); // the same
    let ray = Ray::new(Vec3::ZERO, X, true).unwrap();
    let hit = scene.closest_hit(&ray).unwrap();
    assert_eq!((hit.index, hit.t), (1, 2.0));
    assert_eq!(
        scene.objects()[hit.index]
            .color_at(ray.point_at(hit.t).unwrap())
            .unwrap(),
        Color::GRAY
    );
    let away = Ray::new(Vec3::ZERO, Vec3::new(-1.0, 0.0, 0.0), true).unwrap();
    assert_eq!(scene.closest_hit(&away), None); // misses are not t = -1
}

/// The largest finite Real: 3.4e38 in binary32, 1.8e308 in binary64.
const BIG: Real = Real::MAX;

#[test]
fn a_sphere_between_the_ends_of_the_range_keeps_its_near_root() {
    // P - C overflows; the near root is representable, the far one is not
    // (decision 10): spec/05, 'The top of the range', at either precision.
    let c = BIG * 0.55;
    let sphere = Sphere::new(Vec3::new(c, 0.0, 0.0), c).unwrap();
    let ray = Ray::new(Vec3::new(-c, 0.0, 0.0), X, true).unwrap();
    assert_eq!(sphere.intersections(&ray), (1, c, NO_HIT));
    assert_eq!(
        sphere.normal_at(Vec3::new(-c, 0.0, 0.0)).unwrap(),
        Vec3::new(-1.0, 0.0, 0.0)
    );
}

#[test]
fn a_plane_keeps_p_dot_n_and_d_dot_n_in_range() {
    // P.N = c^2 overflows, the plane is that of N = (1, 0, 0): t = c.
    let c = (2.0 as Real).powi(Real::MAX_EXP / 2 + 2);
    assert!(!(c * c).is_finite());
    let ray = Ray::new(Vec3::new(c, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0), true).unwrap();
    let plane = Plane::new(0.0, Vec3::new(c, 0.0, 0.0)).unwrap();
    assert_eq!(plane.intersection(&ray), Some(c));
    // D.N = 1.25 tiny/2, in binary32 3.75 times the smallest subnormal (an
    // inexact subnormal; in binary64 a subnormal too), and P.N twice it: t = 2.
    let tiny = Real::MIN_POSITIVE * (0.75 as Real) * (2.0 as Real).powi(-20);
    let slow = Ray::new(
        Vec3::new(0.0, 0.0, -tiny),
        Vec3::new(0.0, 0.0, tiny / 2.0),
        false,
    )
    .unwrap();
    let plane = Plane::new(0.0, Vec3::new(0.0, 0.0, 1.25)).unwrap();
    assert_eq!(plane.intersection(&slow), Some(2.0));
}
