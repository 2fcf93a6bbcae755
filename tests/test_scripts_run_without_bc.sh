#!/usr/bin/env bash
# The test scripts need no bc (scripts/install-deps.sh does not install it): none pipes
# into it, and test_modes_cli.sh, which once wrote its mesh with bc, keeps its plan and
# passes under tests/run.sh with a bc on the PATH that only fails.
source tests/lib.sh
plan 2
R="$TESTS_OUT/without_bc"; rm -rf "$R"; mkdir -p "$R/bin" "$R/scripts"
uses=$(grep -nE '\|[[:space:]]*bc\b|\bbc[[:space:]]+-[a-z]' tests/*.sh | grep -v '^tests/test_scripts_run_without_bc.sh:')
check "no_test_script_calls_bc" test -z "$uses"
[ -n "$uses" ] && printf '%s\n' "$uses" | sed 's/^/    /'
printf '#!/bin/sh\necho "bc: not installed" >&2\nexit 127\n' > "$R/bin/bc"; chmod +x "$R/bin/bc"
cp tests/test_modes_cli.sh "$R/scripts/"
PATH="$R/bin:$PATH" TESTS_SCRIPTS_DIR="$R/scripts" TESTS_OUT="$R/out" bash tests/run.sh > "$R/run.txt" 2>&1
rc=$?
check "modes_cli_passes_with_a_failing_bc ($(tail -n 1 "$R/run.txt"))" \
  test "$rc" -eq 0 -a "$(grep -c '^test_modes_cli.sh ' "$R/run.txt")" -eq 1
[ "$rc" -eq 0 ] || sed 's/^/    | /' "$R/run.txt" | head -30
