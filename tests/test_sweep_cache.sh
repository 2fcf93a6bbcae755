#!/usr/bin/env bash
# The sweep's FE cache (src/pipeline/study/study_cache.c): cases that share the mesh and
# the FE settings share the transient's assembly, factorisation and modes. On the girder of
# tests/data/transient/girder_sdof.inp (the hoist's drum hung on it, force drive, modal
# method; milliseconds a case): the first case computes the modes, the next ones reuse them
# (table column fe_modes, from the case's own counters), every reused result equals a
# separate `fehybrid transient` run that computes everything itself, a corrupted, truncated
# or stale modes.bin is refused and recomputed, two workers compute one configuration's
# modes once, and a parameter of the FE model (m3) makes one cache entry per value. Then
# the displacement drive on the coarse bridge (the free structure's static vectors and the
# enforced-motion coupling reused too), against its own uncached run.
source tests/lib.sh
plan 13
root=$PWD
dir="$TESTS_OUT/sweep_cache"
rm -rf "$dir"; mkdir -p "$dir"
cd "$dir" || exit 1
q() { sqlite3 "$1/results.sqlite" "$2"; }
cp "$root/tests/data/transient/girder_case.toml" "$root/tests/data/transient/girder_sdof.inp" .
cat > s.toml <<'EOF'
[sweep]
case = "girder_case.toml"
figures = ["transient.dynamic_factor", "transient.probes.S.peak_accel_m_s2[2]", "transient.timing.modes_s"]
set = ["transient.method=\"modal\"", "transient.drive=\"force\"", "transient.nmodes=3", "transient.end_s=0.3"]
[vary]
"hoist.m2" = [1200, 1800, 2400]
EOF
same_as_own_run() {   # DIR ID M2 DRIVE [CASE] [MORE --set...]: the table's figure = an uncached run's
  local d="$1" id="$2" m2="$3" drive="$4" case="${5:-girder_case.toml}"; shift 5
  local ref; ref=$("$FEHYBRID" transient "$case" --method modal --drive "$drive" --set "hoist.m2=$m2" "$@" --json 2>/dev/null)
  python3 -c "import json,sys; d=json.loads(sys.argv[1]); a=float(sys.argv[2]); b=float(sys.argv[3])
sys.exit(0 if abs(a-d['dynamic_factor']) <= 1e-12*abs(a) and abs(b-d['probes']['S']['peak_accel_m_s2'][2]) <= 1e-12*abs(b) else 1)" \
    "$ref" "$(q "$d" "SELECT \"transient.dynamic_factor\" FROM cases WHERE id = '$id'")" \
    "$(q "$d" "SELECT \"transient.probes.S.peak_accel_m_s2[2]\" FROM cases WHERE id = '$id'")"
}

# 1-4: one worker: computed once, reused after, results as uncached
"$FEHYBRID" sweep s.toml -o j1 -j 1 >/dev/null 2>&1
# (the factor is not kept: each case borders its own from the study's shared bare LL^T, as
# the plain study does, so a case's results are the plain study's bit for bit)
check "-j 1: the first case computes the modes, the next two reuse them, each factor bordered from the bare LL^T" test \
  "$(q j1 "SELECT group_concat(fe_modes || '/' || fe_factor_reused, ' ') FROM (SELECT * FROM cases ORDER BY idx)") $(
     cat j1/cases/*/transient/transient.json | grep -c '"factor_shared": true')" = "computed/0 memory/0 memory/0 3"
ok=1
while IFS='|' read -r id m2; do
  same_as_own_run j1 "$id" "$m2" force girder_case.toml --set transient.nmodes=3 --set transient.end_s=0.3 || ok=0
done < <(q j1 "SELECT id, \"hoist.m2\" FROM cases")
check "every case with reused FE work equals its own uncached 'fehybrid transient' run (1e-12)" test "$ok" = 1
modes=$(ls j1/fe_cache/*/modes.bin 2>/dev/null | head -1)
check "the modes are on disk: DIR/fe_cache/KEY/modes.bin, magic FHFECAC1" test -n "$modes" -a "$(head -c 8 "$modes" 2>/dev/null)" = FHFECAC1
check "the reused cases' transient.timing.modes_s is (nearly) zero" test \
  "$(q j1 "SELECT count(*) FROM cases WHERE fe_modes = 'memory' AND \"transient.timing.modes_s\" < 1e-4")" = 2

# 5-7: a damaged cache file is refused and recomputed (a case rerun on resume, in a new process)
rerun() {   # DIR: the first case's folder removed, so --resume runs it again
  rm -rf "$1/cases/$(q "$1" 'SELECT id FROM cases WHERE idx = 0')"
  "$FEHYBRID" sweep s.toml -o "$1" --resume >/dev/null 2>&1
}
cp -r j1 corrupt
m=$(ls corrupt/fe_cache/*/modes.bin)
# one byte of the last mode shape's (the payload's end) flipped
python3 -c "import sys; p=sys.argv[1]; b=bytearray(open(p,'rb').read()); b[len(b) - 9] ^= 0x55; open(p,'wb').write(b)" "$m"
before=$(q corrupt "SELECT \"transient.dynamic_factor\" FROM cases WHERE idx = 0")
rerun corrupt
check "a corrupted modes.bin is refused (checksum) and the modes recomputed, same result" test \
  "$(q corrupt "SELECT fe_modes || ' ' || fe_rejected || ' ' || (fe_reject_msg LIKE '%checksum%') || ' ' || \"transient.dynamic_factor\" FROM cases WHERE idx = 0")" \
  = "computed 1 1 $before"
cp -r j1 trunc
m=$(ls trunc/fe_cache/*/modes.bin)
head -c 100 "$m" > "$m.x" && mv "$m.x" "$m"
rerun trunc
check "a truncated modes.bin is refused and recomputed" test \
  "$(q trunc "SELECT fe_modes || ' ' || (fe_reject_msg LIKE '%truncated%') FROM cases WHERE idx = 0")" = "computed 1"
rerun j1
check "an intact modes.bin is read back by a new process (fe_modes = disk), nothing refused" test \
  "$(q j1 "SELECT fe_modes || ' ' || fe_rejected FROM cases WHERE idx = 0")" = "disk 0"

# 8-9: two workers compute one configuration once; an FE parameter makes one entry per value
"$FEHYBRID" sweep s.toml -o j2 -j 2 >/dev/null 2>&1
check "-j 2: the modes computed by one worker only, the other reads them (disk) or keeps them (memory)" test \
  "$(q j2 "SELECT sum(fe_modes = 'computed') || ' ' || sum(fe_modes IN ('disk', 'memory')) FROM cases")" = "1 2"
sed 's/"hoist.m2" = \[1200, 1800, 2400\]/"hoist.m3" = [200, 280]\n"hoist.m2" = [1200, 1800]/' s.toml > s_m3.toml
"$FEHYBRID" sweep s_m3.toml -o m3 -j 1 >/dev/null 2>&1
check "varying m3 (part of the FE model): two modes.bin, each computed once" test \
  "$(ls m3/fe_cache/*/modes.bin | wc -l) $(q m3 "SELECT sum(fe_modes = 'computed') FROM cases")" = "2 2"
m=$(ls m3/fe_cache/*/modes.bin | head -1); other=$(ls m3/fe_cache/*/modes.bin | tail -1)
cp "$m" "$other"
rm -rf m3/cases/*
"$FEHYBRID" sweep s_m3.toml -o m3 --resume >/dev/null 2>&1
check "a modes.bin of another configuration is refused as stale" test \
  "$(q m3 "SELECT count(*) FROM cases WHERE fe_reject_msg LIKE '%stale: another key%'")" -ge 1

# 10-12: the displacement drive on the coarse bridge
cat > bridge.toml <<EOF
[sweep]
case = "$root/cases/case_loose.toml"
figures = ["transient.dynamic_factor", "transient.probes.S.peak_accel_m_s2[2]", "lumped.en13001.phi2", "lumped.dynamic_factor"]
set = ["transient.method=\"modal\"", "transient.drive=\"displacement\"", "transient.nmodes=10", "transient.end_s=0.05"]
[vary]
"hoist.m2" = [1500, 2100]
EOF
"$FEHYBRID" sweep bridge.toml -o bridge -j 1 >/dev/null 2>&1
check "coarse bridge, displacement drive: the second case reuses modes and factor" test \
  "$(q bridge "SELECT group_concat(fe_modes || '/' || fe_factor_reused, ' ') FROM (SELECT * FROM cases ORDER BY idx)")" = \
  "computed/0 memory/1"
id=$(q bridge "SELECT id FROM cases WHERE idx = 1")
check "its result equals its own uncached run" same_as_own_run bridge "$id" 2100 displacement "$root/cases/case_loose.toml" \
  --set transient.nmodes=10 --set transient.end_s=0.05
check "report.html plots the dynamic factor and the peak acceleration at S" test "$(grep -c '<svg' bridge/report.html)" = 2
