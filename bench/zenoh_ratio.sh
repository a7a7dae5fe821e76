#!/usr/bin/env bash
# Raw Eclipse Zenoh vs DLCS rule messages between two processes on
# loopback, side by side (SPEC §3 "Transport"; issue 4 item 7).
#
# raw:  64-byte payloads put on one key, peer to peer, CongestionControl::Block,
#       FIFO subscriber.
# dlcs-b1: DLCS classifier messages (two ternary words and a strength), one
#       per frame (a batch of 1, the body DlcsAgent::flush writes), through
#       armyant-transport's SecureChannel over ZenohTransport: postcard
#       encoding and HMAC-SHA-256 on send, verification, replay check and
#       decoding on receipt.
# Every run must deliver all COUNT messages (the subscriber's count is
# checked; a short delivery fails the script with the processes' stderr).
# Prints messages per second and median one-way latency under that load
# (mostly queueing) for each, the median and range of REPEATS runs; the median round trip
# with one message in flight; and the ratio dlcs / raw (goal: >= 0.8, and
# >= 1e5 msg/s).
#
# dlcs-bN: the same classifier messages, BATCH of one sender in one
#       authenticated frame (one header, one HMAC, one put per BATCH
#       messages), as DlcsAgent::flush sends consecutive messages of its
#       transmit queue to one destination (up to MAX_BATCH = 32); messages
#       are counted, not frames.
#
# Usage: bench/zenoh_ratio.sh [COUNT] [REPEATS] [BATCH]
set -euo pipefail
cd "$(dirname "$0")/.."
COUNT=${1:-500000}
REPEATS=${2:-3}
BATCH=${3:-8}
cargo build --release -q -p armyant-transport --features zenoh --example zenoh_bench
BIN=target/release/examples/zenoh_bench

. bench/zenoh_common.sh

LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT

run_one() { # kind -> "per_second median_latency"; fails unless COUNT arrived
  local kind=$1 ep
  ep="tcp/127.0.0.1:$(free_port)"
  deliver "$kind" "$kind" "$ep" "$ep" | sed -E 's/.*per_second=([0-9]+) median_latency_us=([0-9]+).*/\1 \2/' || exit 1
}

median_of() { # kind -> median "per_second latency" over REPEATS runs, each checked
  local kind=$1 i
  for i in $(seq "$REPEATS"); do run_one "$kind" || exit 1; done |
    sort -n | awk '{ r[NR] = $1; l[NR] = $2 } END { m = int((NR + 1) / 2); print r[m], l[m], r[1], r[NR] }'
}

S_RAW=$(median_of raw); read -r RAW RAWL RAWLO RAWHI <<<"$S_RAW"
S_DLCS=$(median_of dlcs-b1); read -r DLCS DLCSL DLCSLO DLCSHI <<<"$S_DLCS"
S_DLCSB=$(median_of "dlcs-b$BATCH"); read -r DLCSB DLCSBL DLCSBLO DLCSBHI <<<"$S_DLCSB"
echo "messages per run: $COUNT, every run checked to deliver all $COUNT; median (range) of $REPEATS runs"
echo "raw zenoh  (64 B):            $RAW msg/s ($RAWLO..$RAWHI), median latency ${RAWL} us"
echo "dlcs rules (encode+HMAC):     $DLCS msg/s ($DLCSLO..$DLCSHI), median latency ${DLCSL} us  (1 rule per frame)"
echo "dlcs rules, batch $BATCH:          $DLCSB msg/s ($DLCSBLO..$DLCSBHI), median latency ${DLCSBL} us  ($BATCH rules per frame)"
rtt() { # kind -> median round trip (us), one message in flight
  local kind=$1 port
  port=$(free_port)
  "$BIN" pong "$kind" "tcp/127.0.0.1:$port" 5000 >/dev/null 2>&1 &
  local p=$!
  sleep 0.5
  timeout 60 "$BIN" ping "$kind" "tcp/127.0.0.1:$port" 5000 2>/dev/null | sed -E 's/.*median_rtt_us=([0-9]+).*/\1/'
  wait "$p" || true
}
echo "round trip, one in flight: raw $(rtt raw) us, dlcs $(rtt dlcs) us (median of 5000)"
python3 -c "r=$DLCS/$RAW if $RAW else 0; print(f'ratio dlcs/raw, 1 per frame: {r:.2f}  (goal >= 0.80; dlcs >= 1e5/s: {\"yes\" if $DLCS>=1e5 else \"no\"})')"
python3 -c "r=$DLCSB/$RAW if $RAW else 0; print(f'ratio dlcs/raw, batch $BATCH:   {r:.2f}  (goal >= 0.80)')"
