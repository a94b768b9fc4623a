//! The runner's answer protocol (spec/09-conformance.md, 'The answer
//! protocol', version 2) in front of the scenery crate, at binary64 (binary32
//! with `--features binary32`).
//!
//! Reads case lines on stdin, writes one answer per case on stdout.  Numbers
//! are read exactly (hexfloat) and written with `{:e}` of their binary64
//! value, the shortest decimal that strtod reads back to the same number.  An input the classes refuse is
//! answered `ID error`; a line the driver cannot read goes to stderr,
//! unanswered, so that the runner reports it.
use scenery::hexfloat::parse_number;
use scenery::{Plane, Ray, Real, Scene, SceneObject, Sphere, Vec3, NO_HIT};
use std::io::{self, BufRead, BufWriter, Write};

/// Why a line could not be read (as opposed to inputs the classes refuse).
struct Unreadable(String);

/// What a case line's remaining fields can be asked for.
struct Fields<'a> {
    words: std::str::SplitWhitespace<'a>,
}

impl<'a> Fields<'a> {
    fn word(&mut self) -> Result<&'a str, Unreadable> {
        self.words
            .next()
            .ok_or_else(|| Unreadable("line ends early".into()))
    }

    fn number(&mut self) -> Result<Real, Unreadable> {
        let w = self.word()?;
        parse_number::<Real>(w).ok_or_else(|| Unreadable(format!("'{w}' is not a number")))
    }

    fn vector(&mut self) -> Result<Vec3, Unreadable> {
        Ok(Vec3::new(self.number()?, self.number()?, self.number()?))
    }

    fn finish(&mut self) -> Result<(), Unreadable> {
        match self.words.next() {
            None => Ok(()),
            Some(_) => Err(Unreadable("extra fields at the end".into())),
        }
    }
}

/// A case line's inputs, read but not yet checked by the classes.
enum Case {
    Sphere(RayInput, Vec3, Real),
    Plane(RayInput, Vec3, Real),
    PointAt(RayInput, Real),
    NormalAt(Object, Vec3),
    Scene(RayInput, Vec<Object>),
}

/// P, D and NORMALIZE.
type RayInput = (Vec3, Vec3, bool);

enum Object {
    Sphere(Vec3, Real),
    Plane(Vec3, Real),
}

fn read_ray(fields: &mut Fields) -> Result<RayInput, Unreadable> {
    let normalize = match fields.word()? {
        "1" => true,
        "0" => false,
        _ => return Err(Unreadable("NORMALIZE must be 0 or 1".into())),
    };
    Ok((fields.vector()?, fields.vector()?, normalize))
}

/// The whole line is read first, so that a refused input cannot hide an
/// unreadable one.
fn read_case(operation: &str, fields: &mut Fields) -> Result<Case, Unreadable> {
    let case = match operation {
        "sphere" => Case::Sphere(read_ray(fields)?, fields.vector()?, fields.number()?),
        "plane" => Case::Plane(read_ray(fields)?, fields.vector()?, fields.number()?),
        "point_at" => Case::PointAt(read_ray(fields)?, fields.number()?),
        "normal_at" => {
            let kind = fields.word()?;
            let (v, s) = (fields.vector()?, fields.number()?);
            let object = match kind {
                "sphere" => Object::Sphere(v, s),
                "plane" => Object::Plane(v, s),
                _ => return Err(Unreadable(format!("unknown object '{kind}'"))),
            };
            Case::NormalAt(object, fields.vector()?)
        }
        "scene" => {
            let ray = read_ray(fields)?;
            let n = fields.word()?;
            let n: usize = n
                .parse()
                .map_err(|_| Unreadable(format!("N must be a count, got '{n}'")))?;
            let mut objects = Vec::with_capacity(n);
            for _ in 0..n {
                let kind = fields.word()?;
                let (v, s) = (fields.vector()?, fields.number()?);
                objects.push(match kind {
                    "sphere" => Object::Sphere(v, s),
                    "plane" => Object::Plane(v, s),
                    _ => return Err(Unreadable(format!("unknown object '{kind}'"))),
                });
            }
            Case::Scene(ray, objects)
        }
        _ => return Err(Unreadable(format!("unknown operation '{operation}'"))),
    };
    fields.finish()?;
    Ok(case)
}

/// x as the runner reads it back exactly: the runner parses with strtod, in
/// binary64, so a binary32 x is written as its (exact) binary64 value.  An
/// f32's own shortest form reads back exactly only in binary32, and would be
/// graded up to half an ulp away from the answer computed.
#[allow(clippy::useless_conversion)] // a no-op in the binary64 build
fn show(x: Real) -> String {
    format!("{:e}", f64::from(x))
}

fn show_vec(v: Vec3) -> String {
    format!("{} {} {}", show(v.x), show(v.y), show(v.z))
}

/// The answer's fields after the id, or the error of the input refused.
fn solve(case: Case) -> scenery::error::Result<String> {
    let ray = |(p, d, normalize): RayInput| Ray::new(p, d, normalize);
    Ok(match case {
        Case::Sphere(r, center, radius) => {
            let (count, t1, t2) = Sphere::new(center, radius)?.intersections(&ray(r)?);
            format!("{count} {} {}", show(t1), show(t2))
        }
        Case::Plane(r, normal, distance) => show(
            Plane::new(distance, normal)?
                .intersection(&ray(r)?)
                .unwrap_or(NO_HIT),
        ),
        Case::PointAt(r, t) => show_vec(ray(r)?.point_at(t)?),
        Case::NormalAt(object, point) => show_vec(match object {
            Object::Sphere(center, radius) => Sphere::new(center, radius)?.normal_at(point)?,
            Object::Plane(normal, distance) => Plane::new(distance, normal)?.normal_at(point)?,
        }),
        Case::Scene(r, objects) => {
            let ray = ray(r)?;
            let mut scene = Scene::new();
            for object in objects {
                scene.add_object(match object {
                    Object::Sphere(center, radius) => Box::new(Sphere::new(center, radius)?),
                    Object::Plane(normal, distance) => Box::new(Plane::new(distance, normal)?),
                });
            }
            let Some(hit) = scene.closest_hit(&ray) else {
                return Ok("-1 -1".into());
            };
            // The normal at the hit, left out where the point (a t too far)
            // or the normal (a sphere's center) is undefined.
            let normal = ray
                .point_at(hit.t)
                .and_then(|x| scene.objects()[hit.index].normal_at(x));
            match normal {
                Ok(n) => format!("{} {} {}", hit.index, show(hit.t), show_vec(n)),
                Err(_) => format!("{} {}", hit.index, show(hit.t)),
            }
        }
    })
}

/// The answer line for a case line, None for a comment or a blank line, or
/// the id and why the line could not be read.
fn answer(line: &str) -> Result<Option<String>, (String, Unreadable)> {
    let mut fields = Fields {
        words: line.split_whitespace(),
    };
    let Some(operation) = fields.words.next() else {
        return Ok(None);
    };
    if operation.starts_with('#') {
        return Ok(None);
    }
    let id = fields.word().map_err(|e| (String::new(), e))?;
    let case = read_case(operation, &mut fields).map_err(|e| (id.to_string(), e))?;
    // A refused input is answered with 'error' alone: no reason, no number.
    Ok(Some(format!(
        "{id} {}",
        solve(case).unwrap_or_else(|_| "error".into())
    )))
}

fn main() -> io::Result<()> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    for (number, line) in io::stdin().lock().lines().enumerate() {
        match answer(&line?) {
            Ok(Some(text)) => writeln!(out, "{text}")?,
            Ok(None) => {}
            Err((id, Unreadable(why))) => eprintln!("line {} ({id}): {why}", number + 1),
        }
    }
    out.flush()
}
