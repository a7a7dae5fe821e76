#!/usr/bin/env bash
# Messages per second and round trips between two processes on loopback
# through one and two Zenoh routers, side by side with the direct peer link
# (issue 19: goal >= 0.8 of the direct throughput).
#
# direct:      subscriber (peer, listening) <- publisher (peer)
# one router:  subscriber (client) -> router on 127.0.0.2 <- publisher (client)
# two routers: subscriber (client) -> router on 127.0.0.3 -> router on
#              127.0.0.2 <- publisher (client): the multi-host topology of
#              `armyant router --connect`, hosts stood in by loopback addresses.
# The routers are armyant_transport::zenoh::ZenohRouter (what `armyant
# router` runs), started by the bench example. Kinds: raw 64-byte Zenoh puts
# and DLCS classifier messages (encode + HMAC, one per frame). Every run must
# deliver all COUNT messages or the script fails.
#
# Usage: bench/zenoh_routers.sh [COUNT] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
COUNT=${1:-200000}
REPEATS=${2:-3}
cargo build --release -q -p armyant-transport --features zenoh --example zenoh_bench
BIN=target/release/examples/zenoh_bench
. bench/zenoh_common.sh
LOG=$(mktemp)
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; rm -f "$LOG"; }
trap cleanup EXIT

# topology -> SUB_EP PUB_EP CLIENT set here (its routers started, in PIDS)
setup() {
  CLIENT=
  case "$1" in
    direct) SUB_EP="tcp/127.0.0.1:$(free_port)"; PUB_EP=$SUB_EP ;;
    one)
      SUB_EP="tcp/127.0.0.2:$(free_port)"; PUB_EP=$SUB_EP; CLIENT=1
      "$BIN" router "$SUB_EP" - >/dev/null 2>>"$LOG" & PIDS+=($!)
      sleep 0.5 ;;
    two)
      PUB_EP="tcp/127.0.0.2:$(free_port)"; SUB_EP="tcp/127.0.0.3:$(free_port)"; CLIENT=1
      "$BIN" router "$PUB_EP" - >/dev/null 2>>"$LOG" & PIDS+=($!)
      sleep 0.3
      "$BIN" router "$SUB_EP" "$PUB_EP" >/dev/null 2>>"$LOG" & PIDS+=($!)
      sleep 0.7 ;;
  esac
}
stop_routers() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; PIDS=(); }

run_one() { # topology kind -> "per_second"; fails unless COUNT arrived
  local topo=$1 kind=$2
  setup "$topo"
  ZENOH_BENCH_CLIENT=$CLIENT deliver "$topo $kind" "$kind" "$SUB_EP" "$PUB_EP" | sed -E 's/.*per_second=([0-9]+).*/\1/' || exit 1
  stop_routers
}

rtt() { # topology kind -> median round trip (us)
  local topo=$1 kind=$2
  setup "$topo"
  ZENOH_BENCH_CLIENT=$CLIENT "$BIN" pong "$kind" "$SUB_EP" 1000 >/dev/null 2>>"$LOG" &
  local p=$!
  sleep 0.5
  ZENOH_BENCH_CLIENT=$CLIENT timeout 120 "$BIN" ping "$kind" "$PUB_EP" 1000 2>>"$LOG" | sed -E 's/.*median_rtt_us=([0-9]+).*/\1/'
  wait "$p" || true
  stop_routers
}

declare -A RATE
for kind in raw dlcs; do
  for topo in direct one two; do
    RATE[$topo-$kind]=$(for i in $(seq "$REPEATS"); do run_one "$topo" "$kind" || exit 1; done | sort -n |
      awk '{ r[NR] = $1 } END { m = int((NR + 1) / 2); print r[m], r[1], r[NR] }')
  done
done
echo "messages per run: $COUNT, every run checked to deliver all; median (range) of $REPEATS runs, msg/s"
for kind in raw dlcs; do
  read -r d dlo dhi <<<"${RATE[direct-$kind]}"
  for topo in direct one two; do
    read -r m lo hi <<<"${RATE[$topo-$kind]}"
    printf "%-5s %-7s %9s (%s..%s)  ratio to direct %.2f  round trip %s us\n" "$kind" "$topo" "$m" "$lo" "$hi" \
      "$(python3 -c "print($m / $d)")" "$(rtt "$topo" "$kind")"
  done
done
