#!/usr/bin/env node
// The runner's answer protocol (spec/09-conformance.md, 'The answer
// protocol', version 2) in front of scenery.js, at binary64:
//
//     python -m conformance run --precision binary64 -- node conformance/clients/js/driver.js
//
// Reads case lines on stdin (the flat form, numbers as hex floats, read
// exactly by numbers.parseNumber) and writes one answer per case on stdout,
// each number as String(x): the shortest decimal that reads back to the same
// binary64 number (never toFixed, which drops digits).  An input the classes
// refuse is answered `ID error`; a line the driver cannot read goes to
// stderr, unanswered, so that the runner reports it.  Node's standard
// library only: no npm.
"use strict";

const readline = require("node:readline");
const { parseNumber } = require("./numbers.js");
const { NO_HIT, InvalidArgument, Vec3, Ray, Sphere, Plane, Scene } = require("./scenery.js");

/** Why a line could not be read (as opposed to inputs the classes refuse). */
class Unreadable extends Error {}

/** The words of a case line after its id, asked for in order. */
class Fields {
  constructor(words) {
    this.words = words;
    this.next = 0;
  }

  word() {
    if (this.next >= this.words.length) throw new Unreadable("line ends early");
    return this.words[this.next++];
  }

  number() {
    const word = this.word();
    const x = parseNumber(word);
    if (x === null) throw new Unreadable(`'${word}' is not a number`);
    return x;
  }

  vector() {
    return new Vec3(this.number(), this.number(), this.number());
  }

  ray() {
    const normalize = this.word();
    if (normalize !== "0" && normalize !== "1") throw new Unreadable("NORMALIZE must be 0 or 1");
    return { origin: this.vector(), direction: this.vector(), normalize: normalize === "1" };
  }

  object() {
    const kind = this.word();
    if (kind !== "sphere" && kind !== "plane") throw new Unreadable(`unknown object '${kind}'`);
    return { kind, vector: this.vector(), scalar: this.number() };
  }

  finish() {
    if (this.next < this.words.length) throw new Unreadable("extra fields at the end");
  }
}

/** A case line's inputs, read whole before the classes see them, so that a refused
 * input cannot hide an unreadable one. */
function readCase(operation, fields) {
  let inputs;
  if (operation === "sphere" || operation === "plane") {
    inputs = { ray: fields.ray(), vector: fields.vector(), scalar: fields.number() };
  } else if (operation === "point_at") {
    inputs = { ray: fields.ray(), t: fields.number() };
  } else if (operation === "normal_at") {
    inputs = { object: fields.object(), point: fields.vector() };
  } else if (operation === "scene") {
    const ray = fields.ray();
    const count = fields.word();
    if (!/^[0-9]+$/.test(count)) throw new Unreadable(`N must be a count, got '${count}'`);
    const objects = [];
    for (let i = 0; i < Number(count); i++) objects.push(fields.object());
    inputs = { ray, objects };
  } else {
    throw new Unreadable(`unknown operation '${operation}'`);
  }
  fields.finish();
  return inputs;
}

/** x as the runner reads it back exactly (String(-0) would be "0"). */
function show(x) {
  return Object.is(x, -0) ? "-0" : String(x);
}

function showVector(v) {
  return `${show(v.x)} ${show(v.y)} ${show(v.z)}`;
}

const makeRay = ({ origin, direction, normalize }) => new Ray(origin, direction, normalize);
const makeObject = ({ kind, vector, scalar }) =>
  kind === "sphere" ? new Sphere(vector, scalar) : new Plane(scalar, vector);

/** The answer's fields after the id; throws InvalidArgument for an input the classes refuse. */
function solve(operation, inputs) {
  switch (operation) {
    case "sphere": {
      const [count, t1, t2] = new Sphere(inputs.vector, inputs.scalar).intersections(makeRay(inputs.ray));
      return `${count} ${show(t1)} ${show(t2)}`;
    }
    case "plane": {
      const t = new Plane(inputs.scalar, inputs.vector).intersection(makeRay(inputs.ray));
      return show(t === null ? NO_HIT : t);
    }
    case "point_at":
      return showVector(makeRay(inputs.ray).pointAt(inputs.t));
    case "normal_at":
      return showVector(makeObject(inputs.object).normalAt(inputs.point));
    case "scene": {
      const ray = makeRay(inputs.ray);
      const scene = new Scene();
      for (const object of inputs.objects) scene.addObject(makeObject(object)); // one bad object refuses all
      const hit = scene.closestHit(ray);
      if (hit === null) return "-1 -1";
      // the normal at the hit, left out where the point (a t too far) or the
      // normal (a sphere's center) is undefined
      try {
        return `${hit.index} ${show(hit.t)} ${showVector(scene.objects[hit.index].normalAt(ray.pointAt(hit.t)))}`;
      } catch (error) {
        if (!(error instanceof InvalidArgument)) throw error;
        return `${hit.index} ${show(hit.t)}`;
      }
    }
  }
  throw new Error(`no solver for '${operation}'`); // readCase admits only the five above
}

/** The answer line for a case line, or null for a comment or a blank line; throws Unreadable. */
function answer(line) {
  const words = line.split(/\s+/).filter((w) => w !== "");
  if (words.length === 0 || words[0].startsWith("#")) return null;
  if (words.length < 2) throw new Unreadable("line ends early");
  const [operation, id] = words;
  let inputs;
  try {
    inputs = readCase(operation, new Fields(words.slice(2)));
  } catch (error) {
    if (error instanceof Unreadable) error.id = id;
    throw error;
  }
  try {
    return `${id} ${solve(operation, inputs)}`;
  } catch (error) {
    if (error instanceof InvalidArgument) return `${id} error`; // 'error' alone: no reason, no number
    throw error;
  }
}

function main() {
  // The runner closing the pipe early (a failed run, a cap) is no error of ours.
  process.stdout.on("error", (error) => {
    if (error.code !== "EPIPE") throw error;
    process.exit(0);
  });
  // Answers go out once per chunk of input read (setImmediate runs after the
  // chunk's lines): few writes, yet every answer leaves before the next read.
  let pending = [];
  const flush = () => {
    if (pending.length) process.stdout.write(pending.join(""));
    pending = [];
  };
  let number = 0;
  const lines = readline.createInterface({ input: process.stdin, crlfDelay: Infinity });
  lines.on("line", (line) => {
    number += 1;
    try {
      const text = answer(line);
      if (text !== null) {
        if (pending.length === 0) setImmediate(flush);
        pending.push(text + "\n");
      }
    } catch (error) {
      if (!(error instanceof Unreadable)) throw error;
      process.stderr.write(`line ${number} (${error.id || ""}): ${error.message}\n`);
    }
  });
  lines.on("close", flush);
}

if (require.main === module) main();

module.exports = { answer, show };
