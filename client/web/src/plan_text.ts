// The RHP tree's text: a node's label and its tooltip. cdp-watch's parts (the predicted
// observations and the belief's entropy) are shown only for a plan that has them, so that cdp and
// distance plans read as they always have.

import type { CostParts, EndedStrategy, NodeStrategy, Plan, Pose, SubtreeNode, TreeNode } from "./protocol";

export const WATCH_METHOD = "cdp-watch";

function partsHaveWatch(p: CostParts | undefined): boolean {
  return !!p && (!!p.watch_steps || !!p.entropy || !!p.intercept);
}

function nodeHasWatch(n: TreeNode): boolean {
  return !!n.watched || !!n.entropy_after || partsHaveWatch(n.parts);
}

// Whether to show cdp-watch's parts: the seeker's method says so, or the plan carries them (a
// replayed or older page may not know the method).
export function showsWatch(plan: Plan, method?: string | null): boolean {
  return method === WATCH_METHOD || plan.strategies.some((s) => partsHaveWatch(s.parts)) || plan.tree.some(nodeHasWatch);
}

// The wire carries the summed entropy in milli-nats, to keep the cost's parts integers.
export function nats(milliNats: number): string {
  return (milliNats / 1000).toFixed(2);
}

export function poseText(p: Pose): string {
  return `(${p.row},${p.col}) ${p.heading}`;
}

export function nodeLabel(n: TreeNode, watch: boolean): string {
  if (n.parent < 0) return "now";
  const label = `${n.action}  ${n.cost.toFixed(2)}`;
  return watch ? `${label}  H ${(n.entropy_after ?? 0).toFixed(2)}` : label;
}

function partsLines(p: CostParts, watch: boolean, indent = "  "): string[] {
  const lines = [
    `${indent}cdp distance ${p.cdp_distance}  task ${p.task}  cone steps ${p.cone_steps}`,
    `${indent}end depth ${p.end_depth}  caught ${p.caught}  value ${p.value.toFixed(3)}`,
  ];
  if (watch)
    lines.push(`${indent}watch steps ${p.watch_steps ?? 0}  entropy ${nats(p.entropy ?? 0)} nats${p.intercept ? "  intercept" : ""}`);
  return lines;
}

function observationLine(n: TreeNode): string {
  const seen = n.watched ? "watched: the seeker sees the hider, unseen" : "not watched";
  return `${seen} · entropy after ${(n.entropy_after ?? 0).toFixed(2)} nats`;
}

export function nodeText(n: TreeNode, names: string[], watch: boolean): string {
  const lines = [
    `depth ${n.depth}  action ${n.action}${n.chosen ? "  (chosen)" : ""}`,
    `seeker ${poseText(n.seeker)}`,
    `cost ${n.cost.toFixed(3)}`,
  ];
  if (n.parts) lines.push(...partsLines(n.parts, watch));
  if (watch) lines.push(observationLine(n));
  lines.push("predicted hider:");
  n.hider.forEach((h, i) => lines.push(`  ${(names[i] ?? String(i)).padEnd(18)} ${poseText(h)}`));
  return lines.join("\n");
}

// A node of the literal tree (an `open` answer): per strategy, the hider's predicted pose, whether
// the step into the node catches it, its best branch's parts through the node, that branch's cost
// and its next action; a strategy whose branch ended above the node says so. A node the bounded
// tree also has keeps its predicted observation (cdp-watch).
export function literalNodeText(n: SubtreeNode, names: string[], watch: boolean, bounded?: TreeNode): string {
  const below = n.children === 0 ? "nothing below" : `${n.children} actions below`;
  const lines = [
    `${n.path.length ? `path ${n.path.join(" ")}` : "the root"} · depth ${n.depth}${n.chosen ? " · on the chosen branch" : ""}`,
    `seeker ${poseText(n.seeker)} · ${below}`,
  ];
  if (watch && bounded) lines.push(observationLine(bounded));
  lines.push("per strategy: predicted hider, best branch through here:");
  n.strategies.forEach((s, i) => lines.push(...strategyLines(s, names[i] ?? String(i), watch)));
  return lines.join("\n");
}

function strategyLines(s: NodeStrategy | EndedStrategy, name: string, watch: boolean): string[] {
  if ("ended" in s) return [`  ${name.padEnd(18)} ended: caught above this node`];
  const head = `  ${name.padEnd(18)} hider ${poseText(s.hider)}${s.caught ? " · caught here" : ""} · cost ${s.cost.toFixed(3)} · next ${s.next ?? "-"}`;
  return [head, ...partsLines(s.best, watch, "      ")];
}
