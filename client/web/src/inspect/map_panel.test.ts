import { describe, expect, it } from "vitest";
import { cdpOutline, heatKeyText, heatKeyValues, mapLegend, mapScene } from "./map_panel";
import { inspect, plan, roomAfter } from "./fixture";

const all = { heat: true, cones: true, plan: true };

describe("the map panel's scene", () => {
  it("draws nothing of the agents before the first inspect", () => {
    expect(mapScene(roomAfter(), all)).toEqual({ agents: [], paths: [] });
  });

  it("draws the chosen path, the predicted hider path and poses under the agents", () => {
    const scene = mapScene(roomAfter(inspect(3, { plan: plan() })), all);
    expect(scene.paths).toEqual([
      { cells: [[0, 0], [0, 1], [0, 2]], colour: "#f0a030" },
      { cells: [[1, 0], [1, 1], [1, 2]], colour: "#3cc0ff99" }, // strategy "b", the plan's
    ]);
    expect(scene.agents.map((a) => [a.label, a.ghost ?? false])).toEqual([
      ["a", true], ["b", true], ["hider", false], ["seeker", false],
    ]);
    expect(scene.agents[0].pose).toEqual({ row: 2, col: 2, heading: "E" }); // at the horizon
    expect(scene.agents[2].cone).toEqual({ angle: 90, range: 4 });
  });

  it("leaves out what is toggled off", () => {
    const scene = mapScene(roomAfter(inspect(3, { plan: plan() })), { heat: true, cones: false, plan: false });
    expect(scene.paths).toEqual([]);
    expect(scene.agents.map((a) => [a.label, a.cone])).toEqual([["hider", undefined], ["seeker", undefined]]);
  });
});

describe("the map panel's legend", () => {
  it("says who sees whom and when the shown plan was made", () => {
    const room = roomAfter(inspect(3, { plan: plan() }), inspect(4));
    expect(mapLegend(room, all)).toBe(
      "hider sees seeker: no · seeker sees hider: yes · orange: the seeker's chosen path (planned at step 3); " +
        "light blue: the hider's predicted path under that plan's strategy; " +
        "outlines: the hider's predicted pose at the horizon per strategy, in the belief's colours",
    );
    expect(mapLegend(room, { ...all, plan: false })).toBe("hider sees seeker: no · seeker sees hider: yes");
  });
});

const cdp = { type: "cdp_map" as const, theta: 3, radius: 8, divergence: [[0, 0, 1], [0, 1, 2], [1, 1, 4]] as [number, number, number][],
              critical: [[1, 1]] as [number, number][] };

describe("the heatmap's key", () => {
  it("has a swatch for every strategy_div from 1 to the map's largest", () => {
    expect(heatKeyValues(cdp)).toEqual([1, 2, 3, 4]);
    expect(heatKeyValues({ ...cdp, divergence: [] })).toEqual([1]);
  });

  it("says what the colours and the outline mean, with the message's numbers", () => {
    expect(heatKeyText(cdp)).toBe(
      "colour: strategy_div, how many different moves the hider's strategies make at the cell when the hider " +
        "does not see the seeker (1: they all agree, no colour) · outlined: the 1 CDPs, strategy_div >= 3 · " +
        "the planner counts the CDPs within 8 steps of the hider",
    );
  });
});

describe("the CDPs' outline", () => {
  it("goes round a region of CDPs, not round each of its cells", () => {
    // Two CDPs side by side, (0,0) and (0,1): a 2x1 rectangle, six unit edges, none between them.
    const edges = cdpOutline([[0, 0], [0, 1]]);
    expect(edges).toHaveLength(6);
    expect(edges).not.toContainEqual([1, 0, 1, 1]); // the shared edge
    expect(edges).toContainEqual([0, 0, 1, 0]); // the top of (0,0)
    expect(edges).toContainEqual([2, 0, 2, 1]); // the right of (0,1)
  });

  it("boxes a CDP on its own", () => {
    expect(cdpOutline([[2, 3]])).toEqual([[3, 2, 4, 2], [3, 3, 4, 3], [3, 2, 3, 3], [4, 2, 4, 3]]);
  });
});
