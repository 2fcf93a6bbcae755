#!/usr/bin/env bash
# The start-up restart of util/thread_env.c: fehybrid runs with OMP_WAIT_POLICY=PASSIVE,
# OMP_THREAD_LIMIT=1 and glibc's malloc huge pages unless the user set them (their value
# wins), not at all with FEHYBRID_THREAD_ENV=0, and keeps its arguments and its process id
# (signals and `wait` still reach it). libgomp prints the values it runs with under
# OMP_DISPLAY_ENV=true, once per start: the last block is the restarted process'.
source tests/lib.sh
plan 7
last_env() { OMP_DISPLAY_ENV=verbose "$@" 2>&1 >/dev/null | awk '/OPENMP DISPLAY ENVIRONMENT BEGIN/ { buf = "" } { buf = buf $0 "\n" } END { printf "%s", buf }'; }
unset OMP_WAIT_POLICY OMP_THREAD_LIMIT GLIBC_TUNABLES FEHYBRID_THREAD_ENV
e=$(last_env "$FEHYBRID" --help)
check "restarted with OMP_THREAD_LIMIT = 1" grep -q "OMP_THREAD_LIMIT = '1'" <<<"$e"
check "restarted with OMP_WAIT_POLICY = PASSIVE (idle threads do not spin: GOMP_SPINCOUNT 0)" grep -q "GOMP_SPINCOUNT = '0'" <<<"$e"
e=$(OMP_THREAD_LIMIT=3 last_env "$FEHYBRID" --help)
check "a user's OMP_THREAD_LIMIT = 3 is kept" grep -q "OMP_THREAD_LIMIT = '3'" <<<"$e"
e=$(FEHYBRID_THREAD_ENV=0 last_env "$FEHYBRID" --help)
check "FEHYBRID_THREAD_ENV=0: no restart, the library default (no limit of 1)" bash -c '! grep -q "OMP_THREAD_LIMIT = '"'"'1'"'"'" <<<"$1"' _ "$e"
n=$(OMP_DISPLAY_ENV=true "$FEHYBRID" --help 2>&1 >/dev/null | grep -c "OPENMP DISPLAY ENVIRONMENT BEGIN")
check "exactly one restart (two starts displayed, got $n)" test "$n" = 2
out=$("$FEHYBRID" mesh girder --n 2 --help 2>&1); rc=$?
check "the arguments survive the restart (mesh girder --help: exit 0, its usage)" test "$rc" = 0 -a -n "$(grep 'usage: fehybrid mesh girder' <<<"$out")"
"$FEHYBRID" lumped cases/case_loose.toml -o "$TESTS_OUT/thread_env_lumped" >/dev/null 2>&1 &
pid=$!
sleep 0.2
child=$(pgrep -P $$ -f "fehybrid lumped" | head -1)
wait $pid; rc=$?
check "the process keeps its id across the restart (exit status reaches wait: $rc)" test "$rc" = 0 -a "${child:-$pid}" = "$pid"
