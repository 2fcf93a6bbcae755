/* See json_file.h. */
#include "util/json_file.h"
#include "util/outfile.h"

int fh_json_write_file(const char *path, fh_json_members_fn members, const void *ctx, fh_error *err)
{
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    json_writer w;
    json_init(&w, o.f);
    json_begin_object(&w);
    members(&w, ctx);
    json_end_object(&w);
    json_finish(&w);
    if (w.nonfinite) {
        fh_outfile_abort(&o);
        return fh_fail(err, FH_EXIT_FAILED, "%s: %d results are not finite numbers (the first: \"%s\"); not written", path,
                       w.nonfinite, w.first_nonfinite_key);
    }
    return fh_outfile_commit(&o, err) ? FH_EXIT_FAILED : 0;
}
