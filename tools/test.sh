#!/usr/bin/env bash
# Runs every test: the C++ tests (ctest) and the Python tests (pytest), after installing and building.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
# Every test must run here: setup.sh installs SUNDIALS (IDA), openseespy and the rest, so a skipped
# C++ test (an IDA case in a build without IDA: exit code 77, "Skipped" in ctest) or a skipped
# pytest test fails the command instead of passing unseen.
require_all_ran() {  # $1: ctest's JUnit report
  if grep -q 'status="notrun"' "$1"; then
    echo "tools/test.sh: ctest did not run:" $(grep -o '<testcase name="[^"]*"[^>]*status="notrun"' "$1" \
      | sed 's/<testcase name="\([^"]*\)".*/\1/')
    if dpkg -s libsundials-dev >/dev/null 2>&1; then
      echo "tools/test.sh: SUNDIALS is installed: no C++ test may be skipped" >&2
      exit 1
    fi
  fi
}
echo "== ctest"
ctest --test-dir build/py --output-on-failure --no-tests=error --output-junit ctest-junit.xml
require_all_ran build/py/ctest-junit.xml
# the C++ tests again under AddressSanitizer and UndefinedBehaviorSanitizer (reads past a buffer,
# overflows, misaligned or out-of-range conversions fail the run); incremental after the first time
echo "== ctest, sanitizers (build/asan)"
cmake -S . -B build/asan -G Ninja -DTBLAD_SANITIZE=ON -DCMAKE_BUILD_TYPE=Release \
  -DTBLAD_BUILD_BENCH=OFF -DTBLAD_BUILD_PYTHON=OFF > build/asan.log 2>&1 || { cat build/asan.log; exit 1; }
# three long tests are left out here to keep the test command within its time (about 10x slower
# under the sanitizers): test_contact_law (145 s sanitized, 14 s without), test_integrators (an
# explicit run of 170 000 steps) and
# test_rail_continuation (dense reference factorisations of a fine mesh); they run in the ctest above
ASAN_TESTS="test_band_matrix test_bridge test_contact test_coupled test_linear_solver test_moving_load test_newmark_sdof test_rail_timoshenko test_step_parts test_track test_track_deck test_vehicle"
ASAN_SKIP='^(test_contact_law|test_integrators|test_rail_continuation)$'
cmake --build build/asan -j2 --target $ASAN_TESTS >> build/asan.log 2>&1 || { tail -50 build/asan.log; exit 1; }
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j2 -E "$ASAN_SKIP" --no-tests=error \
  --output-junit ctest-junit.xml
require_all_ran build/asan/ctest-junit.xml
# three C++ mutants the tests are known to kill (docs/mutation.md, "C++": drawn with a fixed seed
# from those of cpp/src/analytic.cpp killed in the recorded runs) must still be killed: each is
# compiled with build/py's own command and the tests relinked in build/mutcpp/ci (build/py and the
# sources are only read); a survivor fails the command (about 10-15 s)
echo "== mutation sample, C++"
python3 tools/mutate_cpp.py --build-dir build/py --no-build --work-dir build/mutcpp/ci \
  --rerun before,after --rerun-status killed --files cpp/src/analytic.cpp --sample 3 --seed 1 \
  --timeout 120 --no-report --require-killed
echo "== pytest"
# tests/python/conftest.py: with TBLAD_REQUIRE_ALL=1 a skipped test fails (OpenSeesPy, IDA, ...)
TBLAD_REQUIRE_ALL="${TBLAD_REQUIRE_ALL:-1}" python3 -m pytest tests/python --durations=25 "$@"
# a few mutants of tblad.levels (docs/mutation.md, "Python"): those known to be killed must stay
# killed (tools/mutation_known_killed.json); the others sampled are reported (about 25 s)
echo "== mutation sample"
python3 -m pip install -q --disable-pip-version-check "mutmut==3.10.0" 2>&1 | grep -v "Running pip as the 'root' user" || true
python3 tools/mutate_python.py --modules levels --sample 5 --seed 1 --timeout 60 \
  --known-killed tools/mutation_known_killed.json
