#!/usr/bin/env bash
# Bad input to `fehybrid transient` is exit status 2 with a message that names the key,
# the file or the option, and leaves no output folder behind it half-written.
source tests/lib.sh
plan 13
OUT="$TESTS_OUT/transient_errors"; rm -rf "$OUT"; mkdir -p "$OUT"
C=cases/case_loose.toml
expect_exit "a probe set the mesh lacks names the key and the set" 2 'transient.probes.*"NOPE"' -- \
  "$FEHYBRID" transient $C --set 'transient.probes=["S", "NOPE"]' -o "$OUT/a"
expect_exit "modal damping with the direct method is refused" 2 'damping = "modal" needs method = "modal"' -- \
  "$FEHYBRID" transient $C --set 'transient.damping="modal"' -o "$OUT/b"
expect_exit "a time step out of range names the key" 2 'transient.dt_s.*out of range' -- \
  "$FEHYBRID" transient $C --set transient.dt_s=0.5 -o "$OUT/c"
expect_exit "an end after the hoist's end is refused" 2 'transient.end_s = 5 is after the hoist' -- \
  "$FEHYBRID" transient $C --set transient.end_s=5 -o "$OUT/d"
expect_exit "an unknown drive option" 2 "displacement, force or coupled" -- "$FEHYBRID" transient $C --drive rope
expect_exit "an unknown method option" 2 "direct or modal" -- "$FEHYBRID" transient $C --method fast
expect_exit "an unknown [transient] key gets a suggestion" 2 "unknown key 'transient.dt'.*did you mean 'dt_s'" -- \
  "$FEHYBRID" transient $C --set transient.dt=0.001
expect_exit "HHT alpha out of [-1/3, 0]" 2 'transient.hht_alpha.*out of range' -- \
  "$FEHYBRID" transient $C --set transient.hht_alpha=-0.5
printf '*NODE\n1, 0, 0, 0\n*STEP\n*STATIC\n*END STEP\n' >"$OUT/static.inp"
expect_exit "a deck without a dynamic step" 2 'no \*DYNAMIC or \*MODAL DYNAMIC step' -- "$FEHYBRID" transient "$OUT/static.inp" -o "$OUT/e"
cat >"$OUT/noprint.inp" <<'INP'
*NODE
1, 0, 0, 0
2, 1, 0, 0
*ELEMENT, TYPE=MASS, ELSET=M
1, 2
*MASS, ELSET=M
1.
*ELEMENT, TYPE=SPRING2, ELSET=K
2, 1, 2
*SPRING, ELSET=K
3, 3
100.
*BOUNDARY
1, 1, 6
2, 1, 2
*STEP
*DYNAMIC, DIRECT
0.01, 0.1
*CLOAD
2, 3, 1.
*END STEP
INP
expect_exit "a deck that prints no node set" 2 'no \*NODE PRINT or \*NODE OUTPUT' -- "$FEHYBRID" transient "$OUT/noprint.inp" -o "$OUT/f"
expect_exit "--drive is for a case file" 2 'are for a case file' -- "$FEHYBRID" transient "$OUT/noprint.inp" --drive force
check "no output folder was left by the refused runs" bash -c "! ls '$OUT'/a/*.csv '$OUT'/b/*.csv '$OUT'/c/*.csv '$OUT'/d/*.csv 2>/dev/null | grep -q ."
check "a run shorter than the lift-off still writes its JSON (no infinite reading)" bash -c "
  '$FEHYBRID' transient $C --drive force --set transient.end_s=0.02 -o '$OUT/short' >/dev/null 2>&1 && test -s '$OUT/short/transient.json'"
