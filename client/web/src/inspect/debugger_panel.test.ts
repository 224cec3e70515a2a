import { describe, expect, it } from "vitest";
import { caseFileName, caseFileText, decisionText } from "./debugger_panel";
import * as F from "./debugger_fixture";

describe("the exported case", () => {
  it("is named after the room and the step", () => {
    expect(caseFileName("KQWZB", 12)).toBe("decision-KQWZB-step12.json");
    expect(caseFileName("../x", 3)).toBe("decision-x-step3.json");
  });

  it("is the server's case, whole", () => {
    const text = caseFileText(F.caseReply());
    expect(JSON.parse(text)).toEqual(F.caseReply().case);
    expect(text.endsWith("}\n")).toBe(true);
  });
});

describe("the debugger's decision line", () => {
  it("says which decision the questions are about", () => {
    expect(decisionText(12, false)).toBe("the decision of step 12");
    expect(decisionText(12, true)).toBe("the live decision, step 12 (acting on it holds it)");
    expect(decisionText(null, true)).toMatch(/^no decision yet/);
  });
});
