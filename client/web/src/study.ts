// The participant's page of a study (docs/study.md, "The participant's flow"): it asks the server
// for the participant's stage and shows it, and each button sends the stage's step and shows the
// stage the server answers with. The server keeps the progress, so a reload shows the same stage;
// the page keeps nothing but what is on screen.
//
// What it prints is the study's texts and questions, the trial's number and its own sentences;
// never anything else of the server's answers, which could name a condition.

import "./style.css";
import {
  type CheckQuestion,
  type LikertItem,
  type Progress,
  type QuestionnaireItem,
  type StudyInfo,
  type StudyView,
  checkAnswers,
  checkFailed,
  errorText,
  isProgress,
  isRequired,
  isStudyError,
  likertPoints,
  missingMessage,
  participantFrom,
  participantPath,
  playUrl,
  questionnaireAnswers,
  viewFor,
} from "./study_flow";

const REDIRECT_DELAY_MS = 3000;

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const main = $<HTMLElement>("study");
const errorLine = $<HTMLParagraphElement>("study-error");

let pid = "";
let redirectTimer: number | undefined;

const showError = (text: string) => (errorLine.textContent = text);

// An element with its attributes and children; text children are text, never markup.
function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Record<string, string> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  e.append(...children);
  return e;
}

const button = (id: string, text: string, onClick: () => void, kind = "") => {
  const b = el("button", { id, type: "button", class: kind });
  b.textContent = text;
  b.addEventListener("click", onClick);
  return b;
};

const texts = (paragraphs: string[]) => paragraphs.map((p) => el("p", {}, p));

// A page without a stage: no study, no ID, no server.
function showMessage(stage: string, title: string, text: string): void {
  main.dataset.stage = stage;
  main.replaceChildren(el("section", { class: "card study-card" }, el("h2", {}, title), el("p", {}, text)));
}

// GET (no body) or POST (a body) to the study's API. The progress, or null with the error shown.
async function api(path: string, body?: unknown): Promise<Progress | null> {
  let res: Response;
  try {
    res =
      body === undefined
        ? await fetch(path, { cache: "no-store" })
        : await fetch(path, {
            method: "POST",
            headers: { "Content-Type": "application/json" },
            body: JSON.stringify(body),
          });
  } catch {
    showError("The server could not be reached. Please check your connection and try again.");
    return null;
  }
  let json: unknown = null;
  try {
    json = await res.json();
  } catch {
    // not JSON: said below in the page's own words
  }
  if (res.ok && isProgress(json)) {
    showError("");
    return json;
  }
  showError(res.ok ? "The server's answer could not be read. Please reload the page." : errorText(res.status, json));
  // A step out of turn (another tab moved on, or a trial ended meanwhile): show where they are.
  if (isStudyError(json) && json.code === "wrong_stage" && body !== undefined) {
    const now = await api(participantPath(pid));
    if (now) {
      render(now);
      showError(json.message);
    }
  }
  return null;
}

// Sends a stage's step with the stage's buttons held down, so that a double click sends it once.
async function step(action: string, body: unknown): Promise<Progress | null> {
  const controls = main.querySelectorAll<HTMLButtonElement | HTMLInputElement | HTMLTextAreaElement>(
    "button, input, textarea",
  );
  const wasDisabled = Array.from(controls, (c) => c.disabled);
  controls.forEach((c) => (c.disabled = true));
  const answer = await api(participantPath(pid, action), body);
  // The stage stays on screen after a refusal, usable as it was.
  if (!answer) controls.forEach((c, i) => (c.disabled = wasDisabled[i]));
  return answer;
}

async function load(): Promise<void> {
  const progress = await api(participantPath(pid));
  if (progress) render(progress);
  else if (main.dataset.stage === "loading")
    showMessage("unavailable", "The study could not be loaded", "Please reload the page in a moment.");
}

function render(progress: Progress, checkFailedNow = false): void {
  const view = viewFor(progress, checkFailedNow);
  const stageChanged = main.dataset.stage !== progress.stage;
  main.dataset.stage = progress.stage;
  main.replaceChildren(card(view));
  if (stageChanged) window.scrollTo(0, 0);
}

function card(view: StudyView): HTMLElement {
  const section = el("section", { class: `card study-card study-${view.kind}` });
  switch (view.kind) {
    case "consent":
      section.append(
        el("h2", {}, view.title),
        ...texts(view.paragraphs),
        el(
          "p",
          { class: "study-actions" },
          button("consent-agree", "I agree", () => void agree(true)),
          button("consent-decline", "I do not agree", () => void agree(false), "secondary"),
        ),
      );
      break;
    case "instructions": {
      if (view.notice)
        section.append(el("p", { class: "study-notice", id: "check-notice", role: "alert" }, view.notice));
      const keys = $<HTMLTemplateElement>("keys-template").content.cloneNode(true);
      section.append(
        el("h2", {}, view.title),
        ...texts(view.paragraphs),
        keys,
        el(
          "p",
          { class: "study-actions" },
          button("instructions-continue", "Continue", () => void stepThen("instructions", {})),
        ),
      );
      break;
    }
    case "gate": {
      const room = view.room;
      const go =
        view.action === "continue" && room
          ? button("trial-continue", "Continue the game", () => location.assign(playUrl(room, pid)))
          : button("trial-ready", "Ready", () => void ready());
      section.append(
        el("h2", { class: "study-trial-label" }, view.label),
        ...texts(view.paragraphs),
        el(
          "p",
          { class: "hint" },
          view.action === "continue"
            ? "Your game is still on. Continue it where you left off."
            : "When you are ready, the game opens. It ends when the robot catches you or the steps run out.",
        ),
        el("p", { class: "study-actions" }, go),
      );
      break;
    }
    case "check":
      section.append(el("h2", {}, view.title), ...texts(view.paragraphs), checkForm(view.questions));
      break;
    case "questionnaire":
      section.append(el("h2", {}, view.title), ...texts(view.paragraphs), questionnaireForm(view.items));
      break;
    case "debrief":
      section.append(
        el("h2", {}, view.title),
        ...texts(view.paragraphs),
        el("p", { class: "study-actions" }, button("debrief-finish", "Finish", () => void stepThen("debrief", {}))),
      );
      break;
    case "done":
      section.append(el("h2", {}, view.title), ...texts(view.paragraphs), ...completion(view.code, view.redirect));
      break;
    case "declined":
      section.append(el("p", { class: "study-closing" }, view.message));
      break;
    case "broken":
      section.append(el("p", {}, view.message));
      break;
  }
  return section;
}

async function stepThen(action: string, body: unknown): Promise<void> {
  const answer = await step(action, body);
  if (answer) render(answer);
}

async function agree(yes: boolean): Promise<void> {
  await stepThen("consent", { agree: yes });
}

// Ready makes the trial's room (or a new one, when its room is gone) and opens the game in it.
async function ready(): Promise<void> {
  const answer = await step("trial", {});
  if (!answer) return;
  const room = answer.trial?.room;
  if (room && (answer.stage === "trial" || answer.stage === "practice")) {
    location.assign(playUrl(room, pid));
    return;
  }
  render(answer);
  if (answer.stage === "trial" || answer.stage === "practice")
    showError("The game could not be opened. Please press Ready again.");
}

function radio(name: string, value: string, id: string, text: string): HTMLLabelElement {
  const input = el("input", { type: "radio", name, value, id });
  return el("label", { class: "check", for: id }, input, text);
}

function checkForm(questions: CheckQuestion[]): HTMLFormElement {
  const form = el("form", { class: "study-form", novalidate: "" });
  questions.forEach((q, i) => {
    form.append(
      el(
        "fieldset",
        { class: "study-question" },
        el("legend", {}, q.question),
        ...q.choices.map((c, j) => radio(`check-${i}`, String(j), `check-${i}-${j}`, c)),
      ),
    );
  });
  const submit = el("button", { id: "check-submit", type: "submit" }, "Submit");
  const hint = el("p", { class: "hint" });
  form.append(el("p", { class: "study-actions" }, submit), hint);
  const chosen = () =>
    questions.map((_, i) => {
      const c = form.querySelector<HTMLInputElement>(`input[name="check-${i}"]:checked`);
      return c ? Number(c.value) : undefined;
    });
  const update = () => {
    const ok = checkAnswers(questions, chosen()) !== null;
    submit.disabled = !ok;
    hint.textContent = ok ? "" : "Please answer every question.";
  };
  form.addEventListener("change", update);
  form.addEventListener("submit", (ev) => {
    ev.preventDefault();
    const answers = checkAnswers(questions, chosen());
    if (answers) void submitCheck(answers);
  });
  update();
  return form;
}

async function submitCheck(answers: number[]): Promise<void> {
  const answer = await step("check", { answers });
  if (answer) render(answer, checkFailed(answer));
}

function likert(item: LikertItem, name: string): HTMLElement {
  const points = likertPoints(item);
  const row = el("div", { class: "likert", role: "radiogroup" });
  const [low, high] = [points[0]?.label ?? "", points[points.length - 1]?.label ?? ""];
  row.append(el("span", { class: "likert-end" }, low));
  for (const p of points) {
    const id = `${name}-${p.value}`;
    const input = el("input", { type: "radio", name, value: String(p.value), id });
    input.setAttribute("aria-label", p.label ? `${p.value} (${p.label})` : String(p.value));
    row.append(el("label", { class: "likert-point", for: id }, input, String(p.value)));
  }
  row.append(el("span", { class: "likert-end" }, high));
  return row;
}

function questionnaireForm(items: QuestionnaireItem[]): HTMLFormElement {
  const form = el("form", { class: "study-form", novalidate: "" });
  // Each item's input is read back by its index: the items' ids are the study file's, not safe to
  // use as names or in selectors.
  const reads: Record<string, () => string | undefined> = {};
  items.forEach((item, i) => {
    const name = `item-${i}`;
    const legend = el("legend", {}, `${i + 1}. ${item.text}`);
    if (!isRequired(item)) legend.append(el("span", { class: "hint" }, " (optional)"));
    const set = el("fieldset", { class: `study-question study-${item.kind}` }, legend);
    switch (item.kind) {
      case "likert":
        set.append(likert(item, name));
        break;
      case "choice":
        set.append(...item.choices.map((c, j) => radio(name, c, `${name}-${j}`, c)));
        break;
      case "text":
        set.append(el("textarea", { name, id: name, rows: "4" }));
        break;
    }
    form.append(set);
    reads[item.id] =
      item.kind === "text"
        ? () => form.querySelector<HTMLTextAreaElement>(`textarea[name="${name}"]`)?.value
        : () => form.querySelector<HTMLInputElement>(`input[name="${name}"]:checked`)?.value;
  });
  const submit = el("button", { id: "questionnaire-submit", type: "submit" }, "Submit");
  const hint = el("p", { class: "hint", id: "questionnaire-missing" });
  form.append(el("p", { class: "study-actions" }, submit), hint);
  const read = () =>
    questionnaireAnswers(items, Object.fromEntries(Object.entries(reads).map(([id, get]) => [id, get()])));
  const update = () => {
    const { missing } = read();
    submit.disabled = missing.length > 0;
    hint.textContent = missingMessage(items, missing);
  };
  form.addEventListener("change", update);
  form.addEventListener("input", update);
  form.addEventListener("submit", (ev) => {
    ev.preventDefault();
    const { answers, missing } = read();
    if (missing.length === 0) void stepThen("questionnaire", { answers });
  });
  update();
  return form;
}

function completion(code: string | null, redirect: string | null): HTMLElement[] {
  const parts: HTMLElement[] = [];
  if (code) {
    const codeEl = el("code", { id: "completion-code", class: "completion-code" }, code);
    const status = el("span", { class: "hint", role: "status" });
    const copy = button("completion-copy", "Copy", () => void copyCode(codeEl, status), "secondary");
    parts.push(
      el("p", {}, "Your completion code:"),
      el("p", { class: "completion row" }, codeEl, copy, status),
    );
  }
  if (redirect) {
    const link = el("a", { href: redirect, class: "button", id: "completion-redirect" }, "Continue");
    parts.push(el("p", {}, "You will be taken on in a few seconds, or now with this link."), el("p", {}, link));
    window.clearTimeout(redirectTimer);
    redirectTimer = window.setTimeout(() => location.assign(redirect), REDIRECT_DELAY_MS);
  }
  if (!code && !redirect) parts.push(el("p", {}, "You have finished. You can close this page."));
  return parts;
}

async function copyCode(codeEl: HTMLElement, status: HTMLElement): Promise<void> {
  const text = codeEl.textContent ?? "";
  try {
    await navigator.clipboard.writeText(text);
    status.textContent = "Copied.";
    return;
  } catch {
    // The clipboard API needs a secure context (https or localhost); a study served on a LAN
    // address over http falls back to selecting the code.
  }
  const range = document.createRange();
  range.selectNodeContents(codeEl);
  const selection = window.getSelection();
  selection?.removeAllRanges();
  selection?.addRange(range);
  status.textContent = document.execCommand("copy") ? "Copied." : "Selected: press Ctrl+C (or Cmd+C) to copy.";
}

async function start(): Promise<void> {
  let res: Response;
  try {
    res = await fetch("/api/study", { cache: "no-store" });
  } catch {
    showMessage(
      "unavailable",
      "The study could not be loaded",
      "The server could not be reached. Please reload the page.",
    );
    return;
  }
  if (res.status === 404) {
    showMessage(
      "no_study",
      "No study is running",
      "There is no study on this server at the moment. Please check the link, or contact the researcher.",
    );
    return;
  }
  let info: StudyInfo | null = null;
  try {
    info = res.ok ? ((await res.json()) as StudyInfo) : null;
  } catch {
    info = null;
  }
  if (!info) {
    showMessage("unavailable", "The study could not be loaded", "Please reload the page in a moment.");
    return;
  }
  // The title only: the study's name is for the data.
  if (info.title) {
    $("study-title").textContent = info.title;
    document.title = info.title;
  }
  const id = participantFrom(new URLSearchParams(location.search), info.participant_param);
  if (!id) {
    showMessage(
      "no_participant",
      "No participant ID",
      "This link has no participant ID. Please open the link you were given exactly as it is, " +
        "or ask the researcher for yours.",
    );
    return;
  }
  pid = id;
  await load();
}

// Back from the game with the browser's back button, the page may come from the browser's cache
// as it was left: ask for the stage again.
window.addEventListener("pageshow", (ev) => {
  if (ev.persisted && pid) void load();
});

void start();
