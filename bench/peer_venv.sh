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
