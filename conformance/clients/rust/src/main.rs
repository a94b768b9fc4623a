//! The runner's answer protocol (spec/09-conformance.md, 'The answer
//! protocol', version 1) in front of the scenery crate, at binary64 (binary32
//! with `--features binary32`).
//!
//! Reads case lines on stdin, writes one answer per case on stdout.  Numbers
//! are read exactly (hexfloat) and written with `{:e}` of their binary64
//! value, the shortest decimal that strtod reads back to the same number.  An input the classes refuse is
//! answered `ID error`; a line the driver cannot read goes to stderr,
//! unanswered, so that the runner reports it.
use scenery::hexfloat::parse_number;
use scenery::{Plane, Ray, Real, Scene, SceneObject, Sphere, Vec3};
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

/// A case's answer: its fields, or None when the classes refused an input.
type Answer = Option<String>;

fn read_ray(fields: &mut Fields) -> Result<(Vec3, Vec3, bool), Unreadable> {
    let normalize = match fields.word()? {
        "1" => true,
        "0" => false,
        _ => return Err(Unreadable("NORMALIZE must be 0 or 1".into())),
    };
    Ok((fields.vector()?, fields.vector()?, normalize))
}

fn ray((p, d, normalize): (Vec3, Vec3, bool)) -> Option<Ray> {
    Ray::new(p, d, normalize).ok()
}

/// x as the runner reads it back exactly: the runner parses with strtod, in
/// binary64, so a binary32 x is written as its (exact) binary64 value.  An
/// f32's own shortest form reads back exactly only in binary32, and would be
/// graded up to half an ulp away from the answer computed.
#[allow(clippy::useless_conversion)] // a no-op in the binary64 build
fn show(x: Real) -> String {
    format!("{:e}", f64::from(x))
}

fn vec(v: Vec3) -> String {
    format!("{} {} {}", show(v.x), show(v.y), show(v.z))
}

fn sphere_case(fields: &mut Fields) -> Result<Answer, Unreadable> {
    let r = read_ray(fields)?;
    let (center, radius) = (fields.vector()?, fields.number()?);
    fields.finish()?;
    Ok((|| {
        let (count, t1, t2) = Sphere::new(center, radius).ok()?.intersections(&ray(r)?);
        Some(format!("{count} {} {}", show(t1), show(t2)))
    })())
}

fn plane_case(fields: &mut Fields) -> Result<Answer, Unreadable> {
    let r = read_ray(fields)?;
    let (normal, distance) = (fields.vector()?, fields.number()?);
    fields.finish()?;
    Ok((|| {
        let t = Plane::new(distance, normal).ok()?.intersection(&ray(r)?);
        Some(show(t.unwrap_or(scenery::NO_HIT)))
    })())
}

fn point_at_case(fields: &mut Fields) -> Result<Answer, Unreadable> {
    let r = read_ray(fields)?;
    let t = fields.number()?;
    fields.finish()?;
    Ok((|| Some(vec(ray(r)?.point_at(t).ok()?)))())
}

fn scene_case(fields: &mut Fields) -> Result<Answer, Unreadable> {
    let r = read_ray(fields)?;
    let n = fields.word()?;
    let n: usize = n
        .parse()
        .map_err(|_| Unreadable(format!("N must be a count, got '{n}'")))?;
    // Read every object before building any: a refused object must not hide
    // an unreadable line.
    let mut objects = Vec::with_capacity(n);
    for _ in 0..n {
        let kind = fields.word()?;
        let (v, s) = (fields.vector()?, fields.number()?);
        objects.push(match kind {
            "sphere" => Sphere::new(v, s).map(|o| Box::new(o) as Box<dyn SceneObject>),
            "plane" => Plane::new(s, v).map(|o| Box::new(o) as Box<dyn SceneObject>),
            _ => return Err(Unreadable(format!("unknown object '{kind}'"))),
        });
    }
    fields.finish()?;
    Ok((|| {
        let ray = ray(r)?;
        let mut scene = Scene::new();
        for object in objects {
            scene.add_object(object.ok()?);
        }
        let Some(hit) = scene.closest_hit(&ray) else {
            return Some("-1 -1".to_string());
        };
        // The normal at the hit, left out where the point (a t too far) or
        // the normal (a sphere's center) is undefined.
        let normal = ray
            .point_at(hit.t)
            .and_then(|x| scene.objects()[hit.index].normal_at(x));
        Some(match normal {
            Ok(n) => format!("{} {} {}", hit.index, show(hit.t), vec(n)),
            Err(_) => format!("{} {}", hit.index, show(hit.t)),
        })
    })())
}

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
    let answer = match operation {
        "sphere" => sphere_case(&mut fields),
        "plane" => plane_case(&mut fields),
        "point_at" => point_at_case(&mut fields),
        "scene" => scene_case(&mut fields),
        _ => Err(Unreadable(format!("unknown operation '{operation}'"))),
    }
    .map_err(|e| (id.to_string(), e))?;
    Ok(Some(format!(
        "{id} {}",
        answer.as_deref().unwrap_or("error")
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
