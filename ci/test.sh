#!/usr/bin/env bash
# Run every check: install what is missing, lint, build, every gtest and rostest.
# The verdict comes from catkin_test_results (catkin's run_tests exits 0 even when tests fail).
# Last line: "N passed, N failed" (test cases); exit status non-zero if anything failed.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"

bash ci/install_deps.sh || { echo "0 passed, 1 failed"; exit 1; }

rm -rf build/lint_results
bash ci/lint.sh build/lint_results
lint_status=$?

if ! bash ci/build.sh; then
  echo "build failed"
  echo "0 passed, 1 failed"
  exit 1
fi
ws_source

# Old results would be counted again: start from none.
find build -path '*/test_results/*' \( -name '*.xml' -o -name '*.txt' \) -delete 2>/dev/null || true
# Test binaries build in parallel; the tests run in catkin's dependency order, one at a time within a package
# (make -j1), two packages at a time where the order allows (-p 2).
packages=$(catkin list --unformatted --quiet)
catkin build --no-status --no-notify --no-deps --continue-on-failure -j "${BUILD_JOBS:-$(nproc)}" \
  --catkin-make-args tests -- $packages
# Two packages at a time regardless of that order ran in 12-13 min but exposed load-sensitive tests: 3 of 4 full
# runs had one failure each (a node test with a 10-message queue, a walker trial, an odometry trial).
catkin build --no-status --no-notify --no-deps --continue-on-failure -j 1 -p 2 \
  --catkin-make-args run_tests -- $packages
run_status=$?  # non-zero when a test target failed to build or a test binary crashed before writing results
failed_jobs=$((run_status != 0))

echo
echo "===== catkin_test_results ====="
results=$(catkin_test_results --all build 2>&1)
verdict=$?
# Only the files with problems ("N tests, N errors, N failures, ...") and the summary: a CI log keeps the
# tail, and 60 clean lines ("N tests") hid the failure.
echo "$results" | grep -E 'errors|failures|^Summary' | tail -40
[ "$lint_status" -eq 0 ] || echo "lint found problems (see above)"
extra=0
[ "$run_status" -eq 0 ] || { echo "run_tests failed to build or run some tests (see above)"; extra=$failed_jobs; }
count=$(python3 ci/count_results.py --extra-failed "$extra" build)
count_status=$?
[ "$count_status" -eq 0 ] || [ "$verdict" -ne 0 ] || echo "no passing test case was found"
echo "$count"
[ "$verdict" -eq 0 ] && [ "$count_status" -eq 0 ] && [ "$lint_status" -eq 0 ] && [ "$run_status" -eq 0 ]
