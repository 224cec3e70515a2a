import { describe, expect, it } from "vitest";
import {
  CHECK_FAILED_NOTICE,
  DECLINED_MESSAGE,
  type ChoiceItem,
  type LikertItem,
  type Progress,
  type QuestionnaireItem,
  type TextItem,
  answerValue,
  checkAnswers,
  checkFailed,
  errorText,
  isProgress,
  isStudyError,
  likertPoints,
  missingMessage,
  paragraphs,
  participantFrom,
  participantPath,
  playStudyMode,
  playUrl,
  questionnaireAnswers,
  safeRedirect,
  studyUrl,
  trialLabel,
  viewFor,
} from "./study_flow";

const progress = (stage: Progress["stage"], extra: Partial<Progress> = {}): Progress => ({
  participant: "P17",
  stage,
  ...extra,
});

const effort: LikertItem = {
  id: "effort",
  kind: "likert",
  text: "How hard did you try to stay hidden?",
  scale: 7,
  labels: ["not at all", "very hard"],
  required: true,
};
const robot: ChoiceItem = { id: "robot", kind: "choice", text: "Did the robot seem to guess?", choices: ["yes", "no"] };
const comments: TextItem = { id: "comments", kind: "text", text: "Anything else?", required: false };
const items: QuestionnaireItem[] = [effort, robot, comments];

describe("paragraphs", () => {
  it("splits on blank lines and joins a paragraph's lines", () => {
    expect(paragraphs("First line\nstill first.\n\nSecond.\n   \n\nThird.")).toEqual([
      "First line still first.",
      "Second.",
      "Third.",
    ]);
  });
  it("takes Windows line ends and drops empty ones", () => {
    expect(paragraphs("\r\n\r\nOne.\r\n\r\nTwo.\r\n")).toEqual(["One.", "Two."]);
    expect(paragraphs("")).toEqual([]);
    expect(paragraphs(undefined)).toEqual([]);
    expect(paragraphs("  \n\n ")).toEqual([]);
  });
});

describe("the participant's ID and the addresses", () => {
  it("is read under the study's parameter, else under participant", () => {
    expect(participantFrom(new URLSearchParams("PROLIFIC_PID=abc&participant=x"), "PROLIFIC_PID")).toBe("abc");
    expect(participantFrom(new URLSearchParams("participant=x"), "PROLIFIC_PID")).toBe("x");
    expect(participantFrom(new URLSearchParams("participant=%20P7%20"), undefined)).toBe("P7");
    expect(participantFrom(new URLSearchParams("PROLIFIC_PID=&participant="), "PROLIFIC_PID")).toBeNull();
    expect(participantFrom(new URLSearchParams(""), "participant")).toBeNull();
  });
  it("percent-encodes the ID in the API's paths", () => {
    expect(participantPath("P17")).toBe("/api/study/participants/P17");
    expect(participantPath("a/b c?", "consent")).toBe("/api/study/participants/a%2Fb%20c%3F/consent");
  });
  it("builds the play page's address of a trial and the way back", () => {
    expect(playUrl("KQZPM", "P17")).toBe("/play/?room=KQZPM&study=1&participant=P17");
    expect(playUrl("KQZPM", "a&b=c")).toBe("/play/?room=KQZPM&study=1&participant=a%26b%3Dc");
    expect(studyUrl("a&b")).toBe("/study/?participant=a%26b");
    expect(studyUrl(null)).toBe("/study/");
  });
  it("round-trips an ID from the gate to the play page and back", () => {
    const pid = "José #5/ü";
    const play = new URL(playUrl("ROOM1", pid), "http://host");
    const mode = playStudyMode(play.searchParams);
    expect(mode?.participant).toBe(pid);
    const back = new URL(mode!.continueUrl, "http://host");
    expect(back.pathname).toBe("/study/");
    expect(participantFrom(back.searchParams, "PROLIFIC_PID")).toBe(pid);
  });
  it("is study mode on the play page only with study=1", () => {
    expect(playStudyMode(new URLSearchParams("room=ABCDE"))).toBeNull();
    expect(playStudyMode(new URLSearchParams("room=ABCDE&study=0&participant=P1"))).toBeNull();
    expect(playStudyMode(new URLSearchParams("room=ABCDE&study=1&participant=P1"))).toEqual({
      participant: "P1",
      continueUrl: "/study/?participant=P1",
    });
    expect(playStudyMode(new URLSearchParams("room=ABCDE&study=1"))).toEqual({
      participant: null,
      continueUrl: "/study/",
    });
  });
  it("follows only web addresses at the end", () => {
    expect(safeRedirect("https://app.prolific.com/submissions/complete?cc=C0DE42")).toBe(
      "https://app.prolific.com/submissions/complete?cc=C0DE42",
    );
    expect(safeRedirect("http://example.org/")).toBe("http://example.org/");
    expect(safeRedirect("javascript:alert(1)")).toBeNull();
    expect(safeRedirect("data:text/html,hi")).toBeNull();
    expect(safeRedirect("not a url")).toBeNull();
    expect(safeRedirect(undefined)).toBeNull();
    expect(safeRedirect("")).toBeNull();
  });
});

describe("what a stage shows", () => {
  it("consent: the title and the paragraphs", () => {
    const v = viewFor(progress("consent", { texts: { title: "Consent", body: "You may stop.\n\nData are kept." } }));
    expect(v).toEqual({ kind: "consent", title: "Consent", paragraphs: ["You may stop.", "Data are kept."] });
  });
  it("a stage without a title gets a plain one", () => {
    const v = viewFor(progress("debrief", { texts: { body: "Thanks." } }));
    expect(v).toEqual({ kind: "debrief", title: "Thank you", paragraphs: ["Thanks."] });
  });
  it("instructions: the notice only after a failed check", () => {
    const p = progress("instructions", { texts: { title: "How to play", body: "Hide." } });
    expect(viewFor(p)).toMatchObject({ kind: "instructions", notice: null, paragraphs: ["Hide."] });
    expect(viewFor(p, true)).toMatchObject({ kind: "instructions", notice: CHECK_FAILED_NOTICE });
    const failed = progress("instructions", { check: { questions: [], passed: false } });
    expect(viewFor(failed)).toMatchObject({ notice: CHECK_FAILED_NOTICE });
  });
  it("a check's answer fails when it says so or lands on the instructions", () => {
    expect(checkFailed(progress("instructions", { check: { questions: [], passed: false } }))).toBe(true);
    expect(checkFailed(progress("instructions"))).toBe(true);
    expect(checkFailed(progress("trial", { check: { questions: [], passed: true } }))).toBe(false);
    expect(checkFailed(progress("practice"))).toBe(false);
  });
  it("a trial not started is a Ready gate with its number", () => {
    const v = viewFor(
      progress("trial", { trial: { number: 3, of: 6, practice: false, room: null, status: "ready" } }),
    );
    expect(v).toMatchObject({ kind: "gate", stage: "trial", label: "Trial 3 of 6", action: "ready", room: null });
  });
  it("a practice trial says so", () => {
    const v = viewFor(progress("practice", { trial: { number: 1, of: 2, practice: true, status: "ready" } }));
    expect(v).toMatchObject({ kind: "gate", stage: "practice", label: "Practice trial 1 of 2", action: "ready" });
  });
  it("a trial being played goes back to its game", () => {
    const trial = { number: 2, of: 6, practice: false, room: "KQZPM", status: "playing" as const };
    expect(viewFor(progress("trial", { trial }))).toMatchObject({ action: "continue", room: "KQZPM" });
    // A room that is gone is made again: Ready, not Continue.
    expect(viewFor(progress("trial", { trial: { ...trial, room: null } }))).toMatchObject({ action: "ready" });
    expect(viewFor(progress("trial", { trial: { ...trial, status: "ready" } }))).toMatchObject({ action: "ready" });
  });
  it("a trial stage without its trial asks for a reload", () => {
    expect(viewFor(progress("trial")).kind).toBe("broken");
  });
  it("trialLabel", () => {
    expect(trialLabel({ number: 1, of: 1, practice: true, status: "ready" })).toBe("Practice trial 1 of 1");
  });
  it("check and questionnaire carry their questions", () => {
    const questions = [{ question: "Where do you go?", choices: ["A spot", "Anywhere"] }];
    expect(viewFor(progress("check", { check: { questions, passed: null } }))).toMatchObject({
      kind: "check",
      questions,
    });
    expect(viewFor(progress("check"))).toMatchObject({ kind: "check", questions: [] });
    expect(viewFor(progress("questionnaire", { questionnaire: items }))).toMatchObject({
      kind: "questionnaire",
      items,
    });
  });
  it("done: the code, and the redirect when it is a web address", () => {
    const done = viewFor(progress("done", { completion: { code: "C0DE42", redirect: "https://x.org/?cc=C0DE42" } }));
    expect(done).toMatchObject({ kind: "done", code: "C0DE42", redirect: "https://x.org/?cc=C0DE42" });
    expect(viewFor(progress("done", { completion: { code: "C0DE42" } }))).toMatchObject({
      code: "C0DE42",
      redirect: null,
    });
    expect(viewFor(progress("done", { completion: { redirect: "javascript:void 0" } }))).toMatchObject({
      code: null,
      redirect: null,
    });
    expect(viewFor(progress("done"))).toMatchObject({ code: null, redirect: null });
  });
  it("declined: the closing sentence and nothing of the server's", () => {
    const v = viewFor(progress("declined", { texts: { title: "ignored", body: "ignored" } }));
    expect(v).toEqual({ kind: "declined", message: DECLINED_MESSAGE });
  });
  it("a view holds nothing the progress does not give it", () => {
    // The progress of docs/study.md: every string a view could print is one of its texts.
    const p: Progress = {
      participant: "P17",
      stage: "trial",
      texts: { title: "Trial", body: "Go to the spot." },
      trial: { number: 3, of: 6, practice: false, room: "KQZPM", status: "ready" },
    };
    const seen = JSON.stringify(viewFor(p));
    for (const word of ["cdp", "distance", "random", "condition", "method", "seeker"]) expect(seen).not.toContain(word);
  });
});

describe("the comprehension check's answers", () => {
  const questions = [
    { question: "Q1", choices: ["a", "b"] },
    { question: "Q2", choices: ["a", "b", "c"] },
  ];
  it("are one index per question", () => {
    expect(checkAnswers(questions, [1, 2])).toEqual([1, 2]);
    expect(checkAnswers([], [])).toEqual([]);
  });
  it("are refused with a question unanswered or a choice out of range", () => {
    expect(checkAnswers(questions, [1])).toBeNull();
    expect(checkAnswers(questions, [1, undefined])).toBeNull();
    expect(checkAnswers(questions, [2, 0])).toBeNull();
    expect(checkAnswers(questions, [-1, 0])).toBeNull();
    expect(checkAnswers(questions, [0.5, 0])).toBeNull();
  });
});

describe("the questionnaire's answers", () => {
  it("likert values are integers within the scale", () => {
    expect(answerValue(effort, "1")).toBe(1);
    expect(answerValue(effort, "7")).toBe(7);
    expect(answerValue(effort, "0")).toBeUndefined();
    expect(answerValue(effort, "8")).toBeUndefined();
    expect(answerValue(effort, "2.5")).toBeUndefined();
    expect(answerValue(effort, "")).toBeUndefined();
    expect(answerValue(effort, undefined)).toBeUndefined();
  });
  it("choice values are one of the choices, text values trimmed text", () => {
    expect(answerValue(robot, "no")).toBe("no");
    expect(answerValue(robot, "maybe")).toBeUndefined();
    expect(answerValue(comments, "  fun  ")).toBe("fun");
    expect(answerValue(comments, "   ")).toBeUndefined();
  });
  it("are sent by id with their kinds' types", () => {
    const r = questionnaireAnswers(items, { effort: "5", robot: "yes", comments: "none" });
    expect(r).toEqual({ answers: { effort: 5, robot: "yes", comments: "none" }, missing: [] });
  });
  it("leave out blank optional items", () => {
    const r = questionnaireAnswers(items, { effort: "5", robot: "yes", comments: "" });
    expect(r).toEqual({ answers: { effort: 5, robot: "yes" }, missing: [] });
  });
  it("name the required items still to answer, required by default", () => {
    const r = questionnaireAnswers(items, { robot: "maybe" });
    expect(r.missing.map((i) => i.id)).toEqual(["effort", "robot"]);
    expect(r.answers).toEqual({});
    expect(missingMessage(items, r.missing)).toBe(
      'Please answer question 1: "How hard did you try to stay hidden?" (and 1 more).',
    );
    expect(missingMessage(items, [robot])).toBe('Please answer question 2: "Did the robot seem to guess?".');
    expect(missingMessage(items, [])).toBe("");
  });
  it("a required text item needs some text", () => {
    const text: TextItem = { id: "why", kind: "text", text: "Why?" };
    expect(questionnaireAnswers([text], { why: " " }).missing).toEqual([text]);
    expect(questionnaireAnswers([text], { why: "because" }).answers).toEqual({ why: "because" });
  });
  it("a long item is named by the start of its text", () => {
    const long: TextItem = { id: "long", kind: "text", text: "x".repeat(200) };
    const message = missingMessage([long], [long]);
    expect(message.length).toBeLessThan(120);
    expect(message).toContain("...");
  });
  it("a likert scale has its labels at its ends", () => {
    const points = likertPoints({ ...effort, scale: 5 });
    expect(points.map((p) => p.value)).toEqual([1, 2, 3, 4, 5]);
    expect(points.map((p) => p.label)).toEqual(["not at all", "", "", "", "very hard"]);
  });
});

describe("the server's answers", () => {
  it("a progress has a participant and a known stage", () => {
    expect(isProgress({ participant: "P1", stage: "consent" })).toBe(true);
    expect(isProgress({ participant: "P1", stage: "lunch" })).toBe(false);
    expect(isProgress({ type: "error", code: "wrong_stage", message: "no" })).toBe(false);
    expect(isProgress(null)).toBe(false);
  });
  it("an error shows the server's message, anything else a sentence of the page's", () => {
    const err = { type: "error", code: "wrong_stage", message: "The consent was already given." };
    expect(isStudyError(err)).toBe(true);
    expect(errorText(400, err)).toBe("The consent was already given.");
    expect(errorText(404, null)).toBe("No study is running on this server.");
    expect(errorText(500, { secret: "cdp" })).toBe("The server could not answer (500). Please try again.");
  });
});
