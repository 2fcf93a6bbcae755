/* The one place that says which SIMD instructions the program's own kernels may use.
 *
 * Why one place: the sparse product (fem_csc_symm.c), the supernodal solve
 * (fem_supersolve_kern.c) and the Lanczos products (fem_lz_kern.c) each have AVX2/FMA
 * kernels beside plain C ones, and the solve and the rotation AVX-512 ones too. The
 * processor is asked once, here; the kernels ask fh_cpu_level() when they choose, so a test
 * that caps the level (fh_cpu_cap) reaches the C paths of all three at once, and a build
 * with every SIMD path off (make SIMD=0, which defines FH_SIMD_OFF; CI runs the suite so)
 * runs the C kernels everywhere while still compiling the others. */
#ifndef FH_CPU_H
#define FH_CPU_H

typedef enum {
    FH_CPU_SCALAR = 0,   /* plain C kernels only */
    FH_CPU_AVX2 = 1,     /* AVX2 with FMA */
    FH_CPU_AVX512 = 2    /* AVX2, FMA and AVX-512F */
} fh_cpu_level;

/* The widest level the processor has (0 in a FH_SIMD_OFF build), asked once. */
fh_cpu_level fh_cpu_detected(void);
/* The level the kernels use now: fh_cpu_detected(), capped by fh_cpu_cap. */
fh_cpu_level fh_cpu_level_now(void);
/* Tests and benches only: caps the level at `cap` for every kernel chosen from now on
 * (FH_CPU_AVX512: no cap, the default); returns the cap before. Process-wide, not
 * thread-safe against kernels running meanwhile. */
fh_cpu_level fh_cpu_cap(fh_cpu_level cap);
/* Why a level above fh_cpu_detected() is not there, for a test's skip line: the build has
 * every SIMD path off (make SIMD=0), or the processor lacks the instructions. */
const char *fh_cpu_why_not(void);
#endif
