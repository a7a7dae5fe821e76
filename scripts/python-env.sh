#!/usr/bin/env bash
# The Python test environment: `.venv` at the repository root with
# python/requirements-test.txt, and Debian's chromium for the browser tests
# of the replay pages (python/tests/test_replay_*.py drive it through
# playwright with executable_path=/usr/bin/chromium; no browser is ever
# downloaded). Idempotent: a second run only checks.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    echo "python-env: chromium is missing; install it with: sudo apt-get install chromium" >&2
  fi
fi
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r python/requirements-test.txt
# The `armyant` Python package from crates/armyant-py (maturin, PyO3). The
# dev profile and the workspace's target/ keep this to an incremental build
# after `cargo test --workspace`; a user's `pip install ./crates/armyant-py`
# builds release. No build isolation: maturin comes from the requirements.
PATH="$PWD/.venv/bin:$PATH" MATURIN_PEP517_ARGS="--profile dev" .venv/bin/python -m pip install --quiet \
  --disable-pip-version-check --no-build-isolation ./crates/armyant-py
