/* The two ceilings of a roofline for one core of this machine, for
 * docs/performance.md: sustained memory bandwidth (a triad a[i] = b[i] +
 * s*c[i] over arrays far larger than the caches, bytes counted as 3 x 8
 * read/written per element plus the write-allocate read of a) and the
 * double-precision FLOP rate of independent multiply-adds (16 chains, so
 * the compiler can vectorise and pipeline them). CPU time, one thread.
 *
 * Build and run: bench/roofline.sh */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double cpu(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(void) {
    const size_t n = 1 << 24; /* 16 Mi doubles = 128 MiB per array */
    double *a = malloc(n * 8), *b = malloc(n * 8), *c = malloc(n * 8);
    if (!a || !b || !c) return 1;
    for (size_t i = 0; i < n; i++) { a[i] = 0; b[i] = i * 1e-9; c[i] = 1.0 - i * 1e-9; }
    double best_bw = 0;
    for (int rep = 0; rep < 5; rep++) {
        double t0 = cpu();
        for (size_t i = 0; i < n; i++) a[i] = b[i] + 1.000001 * c[i];
        double dt = cpu() - t0;
        double bw = 4.0 * 8 * n / dt;
        if (bw > best_bw) best_bw = bw;
    }
    double acc[16];
    for (int k = 0; k < 16; k++) acc[k] = k * 1e-3;
    const long iters = 200000000 / 16;
    double t0 = cpu();
    for (long i = 0; i < iters; i++)
        for (int k = 0; k < 16; k++) acc[k] = acc[k] * 0.9999999 + 1e-7;
    double dt = cpu() - t0;
    double s = 0;
    for (int k = 0; k < 16; k++) s += acc[k];
    printf("triad bandwidth %.2f GB/s (best of 5, 3 x 128 MiB arrays)\n", best_bw / 1e9);
    printf("multiply-add rate %.2f GFLOP/s (16 independent chains, 2 flops each; checksum %.6f, a[7] %.3f)\n",
           2.0 * iters * 16 / dt / 1e9, s, a[7]);
    free(a); free(b); free(c);
    return 0;
}
