#!/usr/bin/env bash
# Test runner: runs every compiled test program given on the command line and every
# test_*.sh script of the scripts folder (tests/, or $TESTS_SCRIPTS_DIR: test_runner.sh
# points it at a scratch folder of fake tests, so the runner under test does not run
# itself). Each program prints "PLAN: n" before its checks, then one line per check:
# "PASS: name", "FAIL: name ..." or "SKIP: name (why)".
#
# A program breaks its contract, and counts as one more failure with a line saying why,
# when it prints no plan (or a second one, or one after its first check), runs fewer or
# more checks than it planned, is killed by a signal, or exits non-zero without a FAIL
# line. So a check cannot vanish behind an early return or a crash, and a program that
# prints nothing fails.
#
# The last line is the summary CI reads: "N passed, N failed, N skipped".
set -u
cd "$(dirname "$0")/.."
: "${FEHYBRID:?FEHYBRID must name the fehybrid binary}"
export FEHYBRID
export TESTS_OUT="${TESTS_OUT:-$PWD/tests/out/${BUILD:-build}}"
scripts_dir="${TESTS_SCRIPTS_DIR:-tests}"
mkdir -p "$TESTS_OUT"
passed=0; failed=0; skipped=0; failures=""

# contract LOG RC: print one reason per breach of the plan/exit contract (none if kept).
contract() {
  local log="$1" rc="$2" plans first_plan first_check n f want
  plans=$(grep -c '^PLAN: ' "$log")
  first_plan=$(grep -n -m1 '^PLAN: ' "$log" | cut -d: -f1)
  first_check=$(grep -n -m1 -E '^(PASS|FAIL|SKIP): ' "$log" | cut -d: -f1)
  n=$(grep -c -E '^(PASS|FAIL|SKIP): ' "$log")
  f=$(grep -c '^FAIL: ' "$log")
  want=$(grep -m1 '^PLAN: ' "$log" | sed 's/^PLAN: //')
  if [ "$plans" -eq 0 ]; then
    echo "no PLAN line ($n checks run)"
  elif ! [[ "$want" =~ ^[0-9]+$ ]]; then
    echo "PLAN line is not a number: '$want'"
  elif [ "$plans" -gt 1 ]; then
    echo "$plans PLAN lines (one expected)"
  elif [ -n "$first_check" ] && [ "$first_check" -lt "$first_plan" ]; then
    echo "PLAN line after its first check"
  elif [ "$n" -ne "$want" ]; then
    echo "ran $n checks of $want planned"
  fi
  if [ "$rc" -gt 128 ]; then
    echo "killed by signal $((rc - 128)) ($(kill -l $((rc - 128)) 2>/dev/null || echo '?'))"
  elif [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    echo "exited with status $rc and no FAIL line"
  fi
}

run_one() {
  local name; name=$(basename "$1"); shift
  local log="$TESTS_OUT/$name.log"
  local t0; t0=$(date +%s.%N)
  # bash's own "Segmentation fault" notice goes into the log too, not onto the terminal
  { "$@" >"$log" 2>&1; } 2>>"$log"
  local rc=$?
  local t1; t1=$(date +%s.%N)
  local p f s why
  p=$(grep -c '^PASS: ' "$log"); f=$(grep -c '^FAIL: ' "$log"); s=$(grep -c '^SKIP: ' "$log")
  why=$(contract "$log" "$rc")
  if [ -n "$why" ]; then
    f=$((f + 1))
    printf '%s\n' "$why" | sed "s/^/RUNNER: $name: /" >>"$log"
  fi
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
  printf '%-40s %4d passed %3d failed %3d skipped  %6.2fs\n' "$name" "$p" "$f" "$s" \
    "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
  grep '^SKIP: ' "$log" | sed 's/^/    /'
  if [ "$f" -ne 0 ]; then
    grep -E '^(FAIL|RUNNER): ' "$log" | sed 's/^/    /'
    tail -n 15 "$log" | sed 's/^/    | /'
    failures="$failures $name"
  fi
}

for t in "$@"; do run_one "$t" "$t"; done
for s in "$scripts_dir"/test_*.sh; do [ -e "$s" ] && run_one "$s" bash "$s"; done
[ -n "$failures" ] && echo "failed:$failures"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
