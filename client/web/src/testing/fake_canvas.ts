// A canvas for tests without a browser: its 2D context records every drawing call with the
// colour, font and line width in force, so that a test can say what was drawn where.

export interface Op {
  op: string;
  args: number[];
  text?: string;
  fillStyle: string;
  strokeStyle: string;
  lineWidth: number;
  font: string;
}

export interface FakeCanvas {
  canvas: HTMLCanvasElement;
  ops: Op[];
  image: () => Uint8ClampedArray | null; // the last putImageData's pixels
}

// Text is measured as 0.6 em a character: close enough to lay labels out.
const charWidth = (font: string) => 0.6 * Number(/(\d+(?:\.\d+)?)px/.exec(font)?.[1] ?? 10);

export function fakeCanvas(width: number, height: number): FakeCanvas {
  const ops: Op[] = [];
  let image: Uint8ClampedArray | null = null;
  const state = { fillStyle: "#000", strokeStyle: "#000", lineWidth: 1, font: "10px sans-serif" };
  const stack: (typeof state)[] = [];
  const record = (op: string, args: unknown[], text?: string) =>
    ops.push({ op, args: args.filter((a): a is number => typeof a === "number"), text, ...state });
  const ctx = {
    textAlign: "start",
    textBaseline: "alphabetic",
    lineJoin: "miter",
    lineCap: "butt",
    save: () => {
      stack.push({ ...state });
      record("save", []);
    },
    restore: () => {
      Object.assign(state, stack.pop() ?? {});
      record("restore", []);
    },
    measureText: (text: string) => ({ width: text.length * charWidth(state.font) }),
    createImageData: (w: number, h: number) => ({ width: w, height: h, data: new Uint8ClampedArray(w * h * 4) }),
    putImageData: (img: { data: Uint8ClampedArray }) => {
      image = img.data;
      record("putImageData", []);
    },
    fillText: (text: string, ...args: number[]) => record("fillText", args, text),
    strokeText: (text: string, ...args: number[]) => record("strokeText", args, text),
  } as Record<string, unknown>;
  // The drawing state in force: what record() copies into each op and save()/restore() keep.
  for (const key of Object.keys(state) as (keyof typeof state)[]) {
    Object.defineProperty(ctx, key, {
      get: () => state[key],
      set: (v: never) => {
        state[key] = v;
      },
    });
  }
  for (const name of ["fillRect", "strokeRect", "clearRect", "beginPath", "closePath", "moveTo", "lineTo", "arc", "arcTo",
                      "rect", "fill", "stroke", "clip", "translate", "rotate", "setTransform"]) {
    ctx[name] = (...args: unknown[]) => record(name, args);
  }
  const canvas = { width, height, getContext: () => ctx } as unknown as HTMLCanvasElement;
  return { canvas, ops, image: () => image };
}
