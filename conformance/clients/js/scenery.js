// The lab's ray/scene classes in JavaScript, binary64 (every Number is one),
// with chapter 5's stable sphere (spec/05-sphere.md, 'A formulation that keeps
// its accuracy') and chapter 4's plane with its sums formed from frexp
// mantissas, line for line as the Rust client has them
// (conformance/clients/rust/src).  Bad input throws an InvalidArgument naming
// the argument (decision 9), never a NaN.
"use strict";

const { exponent, ldexp, copysign, productError } = require("./numbers.js");

/** The lab's "no intersection" t; every valid t is >= 0. */
const NO_HIT = -1;

class InvalidArgument extends Error {
  constructor(argument, reason) {
    super(`${argument} ${reason}`);
    this.argument = argument;
  }
}

/** `value` if finite, else an InvalidArgument naming it. */
function requireFinite(value, name) {
  if (!Number.isFinite(value)) throw new InvalidArgument(name, `must be finite, got ${value}`);
  return value;
}

/** (s, e) with s = fl(a + b) and a + b = s + e exactly (Knuth's TwoSum). */
function twoSum(a, b) {
  const s = a + b;
  const bVirtual = s - a;
  return [s, (a - (s - bVirtual)) + (b - bVirtual)];
}

class Vec3 {
  constructor(x, y, z) {
    this.x = x;
    this.y = y;
    this.z = z;
  }

  add(v) { return new Vec3(this.x + v.x, this.y + v.y, this.z + v.z); }
  sub(v) { return new Vec3(this.x - v.x, this.y - v.y, this.z - v.z); }
  times(s) { return new Vec3(this.x * s, this.y * s, this.z * s); }
  over(s) { return new Vec3(this.x / s, this.y / s, this.z / s); }

  /** Left to right, as spec/01's Vec3.dot: the roundings the tolerances assume. */
  dot(v) { return this.x * v.x + this.y * v.y + this.z * v.z; }

  equals(v) { return this.x === v.x && this.y === v.y && this.z === v.z; } // -0 === 0, as in the reference
  isZero() { return this.x === 0 && this.y === 0 && this.z === 0; }
  isFinite() { return Number.isFinite(this.x) && Number.isFinite(this.y) && Number.isFinite(this.z); }

  /** max |v_i|: the magnitude the power-of-two scalings are chosen from. */
  maxAbs() { return Math.max(Math.abs(this.x), Math.abs(this.y), Math.abs(this.z)); }

  /** v 2^k componentwise, exact unless a component leaves the normal range. */
  scaled(k) { return new Vec3(ldexp(this.x, k), ldexp(this.y, k), ldexp(this.z, k)); }

  /** [v', e] with v = v' 2^e exactly and max |v'_i| in [1/2, 1); v != 0. */
  splitExponent() {
    const e = exponent(this.maxAbs());
    return [this.scaled(-e), e];
  }

  /**
   * |v|, correctly rounded in all but the rarest cases, as the reference's
   * math.hypot is (spec/01): v.v summed in double-double (each square's
   * rounding error exact, numbers.productError), then one Newton step on the
   * square root.  Math.sqrt(v.dot(v)) would be up to 1.5 ulps off, and
   * Math.hypot is not specified to the ulp.  Call it on a scaled v.
   */
  length() {
    let hi = 0;
    let lo = 0;
    for (const x of [this.x, this.y, this.z]) {
      const square = x * x;
      const squareError = productError(x, x, square);
      const [sum, sumError] = twoSum(hi, square);
      hi = sum;
      lo += sumError + squareError;
    }
    [hi, lo] = twoSum(hi, lo);
    const h = Math.sqrt(hi);
    const hh = h * h;
    const residual = ((hi - hh) - productError(h, h, hh)) + lo; // v.v - h^2, nearly exact
    return h + residual / (2 * h);
  }

  /** v/|v|, scaled first so that no square overflows or underflows (spec/01's `normalized`). */
  normalized(name) {
    if (this.isZero()) throw new InvalidArgument(name, "must not be the zero vector");
    const [w] = this.splitExponent();
    return w.over(w.length());
  }

  requireFinite(name) {
    requireFinite(this.x, `${name}[0]`);
    requireFinite(this.y, `${name}[1]`);
    requireFinite(this.z, `${name}[2]`);
    return this;
  }
}

/** Three channels, finite and >= 0 (a light may exceed 1). */
class Color {
  constructor(r, g, b, name = "color") {
    [r, g, b].forEach((value, i) => {
      if (requireFinite(value, `${name}[${i}]`) < 0) {
        throw new InvalidArgument(`${name}[${i}]`, `must be >= 0, got ${value}`);
      }
    });
    Object.assign(this, { r, g, b });
  }
}

const GRAY = new Color(0.5, 0.5, 0.5); // the lab's default surface color

/** Rays P + D t, t >= 0 (spec/02-ray.md). */
class Ray {
  constructor(origin, direction, normalize) {
    this.origin = origin.requireFinite("origin");
    direction.requireFinite("direction");
    // checked even without normalization: a zero direction is no ray
    if (direction.isZero()) throw new InvalidArgument("direction", "must not be the zero vector");
    this.direction = normalize ? direction.normalized("direction") : direction;
  }

  /** P + D t; t finite and >= 0 (-0 included: -0 >= 0). */
  pointAt(t) {
    requireFinite(t, "t");
    if (t < 0) throw new InvalidArgument("t", `must be >= 0, got ${t}`);
    const point = this.origin.add(this.direction.times(t));
    if (!point.isFinite()) throw new InvalidArgument("t", `pointAt(${t}) overflows binary64`);
    return point;
  }
}

/** A t >= 0 that names a point, else null: past the largest binary64 is no hit
 * (decision 10); + 0 turns -0 into +0 (decision 2). */
function validT(t) {
  return t >= 0 && t < Infinity ? t + 0 : null;
}

/** What every object in a scene provides (spec/03-scene-objects.md). */
class SceneObject {
  constructor(color = GRAY) {
    this.color = color;
  }

  /** The color at `point`: the surface color everywhere, for now. */
  colorAt(point) {
    point.requireFinite("point");
    return this.color;
  }
}

/** [(P - C) 2^-p, p]: p = 0 unless P - C overflows; then P/2 - C/2, which fits (spec/05, 'The top of the range'). */
function difference(p, c) {
  const f = p.sub(c);
  return f.isFinite() ? [f, 0] : [p.times(0.5).sub(c.times(0.5)), 1];
}

/** Spheres |X - C| = r by chapter 5's stable formulation. */
class Sphere extends SceneObject {
  /** radius > 0 (decision 5): a point has no normal. */
  constructor(center, radius, color) {
    super(color);
    this.center = center.requireFinite("center");
    requireFinite(radius, "radius");
    if (radius <= 0) throw new InvalidArgument("radius", `must be > 0, got ${radius}`);
    this.radius = radius;
  }

  /** [count, t1, t2], the lab's form: t1 < t2 when two, t2 = NO_HIT when one, both when none. */
  intersections(ray) {
    // D = 2^e D', a = D'.D' in [1/4, 3)
    const [d, e] = ray.direction.splitExponent();
    // the sphere scaled about its center by 2^-s, and t with it: no square overflows or underflows
    let [f, p] = difference(ray.origin, this.center);
    const s = exponent(Math.max(f.maxAbs(), ldexp(this.radius, -p)));
    f = f.scaled(-s);
    const r = ldexp(this.radius, -p - s);
    const a = d.dot(d);
    const b = 2 * f.dot(d);
    const c = f.dot(f) - r * r;
    // b^2 - 4ac = 4a (r - |l|)(r + |l|), l the center's offset from the line (problem 1)
    const l = f.sub(d.times(b / (2 * a)));
    const lLength = Math.sqrt(l.dot(l));
    const discriminant = 4 * a * (r + lLength) * (r - lLength);
    if (discriminant < 0) return [0, NO_HIT, NO_HIT];
    let roots;
    if (discriminant === 0) {
      roots = [-b / (2 * a)];
    } else {
      // no -b + sqrt(.): q never cancels, and the small root comes from c by Vieta (problem 3)
      const q = -0.5 * (b + copysign(Math.sqrt(discriminant), b));
      const [t0, t1] = [q / a, c / q];
      roots = t0 <= t1 ? [t0, t1] : [t1, t0];
    }
    // t = 2^(s+p-e) tau, exact or Infinity (then no hit); two equal t are one point (decision 1)
    const valid = roots.map((tau) => validT(ldexp(tau, s + p - e))).filter((t) => t !== null);
    if (valid.length === 0) return [0, NO_HIT, NO_HIT];
    if (valid.length === 1 || valid[1] === valid[0]) return [1, valid[0], NO_HIT];
    return [2, valid[0], valid[1]];
  }

  /** The lowest t >= 0 where `ray` meets the sphere, or null. */
  intersection(ray) {
    const [count, t1] = this.intersections(ray);
    return count === 0 ? null : t1;
  }

  /** (X - C)/|X - C|, the outward normal (decision 3); the center has none. */
  normalAt(point) {
    point.requireFinite("point");
    if (point.equals(this.center)) {
      throw new InvalidArgument("point", "is the sphere's center, where no normal is defined");
    }
    return difference(point, this.center)[0].normalized("point - center");
  }
}

/**
 * [s, E] with u.v + extra = s 2^E: each product formed from frexp mantissas
 * (no overflow or underflow), the terms scaled by 2^(e_i - E) and summed left
 * to right (spec/04, 'Range').
 */
function scaledDot(u, v, extra) {
  const mantissa = (x) => [ldexp(x, -exponent(x)), exponent(x)];
  const terms = [[u.x, v.x], [u.y, v.y], [u.z, v.z]].map(([x, y]) => {
    const [[mx, ex], [my, ey]] = [mantissa(x), mantissa(y)];
    return [mx * my, ex + ey];
  });
  terms.push(mantissa(extra));
  const nonzero = terms.filter(([m]) => m !== 0); // a zero term has no exponent worth scaling to
  const big = nonzero.length ? Math.max(...nonzero.map(([, e]) => e)) : 0;
  return [terms.reduce((sum, [m, e]) => sum + ldexp(m, e - big), 0), big];
}

/** Infinite planes X.N + d = 0 (spec/04-plane.md). */
class Plane extends SceneObject {
  constructor(distance, normal, color) {
    super(color);
    this.distance = requireFinite(distance, "distance");
    this.normal = normal.requireFinite("normal"); // as given: rounding N/|N| would move the plane (decision 4)
    this.unitNormal = normal.normalized("normal");
  }

  /** t = -(P.N + d)/(D.N), or null; none when D.N = 0, the ray in the plane included (decision 8). */
  intersection(ray) {
    let [m, eM] = scaledDot(ray.direction, this.normal, 0);
    if (m === 0) return null;
    let [n, eN] = scaledDot(ray.origin, this.normal, this.distance);
    const [h, g] = [exponent(n), exponent(m)];
    [n, m] = [ldexp(n, -h), ldexp(m, -g)];
    return validT(ldexp(-n / m, eN + h - eM - g));
  }

  /** N/|N| at every point, on the plane or not (decision 7). */
  normalAt(point) {
    point.requireFinite("point");
    return this.unitNormal;
  }
}

/** Point lights: a position and a color (spec/06-point-light.md). */
class PointLight {
  constructor(position, color) {
    this.position = position.requireFinite("position");
    this.color = color;
  }
}

/** Objects and lights in insertion order (spec/07-scene.md). */
class Scene {
  constructor() {
    this.objects = [];
    this.lights = [];
  }

  addObject(object) {
    if (!(object instanceof SceneObject)) throw new InvalidArgument("object", "must be a SceneObject");
    this.objects.push(object);
  }

  addLight(light) {
    if (!(light instanceof PointLight)) throw new InvalidArgument("light", "must be a PointLight");
    this.lights.push(light);
  }

  /** {index, t} of the hit with the smallest t, or null; strict < keeps the first-added on ties (decision 6). */
  closestHit(ray) {
    let best = null;
    this.objects.forEach((object, index) => {
      const t = object.intersection(ray);
      if (t !== null && (best === null || t < best.t)) best = { index, t };
    });
    return best;
  }
}

module.exports = { NO_HIT, InvalidArgument, Vec3, Color, Ray, SceneObject, Sphere, Plane, PointLight, Scene };
