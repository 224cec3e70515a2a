import { describe, expect, it } from "vitest";
import { mapLegend, mapScene } from "./map_panel";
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
        "outlines: the hider's predicted pose at the horizon per strategy",
    );
    expect(mapLegend(room, { ...all, plan: false })).toBe("hider sees seeker: no · seeker sees hider: yes");
  });
});
