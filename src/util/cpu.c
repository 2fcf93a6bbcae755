/* See cpu.h: the processor's SIMD level, asked once for every kernel of the program. */
#include "util/cpu.h"
#include <pthread.h>

static fh_cpu_level detected = FH_CPU_SCALAR;
static fh_cpu_level cap_level = FH_CPU_AVX512;
static pthread_once_t detect_once = PTHREAD_ONCE_INIT;

static void detect(void)
{
#if defined(__x86_64__) && defined(__GNUC__) && !defined(FH_SIMD_OFF)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        detected = FH_CPU_AVX2;
        if (__builtin_cpu_supports("avx512f")) detected = FH_CPU_AVX512;
    }
#endif
}

fh_cpu_level fh_cpu_detected(void)
{
    pthread_once(&detect_once, detect);
    return detected;
}

fh_cpu_level fh_cpu_level_now(void)
{
    fh_cpu_level d = fh_cpu_detected();
    return d < cap_level ? d : cap_level;
}

fh_cpu_level fh_cpu_cap(fh_cpu_level cap)
{
    fh_cpu_level prev = cap_level;
    cap_level = cap;
    return prev;
}

const char *fh_cpu_why_not(void)
{
#ifdef FH_SIMD_OFF
    return "every SIMD kernel of our own is off in this build (make SIMD=0)";
#else
    return "this processor does not have the instructions";
#endif
}
