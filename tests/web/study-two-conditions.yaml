# The browser test's study (client/web/e2e/study.test.mjs): two conditions, one trial each, after
# one practice trial; short games (12 lock-step steps) so that a whole participant run takes
# seconds. docs/study.md describes every field. The condition names and methods must never reach
# the participant's pages: the test looks for them in everything the browser receives.
name: e2e-two-conditions
title: Hide and seek with a robot
seed: 7
participant_param: participant

conditions:
  - name: seeker-a
    method: cdp
    seeker:
      horizon: 3
  - name: seeker-b
    method: distance
    seeker:
      horizon: 3

maps: [small-dense-room]
trials_per_condition: 1
counterbalance: latin_square
blocked: true

practice:
  map: crossroad
  method: random
  trials: 1

step_limit: 12
step_period_ms: 0
show_map: true

texts:
  consent: |
    This is a short test of the study pages. You will play a few very short games, then answer
    three questions.

    Do you agree to take part?
  instructions: |
    You are the hider. Each game asks you to reach a hiding spot while a robot looks for you.

    Each key press is one step: W goes forward, A and D sideways, Q and E half left and right, S
    back, and Space stays. Holding a key repeats the step.

    If the robot lands on your cell, you are caught. If you keep away from it for 12 steps, you
    have escaped.
  debrief: |
    Thank you for taking part in this test run.

comprehension:
  - question: What does one key press do?
    choices: [It moves me one step, It moves me until I let go, It turns me around]
    answer: 0

questionnaire:
  - id: effort
    kind: likert
    text: How hard did you try to reach your hiding spot?
    scale: 5
    labels: [not at all, as hard as I could]
  - id: style
    kind: choice
    text: Which best describes how you played?
    choices: [I went straight to the spot, I waited and watched, I ran from the robot]
  - id: comments
    kind: text
    text: Anything else you want to tell us?
    required: false

completion:
  code: E2E-DONE
