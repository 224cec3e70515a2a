#!/usr/bin/env bash
# Tests of the cdp-server command line as a researcher meets it: exit codes, messages, a real
# start on a free port that serves the web client and the room it was asked to open, and a
# restart after a kill -9 mid-game.
#
#   cli_test.sh CASE CDP_SERVER MAPS_DIR WEB_ROOT
#
# CASE is one of the cases below. Prints what failed and exits 1 if anything did.
set -u

if [ $# -ne 4 ]; then
  echo "usage: $0 CASE CDP_SERVER MAPS_DIR WEB_ROOT" >&2
  exit 2
fi
case_name=$1
server=$2
maps=$3
web=$4

tmp=$(mktemp -d "${TMPDIR:-/tmp}/cdp-server-cli.XXXXXX") || exit 2
pid=
cleanup() {
  if [ -n "$pid" ]; then kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

failures=0
fail() {
  echo "FAIL [$case_name]: $*" >&2
  failures=$((failures + 1))
}

# run ARGS...: runs cdp-server to its end; $rc, $tmp/out, $tmp/err.
run() {
  "$server" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
}
expect_rc() {
  if [ "$rc" -ne "$1" ]; then fail "exit code $rc, expected $1; stderr: $(cat "$tmp/err")"; fi
}
expect_fail() {
  if [ "$rc" -eq 0 ]; then fail "exit code 0, expected a failure"; fi
}
expect_in() {
  if ! grep -F -q -e "$2" "$1"; then fail "$(basename "$1") lacks '$2'; it reads: $(head -c 2000 "$1")"; fi
}

# start ARGS...: starts cdp-server in the background on a free port; sets $url once it listens.
start() {
  "$server" --port 0 --maps "$maps" --db "$tmp/sessions.sqlite" "$@" >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  url=
  for _ in $(seq 1 200); do
    url=$(grep -o -m1 'http://[^ ]*:[0-9]*/' "$tmp/out" 2>/dev/null || true)
    if [ -n "$url" ] && grep -q -e '^lobby:' "$tmp/out"; then break; fi
    url=
    if ! kill -0 "$pid" 2>/dev/null; then break; fi
    sleep 0.05
  done
  if [ -z "$url" ]; then fail "the server did not start; stderr: $(cat "$tmp/err")"; fi
}

# get PATH: GET on the started server; $status, $tmp/body.
get() {
  status=$(curl -s -o "$tmp/body" -w '%{http_code}' "${url%/}$1")
}

case "$case_name" in
  bad_flags)
    run --port abc
    expect_fail
    expect_in "$tmp/err" "--port"
    run --threads 0
    expect_fail
    expect_in "$tmp/err" "--threads"
    run --keep-ended-seconds -1
    expect_fail
    expect_in "$tmp/err" "--keep-ended-seconds"
    run --max-connections 0
    expect_fail
    expect_in "$tmp/err" "--max-connections"
    run --max-connections many
    expect_fail
    expect_in "$tmp/err" "--max-connections"
    run --port 0 --maps "$maps" --db "$tmp/a.sqlite" --web-root "$tmp/no-such-folder"
    expect_rc 1
    expect_in "$tmp/err" "--web-root $tmp/no-such-folder is not a folder"
    run --port 0 --maps "$tmp" --db "$tmp/b.sqlite"
    expect_rc 1
    expect_in "$tmp/err" "cdp-server: "
    run --port 0 --maps "$maps" --db "$tmp/c.sqlite" --web-root "$web" --open-room no-such-map
    expect_rc 1
    expect_in "$tmp/err" 'there is no map "no-such-map"'
    ;;
  serves_web_client_and_open_room)
    start --web-root "$web" --operator-token cli-token --open-room small-dense-room
    [ -n "$url" ] || exit 1
    expect_in "$tmp/out" "operator token: cli-token"
    expect_in "$tmp/out" "?token=cli-token"
    code=$(grep -o -m1 'play/?room=[A-Z]*' "$tmp/out" | sed 's/.*=//')
    if [ -z "$code" ]; then fail "no room printed: $(cat "$tmp/out")"; fi
    expect_in "$tmp/out" "inspect/?room=$code&token=cli-token"
    get /
    [ "$status" = 200 ] || fail "GET / answered $status"
    expect_in "$tmp/body" "Hide and seek"
    get "/play/?room=$code"
    [ "$status" = 200 ] || fail "GET /play/ answered $status"
    get /api/rooms
    expect_in "$tmp/body" "\"code\":\"$code\""
    expect_in "$tmp/body" '"map":"small-dense-room"'
    expect_in "$tmp/body" '"status":"waiting"'
    get /healthz
    expect_in "$tmp/body" '"status":"ok"'
    # SIGTERM: a clean stop.
    kill -TERM "$pid"
    wait "$pid"
    rc=$?
    pid=
    expect_rc 0
    ;;
  export_errors)
    run export --db "$tmp/none.sqlite"
    expect_rc 1
    expect_in "$tmp/err" "none.sqlite: no such database file"
    start
    [ -n "$url" ] && kill -TERM "$pid" && wait "$pid"
    pid=
    run export --db "$tmp/sessions.sqlite" --format xml
    expect_rc 1
    expect_in "$tmp/err" "unknown format 'xml'"
    run export --db "$tmp/sessions.sqlite" --session 42
    expect_rc 1
    expect_in "$tmp/err" "session 42 does not exist"
    run export --db "$tmp/sessions.sqlite" --format csv
    expect_rc 0
    ;;
  closes_interrupted_sessions)
    # A server killed mid-game: at the next start its session is closed as interrupted, with the
    # steps that were logged before the kill.
    start --operator-token cli-token
    [ -n "$url" ] || exit 1
    status=$(curl -s -o "$tmp/body" -w '%{http_code}' -X POST -H 'Content-Type: application/json' \
      -H 'Authorization: Bearer cli-token' \
      -d '{"map":"small-dense-room","hider":"simulated","strategy":"0","step_period_ms":100,"step_limit":10000,"seed":3}' \
      "${url%/}/api/rooms")
    [ "$status" = 201 ] || fail "POST /api/rooms answered $status: $(cat "$tmp/body")"
    for _ in $(seq 1 200); do
      [ "$("$server" export --db "$tmp/sessions.sqlite" --format jsonl 2>/dev/null | wc -l)" -ge 3 ] && break
      sleep 0.05
    done
    kill -KILL "$pid"
    wait "$pid" 2>/dev/null
    pid=
    run export --db "$tmp/sessions.sqlite" --format jsonl
    expect_rc 0
    logged=$(wc -l <"$tmp/out")
    [ "$logged" -ge 3 ] || fail "only $logged steps were logged before the kill"
    open=$(grep -c '"outcome":null' "$tmp/out")
    [ "$open" = "$logged" ] || fail "the session was not left open by the kill: $(tail -n 1 "$tmp/out")"
    start
    [ -n "$url" ] || exit 1
    expect_in "$tmp/out" "session log: closed 1 sessions left open by an interrupted run"
    kill -TERM "$pid"
    wait "$pid"
    pid=
    run export --db "$tmp/sessions.sqlite" --format jsonl
    expect_rc 0
    [ "$(wc -l <"$tmp/out")" = "$logged" ] || fail "the export has $(wc -l <"$tmp/out") steps, $logged were logged"
    closed=$(grep -c "\"outcome\":\"interrupted\",\"steps\":$logged," "$tmp/out")
    [ "$closed" = "$logged" ] || fail "not interrupted with $logged steps: $(tail -n 1 "$tmp/out")"
    # A third start finds nothing left open.
    start
    [ -n "$url" ] || exit 1
    if grep -q "left open by an interrupted run" "$tmp/out"; then fail "closed again: $(cat "$tmp/out")"; fi
    kill -TERM "$pid"
    wait "$pid"
    pid=
    ;;
  *)
    echo "unknown case $case_name" >&2
    exit 2
    ;;
esac

if [ "$failures" -ne 0 ]; then exit 1; fi
echo "ok: $case_name"
