#!/usr/bin/env bash
# Every test, Rust and Python: the README's test command, run by .ci/run.
#
# 1. `cargo test --workspace` (this also builds target/debug/armyant, which
#    the Python tests drive as a subprocess; ARMYANT_BIN overrides it).
# 2. scripts/python-env.sh makes (or reuses) the test virtualenv `.venv`
#    with python/requirements-test.txt and whatever the Python tests need
#    installed (it installs missing system packages with apt-get as root).
# 3. pytest over python/tests.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo test"
cargo test --workspace
if compgen -G "python/tests/test_*.py" >/dev/null; then
  echo "== python environment"
  bash scripts/python-env.sh
  echo "== pytest"
  export ARMYANT_BIN="${ARMYANT_BIN:-$PWD/target/debug/armyant}"
  .venv/bin/python -m pytest -q python/tests
fi
