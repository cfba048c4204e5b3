#!/usr/bin/env bash
# Builds everything and runs every check and test: rustfmt, clippy, ruff, the stub against the
# binding, cargo test (the Rust core) and pytest (the Python package, with the comparisons
# against Pinocchio, Robotics Toolbox and scipy). With CI set (.ci/run sets it) a missing peer
# fails the run instead of skipping. Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv --system-site-packages .venv
fi
# The browser tests (tests/test_report.py) drive Debian's chromium through Playwright, which
# cannot download its own browsers here.
if [ ! -x /usr/bin/chromium ]; then
  if command -v apt-get >/dev/null 2>&1; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then
      sudo="sudo"
    fi
    $sudo apt-get update && $sudo apt-get install -y chromium
  else
    echo "apt-get is unavailable: not installing chromium (the browser tests skip locally, fail under CI)" >&2
  fi
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[test]'

failed=0
# check HINT COMMAND...: runs COMMAND; when it fails, says which command fixes it.
check() {
  local hint=$1
  shift
  if ! "$@"; then
    echo "check failed: $*" >&2
    echo "  run: $hint" >&2
    failed=1
  fi
}
lint=(python tests benchmarks examples)
check "cargo fmt --all" cargo fmt --all --check
check "cargo clippy --workspace --all-targets --fix (then fix the rest by hand)" \
  cargo clippy --workspace --all-targets -q -- -D warnings
check ".venv/bin/python -m ruff check --fix ${lint[*]} (then fix the rest by hand)" \
  .venv/bin/python -m ruff check -q "${lint[@]}"
check ".venv/bin/python -m ruff format ${lint[*]}" .venv/bin/python -m ruff format -q --check "${lint[@]}"
check "edit python/jointspace/_core.pyi to match the binding" \
  .venv/bin/python -m mypy.stubtest jointspace._core
if [ "$failed" -ne 0 ]; then
  exit 1
fi

cargo test --release -q
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
.venv/bin/python -m pytest -q "$@" | tee "$log" || status=$?
grep -h "^peer comparisons:" "$log" || echo "peer comparisons: none ran"
exit "$status"
