#!/usr/bin/env bash
# `make fuzz [FUZZ_SECONDS=N]`: builds every fuzz/fuzz_*.c against the library compiled by
# clang with libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/), and
# runs each target N seconds (default 200) from a seed corpus of the repository's own
# cases, meshes and test data. A crash, leak, UB report or timeout stops that target with
# its input saved in build-fuzz/findings/; the script exits 1 if any target found one.
# Kept apart from the main build: clang is needed only here (installed when missing).
set -eu
cd "$(dirname "$0")/.."
secs=${1:-200}
B=build-fuzz
FUZZ_PKGS="clang" bash scripts/install-deps.sh
mkdir -p "$B/obj" "$B/findings"
CFLAGS="-std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -Wall -Wextra -fno-omit-frame-pointer"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
INC="-Isrc -I/usr/include/suitesparse"
LIBS="-lcholmod -lsuitesparseconfig -ldmumps_seq -lmumps_common_seq -lmpiseq_seq -lpord_seq -llapacke -llapack -lopenblas -lfftw3 -lsqlite3 -lm"
objs=()
for src in $(find src -name '*.c' ! -path src/cli/main.c | sort); do
  o="$B/obj/${src//\//_}.o"
  if [ ! -e "$o" ] || [ "$src" -nt "$o" ]; then
    clang $CFLAGS $SAN -fsanitize=fuzzer-no-link $INC -c "$src" -o "$o"
  fi
  objs+=("$o")
done
status=0
for t in fuzz/fuzz_*.c; do
  name=$(basename "$t" .c)
  clang $CFLAGS $SAN -fsanitize=fuzzer $INC "$t" "${objs[@]}" $LIBS -o "$B/$name"
  corpus="$B/corpus/$name"; mkdir -p "$corpus"
  seeds="fuzz/seeds/$name"
  case $name in
    fuzz_toml_case) find cases tests/data -name '*.toml' -exec cp {} "$corpus/" \; ;;
    fuzz_inp) find tests/data -name '*.inp' -size -64k -exec cp {} "$corpus/" \; ;;
    fuzz_series) find cases tests/data -name '*.csv' -size -64k -exec cp {} "$corpus/" \;
                 find tests/data -name '*.uff' -size -64k -exec cp {} "$corpus/" \; ;;
  esac
  [ -d "$seeds" ] && cp "$seeds"/* "$corpus/" 2>/dev/null || true
  echo "fuzz: $name for ${secs} s" >&2
  if ! ASAN_OPTIONS=detect_leaks=1 "$B/$name" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$B/findings/$name-" "$corpus" 2>"$B/$name.log"; then
    echo "fuzz: $name FOUND something: see $B/$name.log and $B/findings/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|cov: " "$B/$name.log" | tail -4 >&2 || true
done
exit $status
