# pi is written once, in src/util/fh_math.h (FH_PI): no other literal, macro or constant
# for it in the C sources of src/ and tests/, and FH_PI's digits round to acos(-1).
source tests/lib.sh
plan 3
sources() {
  find src tests bench -name '*.[ch]' ! -path src/util/fh_math.h | sort
}
literals=$(sources | xargs grep -nE '3\.14159|6\.28318|1\.57079|\bM_PI\b|acos *\( *-1' )
check "pi_no_literal_outside_fh_math" test -z "$literals"
[ -n "$literals" ] && printf '%s\n' "$literals" | sed 's/^/    /'
# a macro or constant named for pi whose value is a number (TWO_PI as 2 * FH_PI is fine)
defs=$(sources | xargs grep -nE '#define +[A-Za-z_]*PI +[0-9.]+|\b(pi|PI|[A-Za-z_]*_PI) *= *[0-9.]+' )
check "pi_no_constant_outside_fh_math" test -z "$defs"
[ -n "$defs" ] && printf '%s\n' "$defs" | sed 's/^/    /'
lit=$(sed -n 's/^#define FH_PI \([0-9.]*\)$/\1/p' src/util/fh_math.h 2>/dev/null)
check "fh_pi_is_acos_minus_1" awk -v x="$lit" 'BEGIN { exit !(x != "" && x + 0 == atan2(0, -1)) }'
