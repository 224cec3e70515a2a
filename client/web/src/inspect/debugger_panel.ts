// The planner debugger's own line: which decision its questions are about, "Export case" (the
// decision as a file, `case`), and what went wrong with a question (`no_decision` and the rest),
// shown here rather than in an alert, so that a refused question does not stop the inspector.

import type { CaseReply } from "../protocol";
import { $ } from "./panel";

// The file a decision's case is saved as: decision-<room>-step<k>.json. A room's code is letters
// (docs/protocol.md); anything else is left out of the name rather than trusted with the disk.
export function caseFileName(room: string, step: number): string {
  return `decision-${room.replace(/[^A-Za-z0-9_-]/g, "")}-step${step}.json`;
}

// The case as the file holds it: the server's object, whole, readable.
export function caseFileText(reply: CaseReply): string {
  return `${JSON.stringify(reply.case, null, 2)}\n`;
}

export function decisionText(step: number | null, live: boolean): string {
  if (step === null) return live ? "no decision yet: the seeker plans once it sees the hider" : "the selected step has no decision before it";
  return live ? `the live decision, step ${step} (acting on it holds it)` : `the decision of step ${step}`;
}

export function drawDebuggerPanel(step: number | null, live: boolean, error: string | null, exporting: boolean): void {
  $("dbg-decision").textContent = decisionText(step, live);
  $<HTMLButtonElement>("dbg-export").disabled = step === null || exporting;
  const e = $("dbg-error");
  e.textContent = error ?? "";
  e.hidden = !error;
}

// Hands the case to the browser as a download; the object URL is let go once the click has
// started it.
export function downloadCase(room: string, reply: CaseReply): void {
  const blob = new Blob([caseFileText(reply)], { type: "application/json" });
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = caseFileName(room, reply.step);
  document.body.append(a);
  a.click();
  a.remove();
  window.setTimeout(() => URL.revokeObjectURL(url), 10000);
}

export function bindDebugger(onExport: () => void): void {
  $("dbg-export").addEventListener("click", onExport);
}
