#!/usr/bin/env bash
# A model whose factorisation will not fit is refused before the numeric factorisation,
# from the symbolic analysis, with its sizes: equations, nnz(K), the predicted nnz(L) and
# flops, the memory needed and the memory available. The limit is lowered artificially
# (FEHYBRID_MEM_AVAILABLE) below what the coarse bridge needs (tens of MiB), so the check
# runs in a second: modes (CHOLMOD LL^T), modes with a shift (MUMPS LDL^T) and static are
# refused with exit 1 and the message; a generous limit lets the same run through. Also
# the --ordering option (and [structure] ordering) of modes and static: amd, metis and
# nesdis give the default (best) run's frequencies to 1e-9 (an ordering changes only the
# rounding), a bad name is exit 2 naming it, and -h shows the option.
source tests/lib.sh
plan 10
T="$TESTS_OUT/factor_memory_limit"; rm -rf "$T"; mkdir -p "$T"
mesh=meshes/bridge_coarse.inp
sizes='will not fit in memory: 23603 equations, nnz\(K\) = [0-9]+; the %s analysis \([A-Za-z]+ ordering\) predicts nnz\(L\) = [0-9.e+]+ entries and [0-9.e+-]+ GFLOP; the numeric factorisation needs about [0-9.]+ MiB, 10 MiB available \(FEHYBRID_MEM_AVAILABLE\)'
# shellcheck disable=SC2059
expect_exit "modes_llt_refused_with_sizes" 1 "$(printf "$sizes" 'CHOLMOD LL\^T')" -- \
  env FEHYBRID_MEM_AVAILABLE=10M "$FEHYBRID" modes "$mesh" --json
# shellcheck disable=SC2059
expect_exit "modes_shifted_ldlt_refused_with_sizes" 1 "$(printf "$sizes" 'MUMPS LDL\^T')" -- \
  env FEHYBRID_MEM_AVAILABLE=10M "$FEHYBRID" modes "$mesh" --shift 1 --json
{ sed -n '1,/^\*STEP/p' "$mesh" | sed '$d'
  printf '*STEP\n*STATIC\n*CLOAD\nTROLLEY, 3, -20000\n*END STEP\n'; } > "$T/static.inp"
# shellcheck disable=SC2059
expect_exit "static_refused_with_sizes" 1 "$(printf "$sizes" 'CHOLMOD LL\^T' | sed 's/23603/23[0-9]*/')" -- \
  env FEHYBRID_MEM_AVAILABLE=10M "$FEHYBRID" static "$T/static.inp" --json -o "$T/s"
FEHYBRID_MEM_AVAILABLE=64G "$FEHYBRID" modes "$mesh" --nev 6 --json > "$T/default.json" 2> "$T/default.err"; rc=$?
check "modes_runs_under_a_generous_limit (exit $rc)" [ "$rc" -eq 0 ]
same_freq() {
  python3 - "$T/default.json" "$1" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["frequencies_hz"]; b = json.load(open(sys.argv[2]))["frequencies_hz"]
sys.exit(0 if len(a) == len(b) >= 6 and max(abs(x / y - 1) for x, y in zip(a, b)) <= 1e-9 else 1)
PY
}
ok=1
for o in amd metis nesdis; do
  "$FEHYBRID" modes "$mesh" --nev 6 --ordering "$o" --json > "$T/$o.json" 2> "$T/$o.err" && same_freq "$T/$o.json" || ok=0
done
check "orderings_amd_metis_nesdis_same_frequencies" [ "$ok" -eq 1 ]
expect_exit "bad_ordering_exit_2" 2 "modes: --ordering 'colamd': amd, metis, nesdis or best expected" -- \
  "$FEHYBRID" modes "$mesh" --ordering colamd
check "modes_help_shows_ordering" bash -c '"$FEHYBRID" modes --help | grep -q -- "--ordering NAME"'
check "static_help_shows_ordering" bash -c '"$FEHYBRID" static "$0" -h | grep -q -- "--ordering NAME"' "$T/static.inp"
sed "s|^mesh *=.*|mesh = \"$PWD/$mesh\"|; s|^\[structure\]|[structure]\nordering = \"metis\"|" cases/case_loose.toml > "$T/case.toml"
check "case_structure_ordering_accepted" bash -c '"$FEHYBRID" modes "$0" --nev 2 --json > /dev/null' "$T/case.toml"
sed "s|^\[structure\]|[structure]\nordering = \"fast\"|" "$T/case.toml" | sed '0,/^ordering = "metis"/{/^ordering = "metis"/d}' > "$T/bad.toml"
expect_exit "case_bad_ordering_exit_2_names_key" 2 'bad\.toml:[0-9]+:[0-9]+: structure\.ordering = "fast" is not one of "amd", "metis", "nesdis", "best"' -- "$FEHYBRID" modes "$T/bad.toml"
