/* Writing numbers into a case file someone wrote by hand (`fehybrid reduce --write-case`
 * puts m1, c1, b1 into [hoist]). The file is the user's: every byte other than the
 * values set stays as it was, comments, quoted and dotted keys and other tables
 * included. The edit is found with the case's own TOML reader (toml.h, by the byte span
 * of each value), written to a temporary beside the file, read back and loaded with
 * fh_case_load, and only then renamed over the case; a file that exists but cannot be
 * read or parsed is refused and left alone. */
#ifndef FH_CASE_EDIT_H
#define FH_CASE_EDIT_H
#include "util/fh_error.h"

/* A trailing comment that starts with this mark was written by an earlier edit and is
 * replaced by the new note; any other comment on a value's line is kept. */
#define FH_CASE_NOTE_MARK "fehybrid "

/* The edit on text in memory: sets keys[i] = vals[i] (i < n) in the top-level table
 * named table. A key that is there has its value replaced in place (and its note, see
 * FH_CASE_NOTE_MARK; a value without a comment gets "   # note"); a key that is not is
 * added on a line of its own after the table's last value (as table.key = ... when the
 * table is made of dotted keys); a table that is not there is appended at the end.
 * note (may be NULL) must begin with FH_CASE_NOTE_MARK to be recognised next time.
 * name is used in messages. *out is malloc'd. FH_EXIT_BADINPUT when text does not parse
 * or table/key is not a place a number can go. */
int fh_case_edit_text(const char *name, const char *text, const char *table, const char *const *keys,
                      const double *vals, int n, const char *note, char **out, fh_error *err);

/* The same on the file at path, atomically: a missing file is created (its folder must
 * exist); an existing one that cannot be read (a folder, no permission, a path through
 * a file) or parsed, or whose edit would not load as a case, is FH_EXIT_BADINPUT with
 * the file untouched. A symbolic link is followed and the file it names is edited; mode
 * and owner are kept. Stale temporaries of earlier killed edits (PATH.tmp-XXXXXX) are
 * removed first. */
int fh_case_set_numbers(const char *path, const char *table, const char *const *keys, const double *vals, int n,
                        const char *note, fh_error *err);
#endif
