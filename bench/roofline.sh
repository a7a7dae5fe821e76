#!/usr/bin/env bash
# Measures this machine's single-core memory bandwidth and FLOP rate (the
# roofline's two ceilings; see bench/roofline.c and docs/performance.md).
#
# Usage: bench/roofline.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
cc -O3 -march=native -o "$out" "$here/roofline.c"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
"$out"
