/* libFuzzer target: the TOML case reader, the whole way a user's file goes: the TOML
 * parse, then every table and key applied and checked (fh_case_load), then one --set
 * override. Any input must end in success or a clean FH_EXIT_BADINPUT with a message;
 * a crash, a leak, undefined behaviour or a hang is a finding. The input is written to a
 * file because fh_case_load reads a path (relative mesh paths resolve from its folder). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "case/case.h"
#include "case/toml.h"

static char path[64];

static void fail_if(int bad, const char *what)
{
    if (bad) { fprintf(stderr, "fuzz_toml_case: %s\n", what); abort(); }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!path[0]) snprintf(path, sizeof path, "/tmp/fuzz_case_%ld.toml", (long)getpid());
    /* the string parser sees the bytes as they are (NUL inside included: it stops there) */
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = 0;
    toml_doc *doc = NULL;
    fh_error err = { 0, "" };
    if (toml_parse_string("fuzz.toml", text, &doc, &err) == 0) toml_free(doc);
    else fail_if(err.msg[0] == 0, "toml_parse_string failed without a message");
    free(text);

    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    static fh_case c;
    err = (fh_error){ 0, "" };
    if (fh_case_load(path, &c, &err) == 0) {
        err = (fh_error){ 0, "" };
        if (fh_case_override(&c, "hoist.m2_kg=1000", &err)) fail_if(err.msg[0] == 0, "override failed silently");
    } else {
        fail_if(err.msg[0] == 0, "fh_case_load failed without a message");
    }
    return 0;
}
