#!/usr/bin/env bash
# Every test, Rust and Python: the README's test command, run by .ci/run.
#
# 0. As root, Debian's Slurm and munge daemons for the real-Slurm test.
# 1. `cargo test --workspace` (this also builds target/debug/armyant, which
#    the Python tests drive as a subprocess; ARMYANT_BIN overrides it).
# 2. scripts/python-env.sh makes (or reuses) the test virtualenv `.venv`
#    with python/requirements-test.txt and whatever the Python tests need
#    installed (it installs missing system packages with apt-get as root).
# 3. pytest over python/tests.
set -euo pipefail
cd "$(dirname "$0")/.."
# The real-Slurm sweep test (crates/armyant/tests/sweep.rs) starts Debian's
# munged, slurmctld and slurmd on loopback with a private config: as root,
# install them when absent and require the test to run rather than skip.
if [ "$(id -u)" = 0 ]; then
  for t in munged slurmctld slurmd sbatch; do
    if ! command -v "$t" >/dev/null 2>&1; then
      echo "== apt-get install slurmctld slurmd slurm-client munge"
      apt-get update -qq
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurmctld slurmd slurm-client munge >/dev/null
      break
    fi
  done
  export ARMYANT_REQUIRE_SLURM=1
fi
echo "== cargo test"
cargo test --workspace
if compgen -G "python/tests/test_*.py" >/dev/null; then
  echo "== python environment"
  bash scripts/python-env.sh
  echo "== pytest"
  export ARMYANT_BIN="${ARMYANT_BIN:-$PWD/target/debug/armyant}"
  .venv/bin/python -m pytest -q python/tests
fi
