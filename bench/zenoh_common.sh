# Shared by bench/zenoh_ratio.sh and bench/zenoh_routers.sh (sourced, not
# run): a free loopback port, and one checked delivery run of the
# zenoh_bench example. The caller sets BIN (the example), COUNT (messages a
# run) and LOG (a file collecting the processes' stderr).

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

# deliver LABEL KIND SUB_EP PUB_EP: a subscriber on SUB_EP and a publisher
# of COUNT KIND messages to PUB_EP (ZENOH_BENCH_CLIENT, if set, reaches
# both); prints the subscriber's result line. Exits (the caller's subshell)
# with the processes' stderr unless the publisher finished in 120 s, the
# subscriber succeeded and all COUNT messages arrived.
deliver() {
  local label=$1 kind=$2 sub_ep=$3 pub_ep=$4 out got sub
  out=$(mktemp)
  "$BIN" sub "$kind" "$sub_ep" "$COUNT" >"$out" 2>>"$LOG" &
  sub=$!
  sleep 0.5
  if ! timeout 120 "$BIN" pub "$kind" "$pub_ep" "$COUNT" 2>>"$LOG"; then
    echo "FAIL: the $label publisher failed or timed out; stderr:" >&2; cat "$LOG" >&2; exit 1
  fi
  wait "$sub" || { echo "FAIL: the $label subscriber failed; stderr:" >&2; cat "$LOG" >&2; exit 1; }
  got=$(sed -nE 's/.*messages=([0-9]+) .*/\1/p' "$out")
  if [ "${got:-0}" != "$COUNT" ]; then
    echo "FAIL: $label delivered ${got:-0} of $COUNT messages; stderr:" >&2; cat "$LOG" >&2; exit 1
  fi
  cat "$out"
  rm -f "$out"
}
