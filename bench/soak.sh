#!/usr/bin/env bash
# The soak: one long multi-agent run, its resident memory sampled. Ten DLCS
# agents on the two-wall map, one trial of up to STEPS swarm steps (agents
# that reach the goal stop; the rest step on), no trajectory recording, so
# nothing the run keeps should grow with the steps. Prints the swarm steps
# and agent-steps actually taken (from metrics.csv) and VmRSS at the start,
# the end and its maximum, and fails if the last tenth of the samples sits
# more than 25 % (and 20 MiB) above the first tenth.
#
# Usage: bench/soak.sh [STEPS] [AGENTS]   (default 1000000 10)
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${1:-1000000}"
agents="${2:-10}"
cargo build --release -q -p armyant
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
target/release/armyant run dlcs-animat --out "$out/run" \
  --set scenario.seeds=1 --set scenario.trajectory_reps=0 \
  --set dlcs.compare_isolated=false --set dlcs.run_faulty=false \
  --set "dlcs.agents=$agents" --set "dlcs.max_steps=$steps" >"$out/stdout" 2>"$out/stderr" &
pid=$!
: >"$out/rss"
t0=$(date +%s.%N)
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$rss" ] && echo "$(date +%s.%N) $rss" >>"$out/rss"
  sleep 0.5
done
wait "$pid" || { echo "FAIL: the run failed:" >&2; cat "$out/stderr" >&2; exit 1; }
python3 - "$out/rss" "$out/run/metrics.csv" "$t0" <<'PY'
import csv, statistics, sys
samples = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
rows = list(csv.DictReader(open(sys.argv[2])))
agent_steps = sum(int(r["steps"]) for r in rows)
swarm_steps = max(int(r["steps"]) for r in rows)
if len(samples) < 10:
    sys.exit(f"FAIL: only {len(samples)} memory samples; run longer (STEPS)")
kib = [s[1] for s in samples]
k = max(1, len(kib) // 10)
first, last = statistics.median(kib[:k]), statistics.median(kib[-k:])
secs = samples[-1][0] - float(sys.argv[3])
print(f"soak: {swarm_steps:,} swarm steps, {agent_steps:,} agent-steps over {len(rows)} agents in {secs:.0f} s")
print(f"VmRSS (MiB): first tenth {first / 1024:.1f}, last tenth {last / 1024:.1f}, max {max(kib) / 1024:.1f} ({len(kib)} samples every 0.5 s)")
if last > first * 1.25 and last - first > 20 * 1024:
    sys.exit("FAIL: resident memory grew over the run")
print("bounded: the last tenth is within 25 % (or 20 MiB) of the first")
PY
