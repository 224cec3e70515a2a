import { describe, expect, it } from "vitest";
import {
  BASELINE_2, choices, compareColumns, compareLines, compareSentence, differingParts, methodName, partText, readWhatIfFields,
  seekerLabel, settingLines, short,
} from "./what_if_panel";
import type { WhatIfFields } from "./what_if_panel";
import * as F from "./debugger_fixture";

const empty: WhatIfFields = {
  method: "", horizon: "", lambda_cdp: "", lambda_task: "", cone_penalty: "", lambda_watch: "", intercept_belief: "",
};

describe("the what-if form", () => {
  it("keeps the room's settings where a field is empty", () => {
    expect(readWhatIfFields(empty)).toEqual({ seeker: {} });
    expect(readWhatIfFields({ ...empty, method: "distance" })).toEqual({ method: "distance", seeker: {} });
  });

  it("reads the settings it is given", () => {
    const f = { method: "cdp-watch", horizon: " 8 ", lambda_cdp: "2.5", lambda_task: "0", cone_penalty: "10" };
    expect(readWhatIfFields({ ...f, lambda_watch: "16", intercept_belief: " 0.9 " })).toEqual({
      method: "cdp-watch",
      seeker: { horizon: 8, lambda_cdp: 2.5, lambda_task: 0, cone_penalty: 10, lambda_watch: 16, intercept_belief: 0.9 },
    });
  });

  it("keeps the room's cdp-watch settings where their fields are empty", () => {
    expect(readWhatIfFields({ ...empty, lambda_watch: "4" })).toEqual({ seeker: { lambda_watch: 4 } });
    expect(readWhatIfFields({ ...empty, intercept_belief: "1" })).toEqual({ seeker: { intercept_belief: 1 } });
    expect(readWhatIfFields({ ...empty, intercept_belief: "  " })).toEqual({ seeker: {} });
  });

  it("refuses what the server would", () => {
    expect(readWhatIfFields({ ...empty, horizon: "0" })).toMatch(/^the horizon must be a whole number of steps from 1 to 12/);
    expect(readWhatIfFields({ ...empty, horizon: "2.5" })).toMatch(/^the horizon/);
    expect(readWhatIfFields({ ...empty, horizon: "13" })).toMatch(/^the horizon/);
    expect(readWhatIfFields({ ...empty, lambda_cdp: "-1" })).toBe('lambda_cdp must be a number from 0 to 1000000, not "-1"');
    expect(readWhatIfFields({ ...empty, cone_penalty: "lots" })).toMatch(/^cone_penalty must be a number/);
    expect(readWhatIfFields({ ...empty, intercept_belief: "1.5" })).toBe('intercept_belief must be a number from 0 to 1, not "1.5"');
    expect(readWhatIfFields({ ...empty, lambda_watch: "2e6" })).toBe('lambda_watch must be a number from 0 to 1000000, not "2e6"');
    expect(readWhatIfFields({ ...empty, method: "random" })).toBe('"random" is not a planning method');
  });

  it("names the what-if's seeker", () => {
    expect(seekerLabel(BASELINE_2, "cdp")).toBe("Baseline 2");
    expect(seekerLabel({ method: "distance", seeker: { horizon: 8 } }, "cdp")).toBe("Baseline 2 with horizon 8");
    expect(seekerLabel({ seeker: { lambda_cdp: 2 } }, "cdp")).toBe("cdp with lambda_cdp 2");
    expect(seekerLabel({ seeker: {} }, "distance")).toBe("Baseline 2 (the room's)");
    expect(methodName("random")).toBe("Baseline 1");
  });
});

describe("the two choices", () => {
  it("sets the room's beside the what-if's", () => {
    expect(choices(F.whatIfReply())).toEqual({
      room: { action: "N", strategy: "a", cost: 9.5 }, whatIf: { action: "NW", strategy: "b", cost: 3.2 }, same: false,
    });
    expect(choices(F.sameWhatIfReply()).same).toBe(true);
  });

  it("finds the parts that differ, missing watch parts as their defaults", () => {
    expect(differingParts(F.parts(), F.parts({ task: 4, value: 5 }))).toEqual(["task", "value"]);
    const { watch_steps: _w, entropy: _e, intercept: _i, ...plain } = F.parts();
    expect(differingParts(F.parts(), plain)).toEqual([]);
    expect(differingParts(plain, F.parts({ intercept: true, entropy: 120 }))).toEqual(["entropy", "intercept"]);
  });

  it("says each part as it reads", () => {
    expect(partText("task", F.parts({ task: 4 }))).toBe("task 4");
    expect(partText("entropy", F.parts({ entropy: 1386 }))).toBe("entropy 1.39 nats");
    expect(partText("caught", F.parts({ caught: true }))).toBe("caught");
    expect(partText("intercept", F.parts())).toBe("no intercept");
    expect(short(4.1)).toBe("4.1");
    expect(short(6)).toBe("6");
    expect(short(3.14159)).toBe("3.14");
  });
});

describe("why the two seekers part", () => {
  it("says it in the what-if seeker's terms, naming the parts that differ", () => {
    expect(compareSentence(F.whatIfReply(), "Baseline 2")).toBe(
      "Baseline 2 would have gone NW: its best branch under N costs 4.1 (task 4), under NW 3.2 (task 3)",
    );
  });

  it("names the value only when nothing else differs, and nothing when nothing does", () => {
    const r = F.whatIfReply();
    r.compare[0].what_if.parts = F.parts({ value: 7 });
    r.compare[1].what_if.parts = F.parts({ value: 3 });
    expect(compareSentence(r, "Baseline 2")).toBe("Baseline 2 would have gone NW: its best branch under N costs 4.1 (value 7), under NW 3.2 (value 3)");
    r.compare[0].what_if.parts = F.parts();
    r.compare[1].what_if.parts = F.parts();
    expect(compareSentence(r, "Baseline 2")).toBe("Baseline 2 would have gone NW: its best branch under N costs 4.1, under NW 3.2");
  });

  it("says when the two agree", () => {
    expect(compareSentence(F.sameWhatIfReply(), "cdp with horizon 8")).toBe(
      "cdp with horizon 8 would also have gone N: its best branch under N costs 8.75 (end_depth 8), the room's 9.5 (end_depth 5)",
    );
  });

  it("lists each settings' two lines, marking where the actions differ under it", () => {
    const lines = compareLines(F.whatIfReply());
    expect(lines.map((l) => `${l.side} ${l.action} ${l.cost}`)).toEqual(["room N 9.5", "room NW 10.25", "what_if N 4.1", "what_if NW 3.2"]);
    expect(lines[0].differs).toEqual(["cdp_distance", "value"]);
    expect(lines[2].differs).toEqual(["task", "value"]);
  });

  it("reads one action's two scorings against each other when the seekers agree", () => {
    const lines = compareLines(F.sameWhatIfReply());
    expect(lines.map((l) => l.side)).toEqual(["room", "what_if"]);
    expect(lines[1].differs).toEqual(["end_depth", "value"]);
  });

  it("shows cdp-watch's columns only where a line has them", () => {
    expect(compareColumns(compareLines(F.whatIfReply()))).toEqual(["cdp_distance", "task", "cone_steps", "end_depth", "caught", "value"]);
    const r = F.whatIfReply();
    r.compare[1].what_if.parts = F.parts({ watch_steps: 2 });
    expect(compareColumns(compareLines(r))).toContain("watch_steps");
  });
});

describe("the what-if's settings", () => {
  it("are listed by their dotted names, nested or not", () => {
    expect(settingLines(F.whatIfReply().config)).toEqual(['rhp.horizon = 5', 'rhp.lambda_cdp = 1', 'belief.likelihood = "state"', 'search = "merged"']);
    expect(settingLines({ "rhp.horizon": 8 })).toEqual(["rhp.horizon = 8"]);
  });
});
