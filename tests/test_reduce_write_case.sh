#!/usr/bin/env bash
# `fehybrid reduce --write-case CASE.toml` edits a file the user wrote: it must change the
# values of m1, c1, b1 in [hoist] and nothing else (comments, quoted and dotted keys and
# the other tables byte for byte), refuse (exit 2, naming the file, touching nothing) a
# file that exists but cannot be read or parsed, and, killed at any moment, leave the
# case either as it was or as edited, whole. The oracle for every edit is the expected
# text written out below by hand; the values are the closed form of a spring k = 4e5 N/m
# and a mass m = 250 kg: c1 = k, m1 = m, b1 = 2 zeta sqrt(k m) = 2 * 0.076 * 1e4 = 1520.
source tests/lib.sh
plan 28
out="$TESTS_OUT/reduce_write_case"; rm -rf "$out"; mkdir -p "$out"
F="$FEHYBRID"; case "$F" in /*) ;; *) F="$PWD/$F" ;; esac
cp tests/data/inp/sdof_tip.inp "$out/sdof.inp"   # 250 kg on 4e5 N/m in z at TIP
cd "$out" || exit 1
note='# fehybrid reduce sdof.inp --at TIP'
write_case() { "$F" reduce sdof.inp --at TIP --nev 1 --write-case "$@"; }
# same FILE TEXT: the file holds exactly TEXT (printf %b, so \n ends lines)
same() { printf '%b' "$2" | cmp -s - "$1"; }
no_temporaries() { ! ls -a "${1:-.}" | grep -q '\.tmp-'; }

# 1. a [hoist] table among others, with comments, quoted keys, a user's note (kept), an
#    earlier fehybrid note (replaced) and a missing key (added after the table's last value)
before='# a case written by hand\ntitle = "keep me"   # title\n\n[startup]            # before [hoist]\nmode = "loose"\n"slack_m" = 0.02     # a quoted key\n\n[hoist]   # the hoist\nm2 = 1800\n"m1" = 1          # my own note on m1\nc1 = 2 # fehybrid reduce old.inp --at X\n\n[drive]\nkind = "speed_limited"\n'"'torque_factor'"' = 2   # literal-quoted key\n\n# a comment before the last table\n[simulation]\nduration_s = 0.5\n'
after='# a case written by hand\ntitle = "keep me"   # title\n\n[startup]            # before [hoist]\nmode = "loose"\n"slack_m" = 0.02     # a quoted key\n\n[hoist]   # the hoist\nm2 = 1800\n"m1" = 250          # my own note on m1\nc1 = 400000   '"$note"'\nb1 = 1520   '"$note"'\n\n[drive]\nkind = "speed_limited"\n'"'torque_factor'"' = 2   # literal-quoted key\n\n# a comment before the last table\n[simulation]\nduration_s = 0.5\n'
printf '%b' "$before" > header.toml
write_case header.toml > /dev/null 2> header.err
check "[hoist] among other tables: only m1, c1, b1 change, comments and quoted keys kept ($(head -c 200 header.err))" \
  same header.toml "$after"
cp header.toml header2.toml; write_case header2.toml > /dev/null 2>&1
check "writing the same values again changes nothing" cmp -s header.toml header2.toml

# 2. [hoist] made of dotted keys at the top level (no [hoist] header may follow them)
before='# dotted\nhoist.m2 = 1800 # kg\nhoist."m1" = 1\nhoist . b1 = 3   # damping\n\n[startup]\nmode = "loose"\n'
after='# dotted\nhoist.m2 = 1800 # kg\nhoist."m1" = 250   '"$note"'\nhoist . b1 = 1520   # damping\nhoist.c1 = 400000   '"$note"'\n\n[startup]\nmode = "loose"\n'
printf '%b' "$before" > dotted.toml
write_case dotted.toml > /dev/null 2> dotted.err
check "dotted hoist.* keys: replaced in place, the missing one added as hoist.c1 ($(head -c 200 dotted.err))" \
  same dotted.toml "$after"

# 3. no [hoist]: appended at the end (a last line without its newline gets one); no file: created
printf 'title = "t"\n[startup]\nmode = "loose"' > nohoist.toml
write_case nohoist.toml > /dev/null 2>&1
check "no [hoist] table: appended after the rest, which is kept" \
  same nohoist.toml 'title = "t"\n[startup]\nmode = "loose"\n\n[hoist]\nm1 = 250   '"$note"'\nc1 = 400000   '"$note"'\nb1 = 1520   '"$note"'\n'
write_case fresh.toml > /dev/null 2>&1
check "a case that does not exist is created with just [hoist]" \
  same fresh.toml '[hoist]\nm1 = 250   '"$note"'\nc1 = 400000   '"$note"'\nb1 = 1520   '"$note"'\n'
check "the edited cases run (fehybrid lumped reads them)" \
  eval '"$F" lumped header.toml -o lh --json > /dev/null 2>&1 && "$F" lumped dotted.toml -o ld --set simulation.duration_s=0.5 --json > /dev/null 2>&1'

# 4. a symbolic link is followed (the link stays a link); the file's mode is kept
mkdir real; printf '[hoist]\nm1 = 1\n' > real/case.toml; ln -s real/case.toml link.toml
write_case link.toml > /dev/null 2>&1
check "a symbolic link stays a link and the file it names is edited" \
  eval 'test -L link.toml && grep -q "^m1 = 250 " real/case.toml'
printf '[hoist]\nm1 = 1\n' > private.toml; chmod 600 private.toml
write_case private.toml > /dev/null 2>&1
check "the case's mode (600) is kept" eval 'grep -q "^m1 = 250 " private.toml && test "$(stat -c %a private.toml)" = 600'


# 5. refusals: exit 2, the message names the file, nothing is touched or left behind
mkdir dir.toml
expect_exit "a folder in place of the case: exit 2 naming it" 2 "dir.toml" -- write_case dir.toml
check "the folder is left as it was, no temporary beside it" eval 'test -d dir.toml && test -z "$(ls -A dir.toml)" && no_temporaries'
printf 'not a folder\n' > afile
expect_exit "a path through a file (afile/case.toml): exit 2 naming it" 2 "afile/case.toml" -- write_case afile/case.toml
check "the file in the way is left as it was" eval 'same afile "not a folder\n" && no_temporaries'
printf '[hoist]\nm1 = 1\nc1 = \n# the rest\n' > bad.toml; cp bad.toml bad.orig
expect_exit "a case that does not parse: exit 2 naming file:line" 2 "bad.toml:3:" -- write_case bad.toml
check "the unparsable case is left byte for byte" eval 'cmp -s bad.toml bad.orig && no_temporaries'
printf '[hoist]\nm1 = 1\n"m 1" = 3   # not a key of [hoist]\n' > unknown.toml; cp unknown.toml unknown.orig
expect_exit "a case the case reader refuses (unknown key): exit 2 naming it" 2 "unknown.toml:3:1: unknown key" -- write_case unknown.toml
check "the refused case is left byte for byte, no temporary left" eval 'cmp -s unknown.toml unknown.orig && no_temporaries'
printf 'a.b = 1\n[a]\n' > reopen.toml
expect_exit "a case the TOML reader refuses (a table reopened): exit 2" 2 "reopen.toml:2:1:.*dotted keys" -- write_case reopen.toml
# a file without read permission; as root permissions do not stop reading, so the run
# drops to the nobody user (setpriv), in a folder anyone may write to (where the old
# code replaced the unreadable case with one holding only [hoist]). nobody may not reach
# the checkout (a clone under a private folder): that run works in a public scratch
# folder of its own, with a copy of the binary and the model.
pub=.
as=""
if [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null; then
  as="setpriv --reuid=65534 --regid=65534 --clear-groups"
  pub=$(mktemp -d /tmp/fehybrid_unreadable.XXXXXX); chmod 755 "$pub"; cp "$F" "$pub/fehybrid"; cp sdof.inp "$pub/"
fi
Fl="$F"; [ "$pub" != . ] && Fl="$pub/fehybrid"
mkdir -m 777 "$pub/locked"; printf '# precious\n[hoist]\nm1 = 1\n' > "$pub/locked/case.toml"; cp "$pub/locked/case.toml" locked.orig
chmod 000 "$pub/locked/case.toml"
if [ "$(id -u)" -eq 0 ] && ! { [ -n "$as" ] && $as test -r "$pub/sdof.inp" && $as test -x "$Fl"; }; then
  skip "an unreadable case: exit 2" "running as root without setpriv"
  skip "the unreadable case is left as it was" "as above"
else
  expect_exit "an unreadable case (mode 000): exit 2 naming it" 2 "locked/case.toml.*ermission" -- \
    bash -c "cd '$pub' && $as '$Fl' reduce sdof.inp --at TIP --nev 1 --write-case locked/case.toml"
  check "the unreadable case is left as it was" eval 'cmp -s "$pub/locked/case.toml" locked.orig && no_temporaries "$pub/locked"'
fi
chmod 644 "$pub/locked/case.toml"
[ "$pub" != . ] && rm -rf "$pub"

# 6. killed at random moments (SIGKILL, from 1 ms to 2.5 times a whole run) the case is
#    always the old text or the new one, whole; a big case makes the write take a while
pad=$(awk 'BEGIN { for (i = 1; i <= 3000; i++) printf "# padding line %d, so that writing the case takes a while\\n", i }')
printf '%b' "$pad[hoist]\nm1 = 1\nc1 = 2\nb1 = 3\n\n[startup]\nmode = \"loose\"\n" > big.old
printf '%b' "$pad[hoist]\nm1 = 250   $note\nc1 = 400000   $note\nb1 = 1520   $note\n\n[startup]\nmode = \"loose\"\n" > big.new
mkdir kill; cp big.old kill/case.toml
t0=$(date +%s%N); write_case kill/case.toml > /dev/null 2>&1; t1=$(date +%s%N)
check "an uncut run on the big case gives the new text" cmp -s kill/case.toml big.new
run_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", (b - a) / 1e9 }')
n_old=0; n_new=0; n_bad=0; stray=""
for i in $(seq 20); do
  cp big.old kill/case.toml
  # spread from 1 ms (before anything is written) to 2.5 whole runs, jittered
  d=$(awk -v s="$run_s" -v i="$i" 'BEGIN { srand(i * 7919 + 1); printf "%.4f", 0.001 + 2.5 * s * (i - 1 + rand()) / 20 }')
  { timeout -s KILL "$d" "$F" reduce sdof.inp --at TIP --nev 1 --write-case kill/case.toml > /dev/null; } 2> /dev/null
  if cmp -s kill/case.toml big.old; then n_old=$((n_old + 1))
  elif cmp -s kill/case.toml big.new; then n_new=$((n_new + 1))
  else n_bad=$((n_bad + 1)); cp kill/case.toml "bad_$i.toml"; fi
  for f in kill/* kill/.[!.]*; do
    [ -e "$f" ] || continue
    case "${f#kill/}" in case.toml|case.toml.tmp-??????) ;; *) stray="$stray ${f#kill/}" ;; esac
  done
done
check "20 kills (run $run_s s): the case is old ($n_old) or new ($n_new), never cut ($n_bad)" test "$n_bad" -eq 0
check "the kills landed both before and after the rename (old $n_old, new $n_new)" test "$n_old" -gt 0 -a "$n_new" -gt 0
check "nothing a kill leaves can be taken for the case (only case.toml.tmp-XXXXXX:${stray:- none})" test -z "$stray"
# a stale temporary is removed by the next run; a file that only resembles one is not
cp big.old kill/case.toml; : > kill/case.toml.tmp-AbC123; : > kill/case.toml.tmp-keep; : > kill/case.toml.bak
write_case kill/case.toml > /dev/null 2>&1
check "the next whole run gives the new text" cmp -s kill/case.toml big.new
check "and removes the temporaries killed runs left" eval '! ls kill | grep -Eq "^case\.toml\.tmp-[A-Za-z0-9]{6}$"'
check "but not files that only look like them" test -e kill/case.toml.tmp-keep -a -e kill/case.toml.bak
rm -f kill/case.toml.tmp-keep kill/case.toml.bak

# 7. what reduce reports and what the file holds agree, and the edit touched nothing else
write_case header.toml --json > w.json 2> w.err
check "stderr says where the values went" grep -q "wrote m1, c1, b1 into \[hoist\] of header.toml" w.err
num() { awk -v k="\"$1\"" -F': *' '$1 ~ k { gsub(/[ ,]/, "", $2); print $2; exit }' "$2"; }
check "the JSON's m1, c1, b1 round to the values written (9 digits)" \
  test "$(printf '%.9g %.9g %.9g' "$(num m1_kg w.json)" "$(num c1_n_per_m w.json)" "$(num b1_n_s_per_m w.json)")" = "250 400000 1520"
