#!/usr/bin/env bash
# Regenerates docs/verification.md and docs/verification/*.png:
#   verification/run.sh            the full studies (a few minutes on 2 cores)
#   verification/run.sh --quick    the small variants the test suite also runs
set -euo pipefail
cd "$(dirname "$0")/.."
quick="${1:-}"
scripts/install-dependencies.sh
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || {
  echo "error: Debian's python3-matplotlib is needed for the plots (apt-get install python3-matplotlib)" >&2; exit 1; }
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target sinew_verify
mkdir -p build/verification
build/bin/sinew_verify build/verification/results.json $quick
/usr/bin/python3 verification/make_report.py build/verification/results.json docs
echo "wrote docs/verification.md and docs/verification/*.png"
