#!/usr/bin/env bash
# The C++ suite under AddressSanitizer + UBSan, as CI runs it (docs/reliability.md,
# "Sanitizers"), from the sanitizer build (cmake --preset asan && cmake --build --preset asan):
#   1. the tests of the `asan` test preset in one test process, with the preset's sanitizer
#      options: a sanitized process takes half a second to start, which made one process per
#      test (`ctest --preset asan`) twice as slow;
#   2. the tests that start MPI, one process each (they cannot share one): `ctest --preset
#      asan-mpi`.
# The presets stay the one list of what runs where: step 1 leaves out exactly the tests that
# the `asan` preset's filter leaves out.
#   tests/run_sanitized.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
jobs="$(nproc 2>/dev/null || echo 2)"

# ctest's names of the tests it would run ("Suite.Test/Param", as gtest names them).
names() { ctest "$@" -N | sed -n 's/^ *Test *#[0-9]*: \([^ ]*\).*/\1/p' | sort; }
excluded="$(comm -13 <(names --preset asan) <(names --test-dir "$build") | paste -sd: -)"

# The environment of the asan test presets (CMakePresets.json, "asan-base").
eval "$(python3 - "$PWD" <<'EOF'
import json, shlex, sys
presets = json.load(open("CMakePresets.json"))["testPresets"]
base = next(p for p in presets if p["name"] == "asan-base")
for key, value in base["environment"].items():
    print(f"export {key}={shlex.quote(value.replace('${sourceDir}', sys.argv[1]))}")
EOF
)"

echo "Sanitized suite: the asan preset's tests in one process, leaving out $(tr ':' '\n' <<< "$excluded" | grep -c .) that the preset excludes"
(cd "$build/tests" && timeout 3600 ../bin/sinew_tests --gtest_filter="-${excluded}" --gtest_brief=1)
echo "Sanitized suite: the tests that start MPI"
ctest --preset asan-mpi -j "$jobs"
