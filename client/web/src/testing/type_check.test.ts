import { describe, expect, it } from "vitest";
import { dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { checkJson, compileTypes } from "./type_check";

const here = dirname(fileURLToPath(import.meta.url));

// Small types with every construct protocol.ts uses, compiled beside this file.
const table = compileTypes(
  `
  export type Heading = "E" | "N" | "W" | "S";
  export type Cell = [number, number];
  export interface Pose { row: number; col: number; heading: Heading }
  export interface Node { parent: number; chosen: boolean; note?: string; poses: Pose[]; cells: Cell[] }
  export interface Ping { type: "ping" }
  export interface Move { type: "move"; to: Pose; flag?: boolean }
  export type Message = Ping | Move | { type: "stop"; code: string | null };
  export interface Named { name: string; legend: Record<string, string> }
  interface Base { a?: number; b?: string }
  export interface Filled extends Required<Omit<Base, "b">> { b: string }
  export type Tagged = [number, number, string];
  export type Loose = any;
  `,
  here,
);

const pose = { row: 1, col: 2, heading: "N" };

describe("checkJson", () => {
  it("passes a value of the type", () => {
    expect(checkJson(table, "Pose", pose)).toEqual([]);
    expect(
      checkJson(table, "Node", { parent: -1, chosen: false, poses: [pose, pose], cells: [[0, 1]] }),
    ).toEqual([]);
    expect(checkJson(table, "Named", { name: "m", legend: { ".": "floor", "#": "wall" } })).toEqual([]);
    expect(checkJson(table, "Filled", { a: 1, b: "x" })).toEqual([]);
    expect(checkJson(table, "Tagged", [1, 2, "#"])).toEqual([]);
  });

  it("fails on a missing required property, and only a required one", () => {
    expect(checkJson(table, "Pose", { row: 1, col: 2 })).toEqual([
      '$: missing required property "heading" of Pose',
    ]);
    expect(checkJson(table, "Node", { parent: 0, chosen: true, poses: [], cells: [] })).toEqual([]);
    // Required<> makes an optional property of the base required.
    expect(checkJson(table, "Filled", { b: "x" })).toEqual(['$: missing required property "a" of Filled']);
  });

  it("fails on a property the type does not declare", () => {
    expect(checkJson(table, "Pose", { ...pose, speed: 3 })).toEqual([
      '$: property "speed" is not declared in Pose',
    ]);
  });

  it("fails on a primitive of the wrong kind, with the path to it", () => {
    expect(checkJson(table, "Pose", { ...pose, row: "1" })).toEqual(['$.row: expected number, got string "1"']);
    expect(
      checkJson(table, "Node", { parent: 0, chosen: 1, poses: [pose, { ...pose, col: null }], cells: [[0, "1"]] }),
    ).toEqual([
      "$.chosen: expected boolean, got number 1",
      "$.poses[1].col: expected number, got null",
      '$.cells[0][1]: expected number, got string "1"',
    ]);
    expect(checkJson(table, "Named", { name: "m", legend: { ".": 0 } })).toEqual([
      '$.legend["."]: expected string, got number 0',
    ]);
  });

  it("fails on a literal not in the union", () => {
    expect(checkJson(table, "Pose", { ...pose, heading: "NE" })).toEqual([
      '$.heading: string "NE" is not one of "E" | "N" | "W" | "S"',
    ]);
  });

  it("holds a tuple to its length", () => {
    expect(checkJson(table, "Tagged", [1, 2])).toEqual(["$: expected Tagged, got 2 elements"]);
    expect(checkJson(table, "Tagged", [1, 2, "#", 4])).toEqual(["$: expected Tagged, got 4 elements"]);
    expect(checkJson(table, "Node", { parent: 0, chosen: true, poses: [], cells: [{ row: 0 }] })).toEqual([
      "$.cells[0]: expected Cell, got an object",
    ]);
  });

  it("picks a union of messages' member by its type, and reports that member's failures", () => {
    expect(checkJson(table, "Message", { type: "ping" })).toEqual([]);
    expect(checkJson(table, "Message", { type: "move", to: pose, flag: true })).toEqual([]);
    expect(checkJson(table, "Message", { type: "stop", code: null })).toEqual([]);
    expect(checkJson(table, "Message", { type: "move", to: { ...pose, heading: 3 } })).toEqual([
      '$.to.heading: expected "E" | "N" | "W" | "S", got number 3',
    ]);
    expect(checkJson(table, "Message", { type: "stop" })).toEqual([
      '$: missing required property "code" of { type: "stop"; code: string | null; }',
    ]);
    expect(checkJson(table, "Message", { type: "jump" })).toEqual([
      '$.type: string "jump" is none of "ping" | "move" | "stop"',
    ]);
    expect(checkJson(table, "Message", { type: "ping", extra: 1 })).toEqual([
      '$: property "extra" is not declared in Ping',
    ]);
  });

  it("refuses to pass anything for a type that checks nothing", () => {
    expect(checkJson(table, "Loose", 1)).toEqual(["$: the type is any, which checks nothing"]);
    expect(() => checkJson(table, "Missing", 1)).toThrow('no exported type "Missing"');
  });

  it("will not compile types that do not resolve", () => {
    expect(() => compileTypes("export type T = NoSuchType;", here)).toThrow(/NoSuchType/);
  });
});
