import { describe, expect, it } from "vitest";
import { literalNodeText, nats, nodeLabel, nodeText, showsWatch } from "./plan_text";
import { ended, live, subtreeNode } from "./inspect/debugger_fixture";
import type { CostParts, Plan, TreeNode } from "./protocol";

const pose = { row: 2, col: 3, heading: "N" as const };
// As a cdp or distance plan, or one logged before cdp-watch: no watch fields at all.
const plainParts: CostParts = { cdp_distance: 1, task: 4, cone_steps: 0, end_depth: 5, caught: false, value: 5 };
const node = (extra: Partial<TreeNode> = {}): TreeNode => ({
  parent: 0, depth: 1, action: "E", seeker: pose, hider: [pose], cost: 2.5, chosen: true, parts: plainParts, ...extra,
});
const plan = (tree: TreeNode[], parts: CostParts = plainParts): Plan => ({
  action: "E", strategy: "a", cost: 2.5, queue: [], expanded: 10, critical_in_radius: [],
  strategies: [{ strategy: "a", cost: 2.5, actions: ["E"], parts }], tree,
});
const watchParts: CostParts = { ...plainParts, watch_steps: 2, entropy: 1386, intercept: true };

describe("showsWatch", () => {
  it("is off for a plan without watch data from another method", () => {
    expect(showsWatch(plan([node({ parent: -1, depth: 0 }), node()]), "cdp")).toBe(false);
    expect(showsWatch(plan([node({ watched: false, entropy_after: 0 })]), undefined)).toBe(false);
  });
  it("is on for cdp-watch, or when any node or part carries watch data", () => {
    expect(showsWatch(plan([node()]), "cdp-watch")).toBe(true);
    expect(showsWatch(plan([node({ watched: true })]), "cdp")).toBe(true);
    expect(showsWatch(plan([node({ entropy_after: 0.4 })]), null)).toBe(true);
    expect(showsWatch(plan([node()], watchParts))).toBe(true);
    expect(showsWatch(plan([node({ parts: { ...plainParts, intercept: true } })]))).toBe(true);
  });
});

describe("the node's text", () => {
  it("gives entropy as nats with two decimals", () => {
    expect(nats(1386)).toBe("1.39");
    expect(nats(0)).toBe("0.00");
  });
  it("keeps the label and tooltip of a plan without watch data as they were", () => {
    expect(nodeLabel(node(), false)).toBe("E  2.50");
    const text = nodeText(node(), ["a"], false);
    expect(text).not.toMatch(/watch|entropy|intercept/);
    expect(text).toContain("cdp distance 1  task 4  cone steps 0");
  });
  it("shows the watch parts, the observation and the entropy after", () => {
    const n = node({ parts: watchParts, watched: true, entropy_after: 0.6931 });
    expect(nodeLabel(n, true)).toBe("E  2.50  H 0.69");
    expect(nodeLabel(node({ parent: -1, depth: 0 }), true)).toBe("now");
    const text = nodeText(n, ["a"], true);
    expect(text).toContain("watch steps 2  entropy 1.39 nats  intercept");
    expect(text).toContain("watched: the seeker sees the hider, unseen · entropy after 0.69 nats");
    expect(text).toMatch(/cost [\d.]+\n[\s\S]*predicted hider:\n/);
  });
  it("reads absent watch fields as 0 when the plan shows them", () => {
    const text = nodeText(node(), ["a"], true);
    expect(text).toContain("watch steps 0  entropy 0.00 nats\n");
    expect(text).toContain("not watched · entropy after 0.00 nats");
  });
});

describe("literalNodeText", () => {
  const n = subtreeNode(["N", "NW"], 0, 0, [live(9.5, null, { caught: true }), ended], true);

  it("tells per strategy the predicted hider, the catch, the best branch's parts, its cost and next action", () => {
    expect(literalNodeText(n, ["behind-cabinet", "behind-desk"], false)).toBe(
      [
        "path N NW · depth 2 · on the chosen branch",
        "seeker (3,9) N · nothing below",
        "per strategy: predicted hider, best branch through here:",
        "  behind-cabinet     hider (3,5) E · caught here · cost 9.500 · next -",
        "      cdp distance 1  task 3  cone steps 0",
        "      end depth 5  caught false  value 4.000",
        "  behind-desk        ended: caught above this node",
      ].join("\n"),
    );
  });

  it("adds cdp-watch's parts, and the bounded tree's observation of the node", () => {
    const text = literalNodeText(subtreeNode([], -1, 9, [live(2, "N")]), ["a"], true, node({ watched: true, entropy_after: 0.4 }));
    expect(text).toMatch(/^the root · depth 0\nseeker \(5,9\) N · 9 actions below\nwatched: the seeker sees the hider, unseen · entropy after 0.40 nats\n/);
    expect(text).toMatch(/ {6}watch steps 0 {2}entropy 0.00 nats$/);
  });
});
