#!/usr/bin/env bash
# Tests of the cdp-sim command line as a user meets it: exit codes, messages, outputs.
#
#   cli_test.sh CASE CDP_SIM MAPS_DIR
#
# CASE is one of the cases below, or "all". Prints what failed and exits 1 if anything did.
# Every run of cdp-sim gets --maps-dir MAPS_DIR, so the test does not depend on where the
# binary was built or on $CDP_MAPS_DIR.
set -u

if [ $# -ne 3 ]; then
  echo "usage: $0 CASE CDP_SIM MAPS_DIR" >&2
  exit 2
fi
case_name=$1
sim=$2
maps=$3
paper_maps="small-dense-room medium-dense-room large-sparse-room crossroad"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/cdp-cli-test.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT

failures=0
fail() {
  echo "FAIL [$current]: $*" >&2
  failures=$((failures + 1))
}

# run ARGS...: runs cdp-sim; leaves the exit code in $rc, the output in $tmp/out and $tmp/err.
run() {
  "$sim" --maps-dir "$maps" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
}

# expect_rc N: the last run exited with N (shows the command's stderr when not).
expect_rc() {
  if [ "$rc" -ne "$1" ]; then
    fail "exit code $rc, expected $1; stderr: $(cat "$tmp/err")"
  fi
}

# expect_in FILE TEXT: FILE contains TEXT (fixed string).
expect_in() {
  if ! grep -F -q -e "$2" "$1"; then
    fail "$(basename "$1") lacks '$2'; it reads: $(head -c 2000 "$1")"
  fi
}

# expect_match FILE REGEX: a line of FILE matches the extended regular expression REGEX.
expect_match() {
  if ! grep -E -q -e "$2" "$1"; then
    fail "$(basename "$1") has no line matching '$2'; it reads: $(head -c 2000 "$1")"
  fi
}

# expect_png FILE: FILE exists, is not empty and starts with the PNG signature.
expect_png() {
  local sig
  if [ ! -s "$1" ]; then
    fail "no picture $1"
    return
  fi
  sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
  [ "$sig" = "89504e470d0a1a0a" ] || fail "$1 does not start with the PNG signature: $sig"
}

# A map with an unknown symbol: line 9 is `  #.Q.#`, the Q at column 5.
write_bad_map() {
  cat >"$1" <<'EOF'
name: bad
legend:
  ".": floor
  "#": wall
  "h": {spawn: hider}
  "s": {spawn: seeker}
grid: |
  #####
  #.Q.#
  #h.s#
  #####
hiding_spots:
  - {name: corner, cell: [1, 1]}
EOF
}

case_validate_shipped() {
  local n=0 f
  for f in "$maps"/*.yaml; do
    [ -e "$f" ] || continue
    n=$((n + 1))
    run validate "$f"
    expect_rc 0
    expect_in "$tmp/out" "$f: ok"
  done
  if [ "$n" -lt 4 ]; then fail "only $n map files in $maps"; fi
  # All at once, as a user would check the folder.
  run validate "$maps"/*.yaml
  expect_rc 0
}

case_validate_bad() {
  local bad="$tmp/bad.yaml"
  write_bad_map "$bad"
  run validate "$bad"
  expect_rc 1
  expect_in "$tmp/err" "$bad:9:5: unknown symbol 'Q'"
  # A second kind of problem, placed at the hiding spot's cell: `  - {name: corner, cell: [0, 1]}`.
  sed -e 's/#\.Q\.#/#...#/' -e 's/\[1, 1\]/[0, 1]/' -e 's/^name: bad$/name: wall/' \
    "$bad" >"$tmp/wall.yaml"
  run validate "$tmp/wall.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/wall.yaml:13:26: hiding spot 'corner' at [0, 1] is on a wall"
  # One bad file among good ones fails the run, and the good ones are still confirmed.
  run validate "$maps/small-dense-room.yaml" "$bad"
  expect_rc 1
  expect_in "$tmp/out" "small-dense-room.yaml: ok"
  expect_in "$tmp/err" "$bad:9:5:"
  # A file that does not exist.
  run validate "$tmp/missing.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/missing.yaml: cannot open the file"
}

case_maps() {
  local m
  run maps
  expect_rc 0
  for m in $paper_maps; do
    if ! grep -q "^$m " "$tmp/out"; then
      fail "maps does not list $m; it prints: $(cat "$tmp/out")"
    fi
  done
}

case_render() {
  local png="$tmp/T.png" sig
  run render --map small-dense-room --out "$png"
  expect_rc 0
  if [ ! -s "$png" ]; then
    fail "render wrote no $png"
    return
  fi
  sig=$(od -An -tx1 -N8 "$png" | tr -d ' \n')
  if [ "$sig" != "89504e470d0a1a0a" ]; then
    fail "$png does not start with the PNG signature: $sig"
  fi
  # By path too, and an unwritable output named in the error.
  run render --map "$maps/crossroad.yaml" --out "$tmp/c.png"
  expect_rc 0
  [ -s "$tmp/c.png" ] || fail "render by path wrote no $tmp/c.png"
  run render --map small-dense-room --out "$tmp/no-such-folder/T.png"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/no-such-folder/T.png"
}

case_play_deterministic() {
  run play --map small-dense-room --strategy 2 --seed 7
  expect_rc 0
  cp "$tmp/out" "$tmp/first"
  run play --map small-dense-room --strategy 2 --seed 7
  expect_rc 0
  if ! cmp -s "$tmp/first" "$tmp/out"; then fail "two runs with seed 7 print different games"; fi
  if [ ! -s "$tmp/first" ]; then fail "play printed nothing"; fi
  expect_in "$tmp/first" "seed 7"
  # The outcome may be followed by more about the game ("; ...").
  local outcome='^(caught at step [0-9]+|escaped: not caught in [0-9]+ steps)(;|$)'
  if ! tail -n 1 "$tmp/first" | grep -E -q "$outcome"; then
    fail "the last line is not an outcome: $(tail -n 1 "$tmp/first")"
  fi
}

case_play_seed_matters() {
  local seed differs=0
  run play --map small-dense-room --strategy 2 --seed 7
  expect_rc 0
  cp "$tmp/out" "$tmp/seven"
  for seed in 8 9 10 11; do
    run play --map small-dense-room --strategy 2 --seed "$seed"
    expect_rc 0
    # The header names the seed, so compare the games without it.
    tail -n +2 "$tmp/seven" >"$tmp/a"
    tail -n +2 "$tmp/out" >"$tmp/b"
    if ! cmp -s "$tmp/a" "$tmp/b"; then differs=1; fi
  done
  if [ "$differs" -ne 1 ]; then fail "seeds 7 to 11 all play the same game"; fi
}

case_play_bad_strategy() {
  run play --map small-dense-room --strategy nosuchspot
  expect_rc 1
  expect_in "$tmp/err" "nosuchspot"
  expect_in "$tmp/err" "the strategies are"
  expect_in "$tmp/err" "0 behind-cabinet"
  expect_in "$tmp/err" "5 behind-boxes"
  # An index past the last strategy is no strategy either.
  run play --map small-dense-room --strategy 6
  expect_rc 1
  expect_in "$tmp/err" "the strategies are"
}

case_play_bad_map() {
  local m
  run play --map nosuchmap
  expect_rc 1
  expect_in "$tmp/err" "nosuchmap"
  for m in $paper_maps; do expect_in "$tmp/err" "$m"; done
}

# A ROS map_server map in DIR: NAME.yaml and NAME.pgm, a binary PGM with a map_saver comment of
# W x H pixels of 0.05 m: a free room (254) inside a one-pixel occupied wall (0), or all unknown
# grey (205) with FILL=unknown.
write_ros_map() {
  local dir=$1 name=$2 w=$3 h=$4 fill=${5:-room} r
  {
    printf 'P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n%d %d\n255\n' "$w" "$h"
    for ((r = 0; r < h; r++)); do
      if [ "$fill" = unknown ]; then
        printf '\315%.0s' $(seq "$w")
      elif [ "$r" -eq 0 ] || [ "$r" -eq $((h - 1)) ]; then
        printf '\000%.0s' $(seq "$w")
      else
        printf '\000'
        printf '\376%.0s' $(seq $((w - 2)))
        printf '\000'
      fi
    done
  } >"$dir/$name.pgm"
  printf 'image: %s.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' \
    "$name" >"$dir/$name.yaml"
}

case_import_ros() {
  mkdir -p "$tmp/ros" "$tmp/maps"
  # 5 m x 4 m: 20 x 16 cells of 0.25 m, the outer ring holding the wall pixels, so 18 x 14 free
  # cells, cropped with a wall around them to 16 x 20 (rows x columns).
  write_ros_map "$tmp/ros" lab 100 80
  run import-ros "$tmp/ros/lab.yaml" --cell 0.25 --out "$tmp/maps/lab-room.yaml"
  expect_rc 0
  expect_in "$tmp/out" "100 x 80 pixels of 0.05 m, mode trinary"
  expect_in "$tmp/out" "wrote $tmp/maps/lab-room.yaml: 16x20 cells of 0.25 m"
  expect_in "$tmp/out" "hiding spots (by occlusion):"
  if [ ! -s "$tmp/maps/lab-room.yaml" ]; then
    fail "import-ros wrote no map"
    return
  fi
  expect_in "$tmp/maps/lab-room.yaml" "name: lab-room"
  local spots
  spots=$(grep -c '^  - name: ' "$tmp/maps/lab-room.yaml")
  [ "$spots" -eq 7 ] || fail "$spots hiding spots written, 7 expected"
  run validate "$tmp/maps/lab-room.yaml"
  expect_rc 0
  expect_in "$tmp/out" "lab-room.yaml: ok (16x20, 252 playable cells, 7 hiding spots)"
  run import-ros "$tmp/ros/lab.yaml" --cell 0.25 --spots 6 --out "$tmp/maps/six.yaml"
  expect_rc 0
  spots=$(grep -c '^  - name: ' "$tmp/maps/six.yaml")
  [ "$spots" -eq 6 ] || fail "--spots 6 wrote $spots spots"
  # The ROS yaml itself is a map for every command, imported with the defaults: 0.3 m cells, so
  # 17 x 14 over the image, 15 x 12 free inside the walled ring, 17 x 14 again with the new wall.
  run play --map "$tmp/ros/lab.yaml" --strategy 0 --seed 3 --quiet
  expect_rc 0
  run render --map "$tmp/ros/lab.yaml" --out "$tmp/lab.png"
  expect_rc 0
  [ -s "$tmp/lab.png" ] || fail "render of a ROS yaml wrote no picture"
  "$sim" --maps-dir "$tmp/ros" maps >"$tmp/out" 2>"$tmp/err"
  rc=$?
  expect_rc 0
  expect_in "$tmp/out" "lab  14x17 cells, 180 playable"
}

case_import_ros_errors() {
  mkdir -p "$tmp/ros" "$tmp/maps"
  write_ros_map "$tmp/ros" lab 100 80
  # No image.
  sed 's/^image: .*/image: gone.pgm/' "$tmp/ros/lab.yaml" >"$tmp/ros/gone.yaml"
  run import-ros "$tmp/ros/gone.yaml" --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/ros/gone.yaml:1:8: image '$tmp/ros/gone.pgm' does not exist"
  # A field missing, thresholds out of order.
  grep -v '^resolution:' "$tmp/ros/lab.yaml" >"$tmp/ros/nores.yaml"
  run import-ros "$tmp/ros/nores.yaml" --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/ros/nores.yaml:1:1: missing required field 'resolution'"
  sed 's/^free_thresh: .*/free_thresh: 0.8/' "$tmp/ros/lab.yaml" >"$tmp/ros/order.yaml"
  run import-ros "$tmp/ros/order.yaml" --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/ros/order.yaml:6:14: thresholds out of order: free_thresh (0.8) must be below occupied_thresh (0.65)"
  # Nothing playable.
  write_ros_map "$tmp/ros" fog 60 60 unknown
  run import-ros "$tmp/ros/fog.yaml" --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/ros/fog.yaml: no playable area"
  # Bad options: a name that is no map name, a malformed point, one in the wall, cells below a pixel.
  run import-ros "$tmp/ros/lab.yaml" --out "$tmp/maps/Lab_Room.yaml"
  expect_rc 1
  expect_in "$tmp/err" "must be lowercase letters, digits and '-'"
  run import-ros "$tmp/ros/lab.yaml" --keep-around 1.5 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "--keep-around '1.5': expected X,Y in metres"
  run import-ros "$tmp/ros/lab.yaml" --crop 0,0,3 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "--crop '0,0,3': expected X0,Y0,X1,Y1 in metres"
  run import-ros "$tmp/ros/lab.yaml" --crop 3,0,1,2 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "with X0 < X1 and Y0 < Y1"
  run import-ros "$tmp/ros/lab.yaml" --crop 50,50,60,60 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "holds no pixel of the map"
  # An absolute image path from another machine: the image beside the yaml, with a warning.
  sed 's|^image: .*|image: /home/someone/maps/lab.pgm|' "$tmp/ros/lab.yaml" >"$tmp/ros/moved.yaml"
  run import-ros "$tmp/ros/moved.yaml" --cell 0.25 --out "$tmp/maps/moved.yaml"
  expect_rc 0
  expect_in "$tmp/err" "warning: $tmp/ros/moved.yaml: image '/home/someone/maps/lab.pgm' does not exist here"
  run import-ros "$tmp/ros/lab.yaml" --keep-around=-0.99,-1.99 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "the point (-0.99, -1.99) is in a blocked game cell"
  run import-ros "$tmp/ros/lab.yaml" --cell 0.01 --out "$tmp/maps/x.yaml"
  expect_rc 1
  expect_in "$tmp/err" "must be at least the map's resolution (0.05 m)"
  [ ! -e "$tmp/maps/x.yaml" ] || fail "a failed import wrote $tmp/maps/x.yaml"
  # A broken ROS yaml among the maps is named by the command that lists them; the good one is listed.
  "$sim" --maps-dir "$tmp/ros" maps >"$tmp/out" 2>"$tmp/err"
  rc=$?
  expect_rc 1
  expect_in "$tmp/out" "lab  14x17 cells, 180 playable"
  expect_in "$tmp/err" "gone.yaml:1:8: image"
}

# A small sweep: two grid columns, one variant, so four cells on one map.
sweep_flags=(--maps small-dense-room --grid "angle=90,180" --vary cone-penalty=0 --episodes 3 --jobs 2)

case_sweep_shards_join() {
  local c lines_a lines_s
  run sweep "${sweep_flags[@]}" --out "$tmp/A"
  expect_rc 0
  expect_in "$tmp/out" "cells where the 95% interval of CDP minus Baseline 2"
  expect_in "$tmp/out" "small-dense-room: "
  expect_in "$tmp/out" "(4 cells)"
  run sweep "${sweep_flags[@]}" --shard 1/2 --out "$tmp/S1"
  expect_rc 0
  run sweep "${sweep_flags[@]}" --shard 2/2 --out "$tmp/S2"
  expect_rc 0
  run sweep "${sweep_flags[@]}" --merge "$tmp/S1" "$tmp/S2" --out "$tmp/M"
  expect_rc 0
  expect_in "$tmp/out" "cells where the 95% interval of CDP minus Baseline 2"
  expect_in "$tmp/err" "merged 2 folders"
  if ! cmp -s "$tmp/A/sweep.csv" "$tmp/M/sweep.csv"; then
    fail "the joined shards' sweep.csv differs from the whole run's: $(diff "$tmp/A/sweep.csv" "$tmp/M/sweep.csv" | head -20)"
  fi
  # The header and one line per cell on the one map.
  lines_a=$(wc -l <"$tmp/A/sweep.csv")
  [ "$lines_a" -eq 5 ] || fail "sweep.csv has $lines_a lines, 5 expected"
  cmp -s "$tmp/A/cells.json" "$tmp/M/cells.json" || fail "the joined cells.json differs from the whole run's"
  for c in 0 1 2 3; do
    if [ ! -s "$tmp/A/cells/$c/episodes.csv" ] || [ ! -s "$tmp/M/cells/$c/episodes.csv" ]; then
      fail "no cells/$c/episodes.csv"
      continue
    fi
    # Every column but planning_ms, the last, which is wall-clock.
    cut -d, -f1-17 "$tmp/A/cells/$c/episodes.csv" >"$tmp/a.csv"
    cut -d, -f1-17 "$tmp/M/cells/$c/episodes.csv" >"$tmp/m.csv"
    cmp -s "$tmp/a.csv" "$tmp/m.csv" || fail "cells/$c/episodes.csv of the joined shards differs from the whole run's"
    # A shard holds only part of a cell: 2 methods x 6 strategies x 3 episodes in all.
    lines_a=$(wc -l <"$tmp/A/cells/$c/episodes.csv")
    lines_s=$(wc -l <"$tmp/S1/cells/$c/episodes.csv")
    [ "$lines_a" -eq 37 ] || fail "cells/$c/episodes.csv has $lines_a lines, 37 expected"
    [ "$lines_s" -lt "$lines_a" ] || fail "shard 1/2 holds all of cell $c ($lines_s lines)"
  done
  expect_png "$tmp/M/sweep.png"
  expect_png "$tmp/A/sweep.png"
  expect_in "$tmp/M/sweep.md" "## small-dense-room"
  expect_in "$tmp/M/sweep.md" "| variant | 90 | 180 |"
  expect_in "$tmp/M/sweep.md" "| cone-penalty=0 |"
}

case_sweep_merge_wrong_flags() {
  run sweep "${sweep_flags[@]}" --shard 1/2 --out "$tmp/S1"
  expect_rc 0
  run sweep "${sweep_flags[@]}" --shard 2/2 --out "$tmp/S2"
  expect_rc 0
  # Another grid makes other cells: the shards are not this sweep's.
  run sweep --maps small-dense-room --grid angle=90 --vary cone-penalty=0 --episodes 3 --jobs 2 \
    --merge "$tmp/S1" "$tmp/S2" --out "$tmp/M"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/S1/cells.json"
  expect_in "$tmp/err" "another sweep's cells"
  [ ! -e "$tmp/M/sweep.csv" ] || fail "a refused merge wrote $tmp/M/sweep.csv"
  # Another base (the project's rules) too.
  run sweep "${sweep_flags[@]}" --rules project --merge "$tmp/S1" "$tmp/S2" --out "$tmp/M"
  expect_rc 1
  expect_in "$tmp/err" "cells.json"
  # A folder that is no sweep's.
  mkdir -p "$tmp/empty"
  run sweep "${sweep_flags[@]}" --merge "$tmp/S1" "$tmp/empty" --out "$tmp/M"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/empty/cells.json"
}

# The seed is a flag like the others: shards of two seeds are two sweeps, not one.
case_sweep_merge_other_seed() {
  run sweep "${sweep_flags[@]}" --shard 1/2 --out "$tmp/S1"
  expect_rc 0
  run sweep "${sweep_flags[@]}" --shard 2/2 --seed 5 --out "$tmp/S2"
  expect_rc 0
  run sweep "${sweep_flags[@]}" --merge "$tmp/S1" "$tmp/S2" --out "$tmp/M"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/S2"
}

case_sweep_bad_axis() {
  run sweep --maps small-dense-room --grid colour=red --vary none --episodes 1 --out "$tmp/bad"
  expect_rc 1
  expect_in "$tmp/err" "'colour'"
  expect_in "$tmp/err" "angle, range, catch, evasion, noise, likelihood, lambda, theta, cone-penalty, horizon, explore-ties, hider-switch, hider-random"
  run sweep --maps small-dense-room --grid angle=90 --vary angle=0 --episodes 1 --out "$tmp/bad"
  if [ "$rc" -eq 0 ]; then fail "--vary angle=0 was accepted"; fi
  expect_in "$tmp/err" "angle"
  expect_in "$tmp/err" "'0'"
  run sweep --maps small-dense-room --grid angle=90,,120 --vary none --episodes 1 --out "$tmp/bad"
  expect_rc 1
  expect_in "$tmp/err" "'angle=90,,120'"
  run sweep --maps small-dense-room --grid angle=90,90 --vary none --episodes 1 --out "$tmp/bad"
  expect_rc 1
  expect_in "$tmp/err" "given twice"
  # Checked before anything is played or written.
  [ ! -e "$tmp/bad" ] || fail "a refused sweep wrote $tmp/bad"
}

# --map-step-limits: each map to its own file's step_limit (depot's 150), 100 where a file has
# none; settings.json lists them, and the random seeker's escapes on depot end at 150.
case_experiment_map_step_limits() {
  run experiment --maps small-dense-room,depot --methods random --episodes 1 --jobs 2 \
    --map-step-limits --out "$tmp/limits"
  expect_rc 0
  expect_in "$tmp/limits/settings.json" '"step_limit": "each map'"'"'s own"'
  expect_match "$tmp/limits/settings.json" '"depot": 150,?$'
  expect_match "$tmp/limits/settings.json" '"small-dense-room": 100,?$'
  grep -q '^depot,random,.*,150,0,' "$tmp/limits/episodes.csv" ||
    fail "no escape on depot ended at its step limit 150: $(grep -c '^depot' "$tmp/limits/episodes.csv") rows"
}

case_experiment_rules() {
  local rules
  for rules in paper project; do
    run experiment --maps small-dense-room --episodes 3 --jobs 2 --rules "$rules" --out "$tmp/$rules"
    expect_rc 0
    if [ ! -s "$tmp/$rules/settings.json" ]; then
      fail "--rules $rules wrote no settings.json"
      continue
    fi
    expect_in "$tmp/$rules/settings.json" '"starts": "map"'
    expect_match "$tmp/$rules/settings.json" '"min_start_distance": 10,?$'
    [ -s "$tmp/$rules/paired.md" ] || fail "--rules $rules wrote no paired.md"
    expect_in "$tmp/$rules/paired.md" "cdp - distance"
  done
  expect_match "$tmp/paper/settings.json" '"catch": "same-cell",?$'
  expect_match "$tmp/paper/settings.json" '"evasion": "on-the-way",?$'
  expect_match "$tmp/paper/settings.json" '"view_range": "unlimited",?$'
  expect_match "$tmp/project/settings.json" '"catch": "same-cell-or-swap",?$'
  expect_match "$tmp/project/settings.json" '"evasion": "anywhere",?$'
  expect_match "$tmp/project/settings.json" '"view_range": "map",?$'
  # An unknown rule set, a view range that is no number, starts that no map allows.
  run experiment --maps small-dense-room --episodes 3 --rules strict --out "$tmp/strict"
  if [ "$rc" -eq 0 ]; then fail "--rules strict was accepted"; fi
  expect_in "$tmp/err" "strict"
  expect_in "$tmp/err" "project"
  expect_in "$tmp/err" "paper"
  run experiment --maps small-dense-room --episodes 3 --view-range far --out "$tmp/far"
  expect_rc 1
  expect_in "$tmp/err" "--view-range 'far'"
  run experiment --maps small-dense-room --episodes 3 --jobs 2 --min-start-distance 500 --out "$tmp/apart"
  expect_rc 1
  expect_in "$tmp/err" "no two start cells"
  expect_in "$tmp/err" "500 steps apart"
}

case_play_paper_rules() {
  local outcome='^(caught at step [0-9]+|escaped: not caught in [0-9]+ steps)(;|$)'
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet
  expect_rc 0
  cp "$tmp/out" "$tmp/first"
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet
  expect_rc 0
  cmp -s "$tmp/first" "$tmp/out" || fail "two runs with seed 3 print different games"
  tail -n 1 "$tmp/first" | grep -E -q "$outcome" || fail "the last line is not an outcome: $(tail -n 1 "$tmp/first")"
  # The paper's rule set is play's default.
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet --rules paper
  expect_rc 0
  cmp -s "$tmp/first" "$tmp/out" || fail "--rules paper plays another game than the default"
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet --rules project
  expect_rc 0
  tail -n 1 "$tmp/out" | grep -E -q "$outcome" || fail "--rules project: the last line is not an outcome: $(tail -n 1 "$tmp/out")"
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet --hider-switch 0.2
  expect_rc 0
  tail -n 1 "$tmp/out" | grep -E -q "$outcome" || fail "--hider-switch 0.2: the last line is not an outcome: $(tail -n 1 "$tmp/out")"
  run play --map small-dense-room --strategy 0 --seed 3 --method cdp --quiet --hider-switch 2
  if [ "$rc" -eq 0 ]; then fail "--hider-switch 2 was accepted"; fi
  expect_in "$tmp/err" "--hider-switch"
}

case_switching_help() {
  run experiment --help
  expect_rc 0
  # The option's line and its description, which CLI11 may put on the next line.
  grep -A1 -e '^ *--switching' "$tmp/out" >"$tmp/switching"
  [ -s "$tmp/switching" ] || fail "experiment --help does not list --switching"
  expect_in "$tmp/switching" "The belief's transition"
  expect_in "$tmp/switching" "--hider-switch"
  expect_match "$tmp/out" '^ *--hider-switch'
}

# The seeker's flags come from the settings' codec: their defaults in the help, a value out of its
# range or not among the choices refused with the flag, the range and the value, and good values
# taken.
case_seeker_flags() {
  run play --help
  expect_rc 0
  expect_match "$tmp/out" '^ *--horizon INT=5 '
  expect_match "$tmp/out" '^ *--likelihood TEXT=state '
  expect_in "$tmp/out" "(an integer between 1 and 12)"
  expect_in "$tmp/out" "(state or action)"
  run play --map small-dense-room --horizon 13
  [ "$rc" -ne 0 ] || fail "--horizon 13 was taken"
  expect_in "$tmp/err" "--horizon: must be an integer between 1 and 12, not '13'"
  run play --map small-dense-room --likelihood both
  [ "$rc" -ne 0 ] || fail "--likelihood both was taken"
  expect_in "$tmp/err" "--likelihood: must be state or action, not 'both'"
  run play --map small-dense-room --belief-floor 0.5
  [ "$rc" -ne 0 ] || fail "--belief-floor 0.5 was taken"
  expect_in "$tmp/err" "--belief-floor: must be a number between 0 and 0.1, not '0.5'"
  run play --map small-dense-room --method cdp --horizon 3 --likelihood action --explore-ties order
  expect_rc 0
}

# --tree: the plan behind each planning decision, with Baseline 2's action on the same state; for
# cdp-watch each step's predicted observation too, and for the seeker that never plans, nothing.
case_play_tree() {
  run play --map crossroad --strategy 4 --seed 1 --method cdp-watch --tree
  expect_rc 0
  expect_in "$tmp/out" "plan from seeker"
  expect_in "$tmp/out" "Baseline 2 on this state: E (differs)"
  expect_match "$tmp/out" '^   \* NE +value 67\.680: cdp 11 task 3 cone 0 watched 4 entropy 3\.355$'
  expect_match "$tmp/out" 'watched H 0\.788$'
  run play --map crossroad --strategy 4 --seed 1 --method distance --tree
  expect_rc 0
  expect_in "$tmp/out" "Baseline 2 on this state: "
  if grep -q "(differs)" "$tmp/out"; then fail "Baseline 2 differs from itself"; fi
  if grep -q "watched" "$tmp/out"; then fail "a distance plan shows cdp-watch's observations"; fi
  run play --map crossroad --strategy 4 --seed 1 --method random --tree
  expect_rc 0
  if grep -q "plan from seeker" "$tmp/out"; then fail "the random seeker printed a plan"; fi
}

# An experiment in two shards, merged, gives the unsharded run's files but for the planning
# times: episodes.csv's last column, and the ms per plan of the summary made of it. A merge of
# the merged folder writes its files again byte for byte (the CSV reads back exactly).
case_experiment_shards_merge() {
  local f
  local flags=(--maps small-dense-room,crossroad --methods cdp,distance,random --episodes 2 --jobs 2)
  run experiment "${flags[@]}" --out "$tmp/A"
  expect_rc 0
  run experiment "${flags[@]}" --shard 1/2 --out "$tmp/S1"
  expect_rc 0
  run experiment "${flags[@]}" --shard 2/2 --out "$tmp/S2"
  expect_rc 0
  run merge --out "$tmp/M" "$tmp/S1" "$tmp/S2"
  expect_rc 0
  expect_in "$tmp/err" "merge: 84 episodes from 2 folders"
  expect_in "$tmp/out" "| crossroad | cdp | 16 |"
  for f in fig5.dat fig5.gp mechanism.md mechanism.json paired.md paired.json paired.dat paired.gp; do
    cmp -s "$tmp/A/$f" "$tmp/M/$f" || fail "the merged $f differs from the unsharded run's"
  done
  cmp -s <(cut -d, -f1-17 "$tmp/A/episodes.csv") <(cut -d, -f1-17 "$tmp/M/episodes.csv") ||
    fail "the merged episodes.csv differs from the unsharded run's"
  cmp -s <(sed -E 's/\| [0-9.]+ \|$/|/' "$tmp/A/summary.md") <(sed -E 's/\| [0-9.]+ \|$/|/' "$tmp/M/summary.md") ||
    fail "the merged summary.md differs from the unsharded run's"
  run merge --out "$tmp/M2" "$tmp/M"
  expect_rc 0
  for f in episodes.csv summary.json summary.md fig5.dat fig5.gp mechanism.md paired.md paired.json; do
    cmp -s "$tmp/M/$f" "$tmp/M2/$f" || fail "a merge of the merged folder changed $f"
  done
}

# Every decision case of tests/cases/ (exported from a game by the inspector's Export case)
# replays to the plan it holds: a case is a test.
cases_dir=$(cd "$(dirname "$0")/../cases" && pwd)
case_plan_cases() {
  local n=0
  for f in "$cases_dir"/*.json; do
    run plan --case "$f" --open SW --depth 1
    expect_rc 0
    expect_in "$tmp/out" "the case's plan: "
    expect_in "$tmp/out" "the literal tree at SW:"
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] || fail "no case in $cases_dir"
}

# A case whose plan is no longer what the planner makes: exit 3, both plans named.
case_plan_case_differs() {
  local f
  f=$cases_dir/large-sparse-room-first-sight.json  # its plan: SW; its seeker faces W
  sed 's/"action": "SW"/"action": "NE"/' "$f" >"$tmp/changed.json"
  run plan --case "$tmp/changed.json"
  expect_rc 3
  expect_in "$tmp/out" "the plan differs: SW"
  expect_in "$tmp/out" "(the case holds NE"
}

case_plan_case_errors() {
  local f
  f=$cases_dir/large-sparse-room-first-sight.json  # its plan: SW; its seeker faces W
  sed '0,/"heading": "W"/s//"heading": "up"/' "$f" >"$tmp/bad.json"
  run plan --case "$tmp/bad.json"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/bad.json: seeker.heading: \"up\" is not a heading"
  run plan --case "$tmp/none.json"
  expect_rc 1
  expect_in "$tmp/err" "$tmp/none.json: cannot be read"
  run plan --case "$f" --open SW,UP
  expect_rc 1
  expect_in "$tmp/err" "--open: \"UP\" is not an action"
  run plan --case "$f" --open NE,NE,NE,NE,NE,NE
  expect_rc 1
  expect_in "$tmp/err" "more than the horizon 5"
}

cases="validate_shipped validate_bad maps render play_deterministic play_seed_matters play_tree"
cases="$cases play_bad_strategy play_bad_map import_ros import_ros_errors"
cases="$cases sweep_shards_join sweep_merge_wrong_flags sweep_merge_other_seed sweep_bad_axis"
cases="$cases experiment_rules experiment_map_step_limits experiment_shards_merge"
cases="$cases play_paper_rules switching_help seeker_flags"
cases="$cases plan_cases plan_case_differs plan_case_errors"
if [ "$case_name" = all ]; then
  selected=$cases
else
  selected=$case_name
  case " $cases " in
    *" $case_name "*) ;;
    *)
      echo "unknown case '$case_name' (cases: $cases)" >&2
      exit 2
      ;;
  esac
fi
if [ ! -x "$sim" ]; then
  echo "not an executable: $sim" >&2
  exit 2
fi

for current in $selected; do
  "case_$current"
done
if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "ok: $selected"
