# Shared by the bench/*_ratio.sh scripts (source it, don't run it): the
# Python peers run from one venv at <repo>/.venv (gitignored), created and
# filled on first use.
#
#   ensure_peer_venv REPO "import numpy, scipy" numpy scipy
#
# creates REPO/.venv if missing and pip-installs the packages unless the
# import line already succeeds.
ensure_peer_venv() {
  local repo="$1" imports="$2"
  shift 2
  if [ ! -x "$repo/.venv/bin/python" ]; then
    python3 -m venv "$repo/.venv"
  fi
  if ! "$repo/.venv/bin/python" -c "$imports" 2>/dev/null; then
    "$repo/.venv/bin/pip" install -q "$@"
  fi
}

# The release build of the `armyant` Python package in REPO/.venv-bench
# (gitignored), for the Python-side benches (bench/py_*_ratio.sh):
#
#   ensure_bench_wheel REPO
ensure_bench_wheel() {
  local repo="$1"
  if [ ! -x "$repo/.venv-bench/bin/python" ]; then
    python3 -m venv "$repo/.venv-bench"
  fi
  "$repo/.venv-bench/bin/pip" install -q maturin "gymnasium>=1.0" numpy
  (cd "$repo" && PATH="$repo/.venv-bench/bin:$PATH" .venv-bench/bin/pip install -q --no-build-isolation \
    --force-reinstall --no-deps ./crates/armyant-py)
}
