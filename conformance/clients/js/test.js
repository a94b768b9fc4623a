// The JavaScript client's own tests (node --test conformance/clients/js/test.js;
// tests/test_runner_js.py runs them): what numbers.js supplies that JavaScript
// lacks, and the classes' contracts.  node's standard library only.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const { exponent, ldexp, copysign, productError, parseNumber } = require("./numbers.js");
const { InvalidArgument, Vec3, Ray, Sphere, Plane, Scene } = require("./scenery.js");

const SMALLEST = 5e-324; // 2^-1074

test("exponent is frexp's", () => {
  assert.equal(exponent(1), 1);
  assert.equal(exponent(0.5), 0);
  assert.equal(exponent(-0.75), 0);
  assert.equal(exponent(Number.MAX_VALUE), 1024);
  assert.equal(exponent(2.2250738585072014e-308), -1021); // the smallest normal
  assert.equal(exponent(SMALLEST), -1073);
  assert.equal(exponent(2 ** -1023), -1022); // the largest subnormal binade
  assert.equal(exponent(0), 0);
});

test("ldexp is exact in range and rounds once below it", () => {
  assert.equal(ldexp(1, 1023), 8.98846567431158e307);
  assert.equal(ldexp(1, 1024), Infinity);
  assert.equal(ldexp(-3, 2000), -Infinity);
  assert.equal(ldexp(Number.MAX_VALUE, -2098), SMALLEST); // (2 - 2^-52) 2^-1075: above the tie
  assert.equal(ldexp(1, -1074), SMALLEST);
  assert.equal(ldexp(1, -1075), 0); // a tie, to even: zero
  assert.equal(ldexp(1.5, -1074), 2 * SMALLEST); // a tie, to even: 2
  assert.equal(ldexp(1.25, -1074), SMALLEST);
  assert.equal(ldexp(SMALLEST, 1074), 1);
  assert.equal(ldexp(3 * SMALLEST, -1), 2 * SMALLEST); // 1.5 ulp, to even
  assert.ok(Object.is(ldexp(-1, -1080), -0));
  const x = 1.2345678901234567e-300;
  for (const k of [-22, 0, 300, 1500, 1800]) assert.equal(ldexp(ldexp(x, k), -k), x, `k = ${k}`);
});

test("copysign keeps the sign of zero", () => {
  assert.ok(Object.is(copysign(2, -0), -2));
  assert.ok(Object.is(copysign(-2, 0), 2));
  assert.ok(Object.is(copysign(0, -1), -0));
});

test("productError is a * b's rounding error, exactly", () => {
  const a = 1 + 2 ** -30;
  const product = a * a; // 1 + 2^-29 + 2^-60 rounds the 2^-60 away
  assert.equal(product, 1 + 2 ** -29);
  assert.equal(productError(a, a, product), 2 ** -60);
  assert.equal(productError(0.5, 0.25, 0.125), 0);
});

test("the hex-float parser rounds once, to nearest-even, subnormals included", () => {
  assert.equal(parseNumber("0x1.8p+1"), 3);
  assert.ok(Object.is(parseNumber("-0x0p+0"), -0));
  assert.equal(parseNumber("0x0.0000000000001p-1022"), SMALLEST);
  assert.equal(parseNumber("0x1.fffffffffffffp+1023"), Number.MAX_VALUE);
  assert.equal(parseNumber("0x1.fffffffffffff8p+1023"), Infinity); // a tie past the top, to even: overflow
  assert.equal(parseNumber("0x1.00000000000008p+0"), 1); // a tie, to even: down
  assert.equal(parseNumber("0x1.00000000000018p+0"), 1 + 2 ** -51); // a tie, to even: up
  assert.equal(parseNumber("0x1.000000000000080000001p+0"), 1 + 2 ** -52); // past the tie: the sticky bits
  assert.equal(parseNumber("0x1.fffffffffffff8p-1"), 1); // the carry into the next binade
  assert.equal(parseNumber("0x0.fffffffffffff8p-1022"), 2.2250738585072014e-308); // into the smallest normal
  assert.equal(parseNumber("0x1p-1075"), 0); // half the smallest subnormal: a tie, to even
  assert.equal(parseNumber("0x3p-1076"), SMALLEST);
  assert.equal(parseNumber("0x1.8p-1074"), 2 * SMALLEST);
  assert.equal(parseNumber("0X1P3"), 8);
  assert.equal(parseNumber("0x.8"), 0.5);
  assert.equal(parseNumber("-inf"), -Infinity);
  assert.ok(Number.isNaN(parseNumber("nan")));
  assert.equal(parseNumber("2.5e-3"), 0.0025);
  for (const word of ["zero", "0x", "0x1p", "0x1.8q+1", "1e", "", "0x1p+1 "]) assert.equal(parseNumber(word), null, word);
});

test("length is correctly rounded where sqrt of the dot product is not", () => {
  assert.equal(new Vec3(0.6, 0.8, 0).length(), 1);
  assert.equal(new Vec3(0.5, 0.5, 0.5).length(), 0.8660254037844386);
  // sqrt(v.v) rounds v.v first and lands one ulp above |v| (1.04059817619188969... exactly)
  const v = new Vec3(0.5671821220562006, 0.6948674738744653, 0.5275492379532281);
  assert.equal(Math.sqrt(v.dot(v)), 1.0405981761918899);
  assert.equal(v.length(), 1.0405981761918897);
});

test("errors name the argument", () => {
  const origin = new Vec3(0, 0, 0);
  const refused = (make, argument) =>
    assert.throws(make, (error) => error instanceof InvalidArgument && error.argument === argument);
  refused(() => new Ray(origin, new Vec3(0, 0, 0), true), "direction");
  refused(() => new Ray(new Vec3(NaN, 0, 0), new Vec3(1, 0, 0), true), "origin[0]");
  refused(() => new Sphere(origin, -1), "radius");
  refused(() => new Sphere(new Vec3(0, Infinity, 0), 1), "center[1]");
  refused(() => new Plane(0, new Vec3(0, 0, 0)), "normal");
  refused(() => new Ray(origin, new Vec3(1, 0, 0), true).pointAt(-1), "t");
  refused(() => new Sphere(origin, 1).normalAt(origin), "point");
  refused(() => new Scene().addObject({}), "object");
});

test("the lab's example", () => {
  const ray = new Ray(new Vec3(0, 0, 0), new Vec3(1, 0, 0), true);
  assert.deepEqual(new Sphere(new Vec3(5, 0, 0), 1).intersections(ray), [2, 4, 6]);
  assert.deepEqual(new Sphere(new Vec3(0, 5, 0), 1).intersections(ray), [0, -1, -1]);
  assert.equal(new Plane(-3, new Vec3(1, 0, 0)).intersection(ray), 3);
  const scene = new Scene();
  scene.addObject(new Sphere(new Vec3(5, 0, 0), 1));
  scene.addObject(new Plane(-3, new Vec3(1, 0, 0)));
  assert.deepEqual(scene.closestHit(ray), { index: 1, t: 3 });
});
