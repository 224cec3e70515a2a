// The study page's logic without a page: the progress the server sends (docs/study.md, "The HTTP
// API of a study"), what each stage shows, the checks of the answers before they are sent, and
// the addresses between the study page and the play page. study.ts draws what this decides.
//
// The progress never names a condition or a seeker's method, and nothing here adds one: what a
// participant reads comes from the study's texts, the trial's number and the room's code.

export type Stage =
  | "consent"
  | "instructions"
  | "practice"
  | "check"
  | "trial"
  | "questionnaire"
  | "debrief"
  | "done"
  | "declined";

export const STAGES: readonly Stage[] = [
  "consent",
  "instructions",
  "practice",
  "check",
  "trial",
  "questionnaire",
  "debrief",
  "done",
  "declined",
];

// GET /api/study: what the page needs before it knows whose link it is. The study's `name` goes
// into the data, not onto the page: a researcher may well name a study after what it compares.
export interface StudyInfo {
  name: string;
  title?: string;
  participant_param?: string;
}

export interface StudyTexts {
  title?: string;
  body?: string;
}

export interface TrialProgress {
  number: number; // counted from 1, as the gate says it ("trial 3 of 6")
  of: number;
  practice: boolean;
  room?: string | null;
  status: "ready" | "playing";
}

export interface CheckQuestion {
  question: string;
  choices: string[];
}

export interface CheckProgress {
  questions: CheckQuestion[];
  passed: boolean | null;
}

interface ItemBase {
  id: string;
  text: string;
  required?: boolean; // true when absent, as in the study file
}

export interface LikertItem extends ItemBase {
  kind: "likert";
  scale: number;
  labels: string[]; // [low, high]
}

export interface ChoiceItem extends ItemBase {
  kind: "choice";
  choices: string[];
}

export interface TextItem extends ItemBase {
  kind: "text";
}

export type QuestionnaireItem = LikertItem | ChoiceItem | TextItem;

export interface Completion {
  code?: string;
  redirect?: string;
}

export interface Progress {
  participant: string;
  stage: Stage;
  texts?: StudyTexts;
  trial?: TrialProgress;
  check?: CheckProgress;
  questionnaire?: QuestionnaireItem[];
  completion?: Completion;
}

export interface StudyError {
  type: "error";
  code: string;
  message: string;
}

export function isStudyError(body: unknown): body is StudyError {
  return (
    typeof body === "object" &&
    body !== null &&
    (body as { type?: unknown }).type === "error" &&
    typeof (body as { message?: unknown }).message === "string"
  );
}

export function isProgress(body: unknown): body is Progress {
  if (typeof body !== "object" || body === null) return false;
  const p = body as { stage?: unknown; participant?: unknown };
  return typeof p.participant === "string" && STAGES.includes(p.stage as Stage);
}

// The study's texts are plain text with blank lines between paragraphs; a line break inside a
// paragraph is only where the file's line ended.
export function paragraphs(text: string | undefined): string[] {
  if (!text) return [];
  return text
    .replace(/\r\n?/g, "\n")
    .split(/\n[ \t]*\n/)
    .map((p) => p.replace(/\s*\n\s*/g, " ").trim())
    .filter((p) => p !== "");
}

// The participant's ID: under the study's own parameter (e.g. Prolific's PROLIFIC_PID), else under
// `participant`, which is what the play page's Continue link carries back.
export function participantFrom(search: URLSearchParams, studyParam: string | undefined): string | null {
  for (const name of [studyParam, "participant"]) {
    if (!name) continue;
    const value = search.get(name)?.trim();
    if (value) return value;
  }
  return null;
}

export function participantPath(pid: string, action?: string): string {
  const base = `/api/study/participants/${encodeURIComponent(pid)}`;
  return action ? `${base}/${action}` : base;
}

export function playUrl(room: string, pid: string): string {
  return `/play/?room=${encodeURIComponent(room)}&study=1&participant=${encodeURIComponent(pid)}`;
}

export function studyUrl(pid: string | null): string {
  return pid ? `/study/?participant=${encodeURIComponent(pid)}` : "/study/";
}

// The play page in a study: opened from a trial's gate with ?study=1. Its way out is back to the
// study page, never the lobby, which is the researcher's.
export interface PlayStudyMode {
  participant: string | null;
  continueUrl: string;
}

export function playStudyMode(search: URLSearchParams): PlayStudyMode | null {
  if (search.get("study") !== "1") return null;
  const participant = search.get("participant")?.trim() || null;
  return { participant, continueUrl: studyUrl(participant) };
}

// Only a web address is followed at the end: the redirect is the study file's, but a page that
// runs whatever URL it is handed (javascript:, data:) is one mistake away from running a script.
export function safeRedirect(url: string | undefined): string | null {
  if (!url) return null;
  try {
    const parsed = new URL(url);
    return parsed.protocol === "https:" || parsed.protocol === "http:" ? parsed.href : null;
  } catch {
    return null;
  }
}

export function trialLabel(trial: TrialProgress): string {
  return `${trial.practice ? "Practice trial" : "Trial"} ${trial.number} of ${trial.of}`;
}

// What a stage shows. `checkFailed`: the participant has just been sent back from the check.
export type StudyView =
  | { kind: "consent"; title: string; paragraphs: string[] }
  | { kind: "instructions"; title: string; paragraphs: string[]; notice: string | null }
  | {
      kind: "gate";
      stage: "practice" | "trial";
      title: string;
      label: string;
      paragraphs: string[];
      // "ready": make (or remake) the trial's room; "continue": its game is on, go back to it.
      action: "ready" | "continue";
      room: string | null;
    }
  | { kind: "check"; title: string; paragraphs: string[]; questions: CheckQuestion[] }
  | { kind: "questionnaire"; title: string; paragraphs: string[]; items: QuestionnaireItem[] }
  | { kind: "debrief"; title: string; paragraphs: string[] }
  | { kind: "done"; title: string; paragraphs: string[]; code: string | null; redirect: string | null }
  | { kind: "declined"; message: string }
  | { kind: "broken"; message: string };

export const CHECK_FAILED_NOTICE = "Some answers were not right; please read the instructions again.";
export const DECLINED_MESSAGE = "You chose not to take part. You can close this page.";

const DEFAULT_TITLES: Record<Stage, string> = {
  consent: "Consent",
  instructions: "Instructions",
  practice: "Practice",
  check: "A few questions",
  trial: "Trial",
  questionnaire: "Questionnaire",
  debrief: "Thank you",
  done: "Thank you",
  declined: "",
};

// A check answered with a return to the instructions failed, whatever else the answer holds.
export function checkFailed(answer: Progress): boolean {
  return answer.check?.passed === false || answer.stage === "instructions";
}

export function viewFor(progress: Progress, checkFailedNow = false): StudyView {
  const stage = progress.stage;
  const title = progress.texts?.title || DEFAULT_TITLES[stage];
  const text = paragraphs(progress.texts?.body);
  switch (stage) {
    case "consent":
      return { kind: "consent", title, paragraphs: text };
    case "instructions":
      return {
        kind: "instructions",
        title,
        paragraphs: text,
        notice: checkFailedNow || progress.check?.passed === false ? CHECK_FAILED_NOTICE : null,
      };
    case "practice":
    case "trial": {
      const trial = progress.trial;
      if (!trial) return { kind: "broken", message: "The trial could not be loaded; please reload the page." };
      const room = trial.room || null;
      return {
        kind: "gate",
        stage,
        title,
        label: trialLabel(trial),
        paragraphs: text,
        action: trial.status === "playing" && room ? "continue" : "ready",
        room,
      };
    }
    case "check":
      return { kind: "check", title, paragraphs: text, questions: progress.check?.questions ?? [] };
    case "questionnaire":
      return { kind: "questionnaire", title, paragraphs: text, items: progress.questionnaire ?? [] };
    case "debrief":
      return { kind: "debrief", title, paragraphs: text };
    case "done":
      return {
        kind: "done",
        title,
        paragraphs: text,
        code: progress.completion?.code || null,
        redirect: safeRedirect(progress.completion?.redirect),
      };
    case "declined":
      return { kind: "declined", message: DECLINED_MESSAGE };
  }
}

// The comprehension check's answers: one chosen index per question, all of them, or null.
export function checkAnswers(questions: CheckQuestion[], chosen: (number | undefined)[]): number[] | null {
  const answers: number[] = [];
  for (let i = 0; i < questions.length; i++) {
    const c = chosen[i];
    if (c === undefined || !Number.isInteger(c) || c < 0 || c >= questions[i].choices.length) return null;
    answers.push(c);
  }
  return answers;
}

export const isRequired = (item: QuestionnaireItem) => item.required !== false;

export type AnswerValue = number | string;

export interface QuestionnaireCheck {
  answers: Record<string, AnswerValue>;
  // The required items with no usable answer, in the questionnaire's order.
  missing: QuestionnaireItem[];
}

// The value an item's input holds, in the form the server takes: a likert item an integer from 1
// to its scale, a choice item one of its choices, a text item its text. Undefined when there is
// none (or it is not one of the item's).
export function answerValue(item: QuestionnaireItem, raw: string | undefined): AnswerValue | undefined {
  if (raw === undefined) return undefined;
  switch (item.kind) {
    case "likert": {
      if (!/^\d+$/.test(raw.trim())) return undefined;
      const n = Number(raw);
      return n >= 1 && n <= item.scale ? n : undefined;
    }
    case "choice":
      return item.choices.includes(raw) ? raw : undefined;
    case "text": {
      const text = raw.trim();
      return text === "" ? undefined : text;
    }
  }
}

// `raw`: each item's input by its id (the checked radio's value, the textarea's text). Items left
// blank are not sent; the required ones among them are named back.
export function questionnaireAnswers(
  items: QuestionnaireItem[],
  raw: Record<string, string | undefined>,
): QuestionnaireCheck {
  const answers: Record<string, AnswerValue> = {};
  const missing: QuestionnaireItem[] = [];
  for (const item of items) {
    const value = answerValue(item, raw[item.id]);
    if (value !== undefined) answers[item.id] = value;
    else if (isRequired(item)) missing.push(item);
  }
  return { answers, missing };
}

// The line under the questionnaire while a required item is unanswered. Items are named by their
// number and the start of their text: the ids are the data's, not the participant's.
export function missingMessage(items: QuestionnaireItem[], missing: QuestionnaireItem[]): string {
  if (missing.length === 0) return "";
  const first = missing[0];
  const text = first.text.length > 80 ? `${first.text.slice(0, 77).trimEnd()}...` : first.text;
  const more = missing.length > 1 ? ` (and ${missing.length - 1} more)` : "";
  return `Please answer question ${items.indexOf(first) + 1}: "${text}"${more}.`;
}

// The likert scale's points with the labels at its ends.
export function likertPoints(item: LikertItem): { value: number; label: string }[] {
  const scale = Number.isInteger(item.scale) && item.scale > 1 ? item.scale : 7;
  return Array.from({ length: scale }, (_, i) => ({
    value: i + 1,
    label: i === 0 ? (item.labels?.[0] ?? "") : i === scale - 1 ? (item.labels?.[1] ?? "") : "",
  }));
}

// What an unusable answer from the server tells the participant: the server's own message for its
// errors, else a plain sentence (never the body itself).
export function errorText(status: number, body: unknown): string {
  if (isStudyError(body)) return body.message;
  if (status === 404) return "No study is running on this server.";
  return `The server could not answer (${status}). Please try again.`;
}
