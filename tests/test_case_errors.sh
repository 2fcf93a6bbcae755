#!/usr/bin/env bash
# Bad case files through the command line: every kind of error exits 2 and names
# file:line:column and the key; a failed run writes no output file.
source tests/lib.sh
plan 23
D="$TESTS_OUT/case_errors"
rm -rf "$D"; mkdir -p "$D"

# write NAME CONTENT: a case file in $D
write() { printf '%b' "$2" > "$D/$1.toml"; }

write typo '[drive]\nkind = "speed_limited"\ntorqe_nm = 5000\n'
expect_exit case_error_unknown_key_suggests 2 "typo.toml:3:1: unknown key 'drive.torqe_nm' \(did you mean 'torque_nm'\?\)" -- "$FEHYBRID" lumped "$D/typo.toml"
write wrongtable '[hoist]\nkind = "ramp"\n'
expect_exit case_error_key_in_wrong_table 2 "wrongtable.toml:2:1: unknown key 'hoist.kind' \(it belongs in \[drive\]\)" -- "$FEHYBRID" lumped "$D/wrongtable.toml"
write table '[hoists]\nm1 = 5000\n'
expect_exit case_error_unknown_table_suggests 2 "table.toml:1:2: unknown table \[hoists\] \(did you mean \[hoist\]\?\)" -- "$FEHYBRID" lumped "$D/table.toml"
write type '[hoist]\nm2 = "heavy"\n'
expect_exit case_error_wrong_type 2 'type.toml:2:6: hoist.m2: expected a number, found a string' -- "$FEHYBRID" lumped "$D/type.toml"
write inttype '[structure]\nnev = 10.5\n'
expect_exit case_error_float_for_integer 2 'inttype.toml:2:7: structure.nev: expected an integer, found a float' -- "$FEHYBRID" lumped "$D/inttype.toml"
write missing '[hoist]\nm1 =\n'
expect_exit case_error_missing_value 2 "missing.toml:2:5: missing value for the key 'm1'" -- "$FEHYBRID" lumped "$D/missing.toml"
write negmass '[hoist]\nm1 = -5000\n'
expect_exit case_error_negative_mass 2 'negmass.toml:2:6: hoist.m1 = -5000 is out of range: must be > 0' -- "$FEHYBRID" lumped "$D/negmass.toml"
write zeta '[hoist]\nzeta = 1.2\n'
expect_exit case_error_zeta_range 2 'zeta.toml:2:8: hoist.zeta = 1.2 is out of range: must lie in \[0, 1\]' -- "$FEHYBRID" lumped "$D/zeta.toml"
write pre '[startup]\nmode = "tensioned"\npretension = 0\n'
expect_exit case_error_pretension_range 2 'pre.toml:3:14: startup.pretension = 0 is out of range: must lie in \(0, 1\]' -- "$FEHYBRID" lumped "$D/pre.toml"
write nan '[hoist]\nc1 = nan\n'
expect_exit case_error_nan_value 2 'nan.toml:2:6: hoist.c1 = nan is out of range' -- "$FEHYBRID" lumped "$D/nan.toml"
write enum '[drive]\nkind = "turbo"\n'
expect_exit case_error_bad_choice 2 'enum.toml:2:8: drive.kind = "turbo" is not one of "constant_torque", "speed_limited", "ramp", "induction"' -- "$FEHYBRID" lumped "$D/enum.toml"
write hc '[en13001]\nhoisting_class = "HC7"\n'
expect_exit case_error_hoisting_class 2 'hc.toml:2:18: en13001.hoisting_class = "HC7" is not one of' -- "$FEHYBRID" lumped "$D/hc.toml"
write both '[drive]\ntorque_nm = 4000\ntorque_factor = 2\n'
expect_exit case_error_torque_twice 2 'both.toml:3:1: drive.torque_factor: give either torque_nm \(line 2\)' -- "$FEHYBRID" lumped "$D/both.toml"
write malformed '[simulation]\nduration_s = 2.0.0\n'
expect_exit case_error_malformed_toml 2 "malformed.toml:2:14: '2.0.0' is not a valid number" -- "$FEHYBRID" lumped "$D/malformed.toml"
write unterminated '[structure]\nmesh = "a.inp\n'
expect_exit case_error_unterminated_string 2 'unterminated.toml:2:8: unterminated string' -- "$FEHYBRID" lumped "$D/unterminated.toml"
write creep '[en13001]\ndrive_class = "HD2"\n'
expect_exit case_error_creep_speed_needed 2 'creep.toml: en13001.creep_speed_m_s: drive class HD2 needs a creep speed' -- "$FEHYBRID" lumped "$D/creep.toml"
write rope '[simulation]\nduration_s = 100\n'
expect_exit case_error_rope_wound_in 2 'simulation.duration_s = 100: the drum would wind in the whole rope' -- "$FEHYBRID" lumped "$D/rope.toml"
expect_exit case_error_missing_file 2 'nothere.toml: cannot open' -- "$FEHYBRID" lumped "$D/nothere.toml"
expect_exit case_error_bad_override 2 "override 'hoist.m3=-1': hoist.m3 = -1 is out of range" -- "$FEHYBRID" lumped cases/case_loose.toml --set hoist.m3=-1
expect_exit case_error_usage 2 'unknown option' -- "$FEHYBRID" lumped cases/case_loose.toml --frobnicate

# a bad case leaves no output behind, neither from lumped -o nor from run
"$FEHYBRID" lumped "$D/zeta.toml" -o "$D/out_lumped" >/dev/null 2>&1
check case_error_lumped_writes_nothing test ! -e "$D/out_lumped"
"$FEHYBRID" run "$D/negmass.toml" -o "$D/out_run" >/dev/null 2>&1
check case_error_run_writes_nothing test ! -e "$D/out_run"
"$FEHYBRID" "$D/typo.toml" -o "$D/out_run2" >/dev/null 2>&1; rc=$?
check case_error_bare_case_exit_2 test "$rc" -eq 2
