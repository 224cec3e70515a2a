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

cases="validate_shipped validate_bad maps render play_deterministic play_seed_matters"
cases="$cases play_bad_strategy play_bad_map"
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
