// Checks a JSON value against a TypeScript type, structurally, with the TypeScript compiler's own
// reading of the type: protocol.test.ts holds protocol.ts to the server's golden messages with it.
//
// What passes: every property of an object is declared in its type (or under a string index
// signature), every required property is there, primitives are of their kind, a string, number
// or boolean literal equals the value, arrays and tuples recurse, a union passes when one member
// does (for objects whose union members carry a literal `type`, the member with that `type`).
// `any` and `unknown` fail: a type that did not resolve must not pass whatever the value.

import ts from "typescript";
import { join } from "node:path";

// A compiled module of type declarations, with its exported types by name.
export interface TypeTable {
  checker: ts.TypeChecker;
  type(name: string): ts.Type;
}

const COMPILER_OPTIONS: ts.CompilerOptions = {
  target: ts.ScriptTarget.ES2022,
  module: ts.ModuleKind.ESNext,
  moduleResolution: ts.ModuleResolutionKind.Bundler,
  lib: ["lib.es2022.d.ts"],
  strict: true, // optional properties and null are told apart only under strictNullChecks
  types: [],
  noEmit: true,
  skipLibCheck: true,
};

// Compiles `source` as if it were a file in `dir` (so that it may import "./protocol" from
// there) and returns its exported types. Throws on any compile error, in the source or in what
// it imports: a misspelt type name would otherwise read as `any`.
export function compileTypes(source: string, dir: string): TypeTable {
  const fileName = join(dir, "__golden_types__.ts");
  const host = ts.createCompilerHost(COMPILER_OPTIONS);
  const { fileExists, readFile, getSourceFile } = host;
  host.fileExists = (f) => f === fileName || fileExists.call(host, f);
  host.readFile = (f) => (f === fileName ? source : readFile.call(host, f));
  host.getSourceFile = (f, language, onError, shouldCreate) =>
    f === fileName
      ? ts.createSourceFile(f, source, language, true)
      : getSourceFile.call(host, f, language, onError, shouldCreate);
  const program = ts.createProgram([fileName], COMPILER_OPTIONS, host);
  const diagnostics = ts.getPreEmitDiagnostics(program);
  if (diagnostics.length > 0) {
    throw new Error(ts.formatDiagnostics(diagnostics, {
      getCanonicalFileName: (f) => f,
      getCurrentDirectory: () => dir,
      getNewLine: () => "\n",
    }));
  }
  const checker = program.getTypeChecker();
  const module = checker.getSymbolAtLocation(program.getSourceFile(fileName)!)!;
  const exports = new Map(checker.getExportsOfModule(module).map((s) => [s.name, s]));
  return {
    checker,
    type(name: string): ts.Type {
      const symbol = exports.get(name);
      if (!symbol) throw new Error(`no exported type "${name}"`);
      const target = symbol.flags & ts.SymbolFlags.Alias ? checker.getAliasedSymbol(symbol) : symbol;
      return checker.getDeclaredTypeOfSymbol(target);
    },
  };
}

// Checks `value` against the exported type `name` of `table`; returns the failures, each as
// "PATH: what is wrong" with PATH from "$" ("$.map.cells[3]"). Empty when the value fits.
export function checkJson(table: TypeTable, name: string, value: unknown): string[] {
  return new Checker(table.checker).check(table.type(name), value, "$");
}

type Kind = "null" | "string" | "number" | "boolean" | "array" | "object";

function kindOf(value: unknown): Kind | "other" {
  if (value === null) return "null";
  if (Array.isArray(value)) return "array";
  const t = typeof value;
  return t === "string" || t === "number" || t === "boolean" || t === "object" ? t : "other";
}

function show(value: unknown): string {
  const kind = kindOf(value);
  if (kind === "array" || kind === "object") return `an ${kind}`;
  return kind === "other" ? String(value) : `${kind === "null" ? "" : kind + " "}${JSON.stringify(value)}`;
}

function member(path: string, key: string): string {
  return /^[A-Za-z_$][A-Za-z0-9_$]*$/.test(key) ? `${path}.${key}` : `${path}[${JSON.stringify(key)}]`;
}

const LITERAL = ts.TypeFlags.StringLiteral | ts.TypeFlags.NumberLiteral | ts.TypeFlags.BooleanLiteral;

class Checker {
  constructor(private readonly tc: ts.TypeChecker) {}

  check(type: ts.Type, value: unknown, path: string): string[] {
    const f = type.flags;
    if (f & (ts.TypeFlags.Any | ts.TypeFlags.Unknown))
      return [`${path}: the type is ${this.name(type)}, which checks nothing`];
    // `boolean` is the union true | false; it is a kind of its own here.
    if (f & ts.TypeFlags.Boolean) return this.primitive("boolean", type, value, path);
    if (type.isUnion()) return this.union(type, value, path);
    if (f & ts.TypeFlags.Null) return value === null ? [] : [`${path}: expected null, got ${show(value)}`];
    if (f & ts.TypeFlags.String) return this.primitive("string", type, value, path);
    if (f & ts.TypeFlags.Number) return this.primitive("number", type, value, path);
    if (f & LITERAL) return this.literal(type, value, path);
    if (this.tc.isTupleType(type)) return this.tuple(type as ts.TupleTypeReference, value, path);
    if (this.tc.isArrayType(type)) return this.array(type as ts.TypeReference, value, path);
    if (f & ts.TypeFlags.Object || type.isIntersection()) return this.object(type, value, path);
    return [`${path}: the type ${this.name(type)} cannot be checked against JSON`];
  }

  private name(type: ts.Type): string {
    return this.tc.typeToString(type);
  }

  private primitive(kind: Kind, type: ts.Type, value: unknown, path: string): string[] {
    return kindOf(value) === kind ? [] : [`${path}: expected ${this.name(type)}, got ${show(value)}`];
  }

  private literalValue(type: ts.Type): unknown {
    if (type.isStringLiteral() || type.isNumberLiteral()) return type.value;
    return this.name(type) === "true"; // a boolean literal: "true" or "false"
  }

  private literal(type: ts.Type, value: unknown, path: string): string[] {
    return value === this.literalValue(type) ? [] : [`${path}: expected ${this.name(type)}, got ${show(value)}`];
  }

  // Which JSON kinds a type can hold, to pick a union's candidate members.
  private admits(type: ts.Type, kind: Kind): boolean {
    const f = type.flags;
    if (f & (ts.TypeFlags.Boolean | ts.TypeFlags.BooleanLiteral)) return kind === "boolean";
    if (type.isUnion()) return type.types.some((t) => this.admits(t, kind));
    if (f & ts.TypeFlags.Null) return kind === "null";
    if (f & (ts.TypeFlags.String | ts.TypeFlags.StringLiteral)) return kind === "string";
    if (f & (ts.TypeFlags.Number | ts.TypeFlags.NumberLiteral)) return kind === "number";
    if (this.tc.isTupleType(type) || this.tc.isArrayType(type)) return kind === "array";
    if (f & ts.TypeFlags.Object || type.isIntersection()) return kind === "object";
    return false;
  }

  private union(type: ts.UnionType, value: unknown, path: string): string[] {
    // An optional property's type carries `undefined`, which no JSON value is.
    const members = type.types.filter((t) => !(t.flags & ts.TypeFlags.Undefined));
    const kind = kindOf(value);
    const candidates = kind === "other" ? [] : members.filter((t) => this.admits(t, kind));
    const shown = members.map((t) => this.name(t)).join(" | ");
    if (candidates.length === 0) return [`${path}: expected ${shown}, got ${show(value)}`];
    if (candidates.every((t) => t.flags & LITERAL)) {
      return candidates.some((t) => this.literalValue(t) === value)
        ? []
        : [`${path}: ${show(value)} is not one of ${candidates.map((t) => this.name(t)).join(" | ")}`];
    }
    const chosen = kind === "object" ? this.byDiscriminant(candidates, value as Record<string, unknown>, path) : candidates;
    if (typeof chosen === "string") return [chosen];
    let best: string[] | undefined;
    for (const t of chosen) {
      const errors = this.check(t, value, path);
      if (errors.length === 0) return [];
      if (!best || errors.length < best.length) best = errors;
    }
    return best!;
  }

  // The members of a union of messages whose literal `type` is the value's; all of them when
  // the members carry no literal `type`. A string when no member has the value's `type`.
  private byDiscriminant(members: ts.Type[], value: Record<string, unknown>, path: string): ts.Type[] | string {
    const literals = members.map((t) => {
      const prop = t.getProperty("type");
      const propType = prop && this.tc.getTypeOfSymbol(prop);
      return propType && propType.flags & ts.TypeFlags.StringLiteral ? (propType as ts.StringLiteralType).value : undefined;
    });
    if (literals.every((l) => l === undefined)) return members;
    const matching = members.filter((_, i) => literals[i] === undefined || literals[i] === value.type);
    if (matching.length > 0) return matching;
    const known = literals.filter((l) => l !== undefined).map((l) => JSON.stringify(l));
    return `${member(path, "type")}: ${show(value.type)} is none of ${known.join(" | ")}`;
  }

  private array(type: ts.TypeReference, value: unknown, path: string): string[] {
    if (!Array.isArray(value)) return [`${path}: expected ${this.name(type)}, got ${show(value)}`];
    const element = this.tc.getTypeArguments(type)[0];
    return value.flatMap((v, i) => this.check(element, v, `${path}[${i}]`));
  }

  private tuple(type: ts.TupleTypeReference, value: unknown, path: string): string[] {
    if (!Array.isArray(value)) return [`${path}: expected ${this.name(type)}, got ${show(value)}`];
    const elements = this.tc.getTypeArguments(type);
    const { minLength, hasRestElement } = type.target;
    if (value.length < minLength || (!hasRestElement && value.length > elements.length)) {
      return [`${path}: expected ${this.name(type)}, got ${value.length} elements`];
    }
    // A rest element is the last one, and holds every value after the fixed ones.
    return value.flatMap((v, i) => this.check(elements[Math.min(i, elements.length - 1)], v, `${path}[${i}]`));
  }

  private object(type: ts.Type, value: unknown, path: string): string[] {
    if (kindOf(value) !== "object") return [`${path}: expected ${this.name(type)}, got ${show(value)}`];
    const obj = value as Record<string, unknown>;
    const errors: string[] = [];
    const props = new Map(this.tc.getPropertiesOfType(type).map((p) => [p.name, p]));
    const index = this.tc.getIndexInfosOfType(type).find((i) => i.keyType.flags & ts.TypeFlags.String);
    for (const [key, v] of Object.entries(obj)) {
      const prop = props.get(key);
      if (prop) errors.push(...this.check(this.tc.getTypeOfSymbol(prop), v, member(path, key)));
      else if (index) errors.push(...this.check(index.type, v, member(path, key)));
      else errors.push(`${path}: property "${key}" is not declared in ${this.name(type)}`);
    }
    for (const [key, prop] of props) {
      if (!(prop.flags & ts.SymbolFlags.Optional) && !(key in obj))
        errors.push(`${path}: missing required property "${key}" of ${this.name(type)}`);
    }
    return errors;
  }
}
