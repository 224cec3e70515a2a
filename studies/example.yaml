# An example study: the paper's comparison (the CDP seeker against its two baselines) with people
# as hiders, on the paper's small dense room. Each participant plays two trials under each
# seeker, in an order from a balanced Latin square, after one practice trial against the random
# seeker. docs/study.md describes every field.
name: cdp-vs-baselines-pilot
title: Hide and seek with a robot
seed: 20261217
participant_param: participant

conditions:
  - name: cdp           # the paper's method (section III)
    method: cdp
  - name: baseline-1    # random exploration + Bayes
    method: random
  - name: baseline-2    # RHP on distance only + Bayes
    method: distance

maps: [small-dense-room]
trials_per_condition: 2
counterbalance: latin_square
blocked: true

practice:
  map: crossroad
  method: random
  trials: 1

step_limit: 100
step_period_ms: 0
show_map: true

texts:
  consent: |
    This study is about how people play hide-and-seek against a robot in a video game. You will
    play a few short games in your browser, then answer a few questions. It takes about 15
    minutes.

    We record your moves and your answers, with the ID you came with and nothing else about you.
    You may stop at any time by closing the page.

    Do you agree to take part?
  instructions: |
    You are the hider. Each game asks you to reach a hiding spot, named at the top of the page
    and marked on the plan, while a robot looks for you. You see only what is in front of you.

    Each key press is one step: W goes forward, A and D sideways, Q and E half left and right, S
    back, and Space stays. Holding a key repeats the step. The robot moves when you do.

    If the robot lands on your cell, you are caught. If you keep away from it for 100 steps, you
    have escaped.
  debrief: |
    Thank you for playing. The robot in some of your games tried to steer you towards places where
    your next move would tell it where you were going; in others it searched at random or simply
    chased you. We compare how soon each kind of robot caught you.

comprehension:
  - question: What does one key press do?
    choices: [It moves me one step, It moves me until I let go, It turns me around]
    answer: 0
  - question: When are you caught?
    choices: [When the robot sees me, When the robot lands on my cell, After 100 steps]
    answer: 1

questionnaire:
  - id: effort
    kind: likert
    text: How hard did you try to reach your hiding spot without being caught?
    scale: 7
    labels: [not at all, as hard as I could]
  - id: robot_predictable
    kind: likert
    text: How well could you tell where the robot would go next?
    scale: 7
    labels: [not at all, very well]
  - id: strategy
    kind: choice
    text: Which best describes how you played?
    choices: [I went straight to the spot, I waited until the robot was gone, I ran from the robot whenever I saw it]
  - id: comments
    kind: text
    text: Anything else you want to tell us?
    required: false

completion:
  code: CDP-PILOT-7Q2
