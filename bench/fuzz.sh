#!/usr/bin/env bash
# The long fuzz run: N random mutations per target of armyant's parsers and
# decoders (scenario file, --set overrides, rule file, DCS rule-set JSON, XCS
# population JSON, DLCS wire frame, and a DLCS frame body mutated then framed
# and signed with the swarm key so that it reaches the body decoder behind the
# MAC), release build, under the allocation
# bound (no single allocation > 256 MiB) and a 10 s bound per input. Fails on
# the first panic (printed with its input); an input past a bound aborts the
# run and is left in fuzz-finding.bin. CI runs a short version
# (crates/armyant-fuzz/tests/fuzz.rs).
#
# Usage: bench/fuzz.sh [N_PER_TARGET] [SEED] [TARGET]...
#   (default 200000 per target: 1.4 M inputs; TARGETs, e.g. signed-body, run only those)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p armyant-fuzz --example fuzz_all
target/release/examples/fuzz_all "${1:-200000}" "${2:-1}" "${@:3}"
