/* srwnn_fuzz.c: drive the generated controller with random inputs, for sanitizer builds.
 *
 * Usage: srwnn_fuzz N [SEED]. Each iteration draws every input of srwnn_step (wide but valid
 * ranges: dilations d > 0, |mem| <= 1, theta_u >= 0), calls it with heap buffers of exactly
 * the documented sizes (so AddressSanitizer sees any out-of-bounds access), and every 16th
 * iteration also runs srwnn_sample and a 3-sample srwnn_rollout from a random state.
 * Define SRWNN_FUZZ_SHORT_A to hand srwnn_step a weight buffer one element short (the
 * sanitizer must then abort: the test of the test). Every 32nd iteration also puts a NaN
 * into one input and requires status SRWNN_ERR_NONFINITE_INPUT and delta = 0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "srwnn_controller.h"

static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;

static double uniform(double lo, double hi) {
  /* xorshift64*: deterministic, no libc rand state */
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return lo + (hi - lo) * (double)((rng_state * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

static double wide(double scale) {
  /* log-uniform magnitude in [1e-6, 1] * scale, random sign, sometimes exactly 0 */
  double m = scale;
  int e = (int)uniform(0.0, 7.0);
  while (e-- > 0) m *= 0.1;
  if (uniform(0.0, 1.0) < 0.05) return 0.0;
  return uniform(0.0, 1.0) < 0.5 ? -m * uniform(0.1, 1.0) : m * uniform(0.1, 1.0);
}

static double *alloc(long n) {
  double *p = (double *)malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
  if (!p) {
    fprintf(stderr, "srwnn_fuzz: out of memory\n");
    exit(3);
  }
  return p;
}

int main(int argc, char **argv) {
  long n_iter = argc > 1 ? atol(argv[1]) : 100000, it;
  int i, q;
  double *x = alloc(SRWNN_N_X), *ref = alloc(SRWNN_N_REF), *mem = alloc(SRWNN_N_MEM);
  double *th = alloc(SRWNN_N_THETA_U), *delta = alloc(1), *A_next = alloc(SRWNN_N_A);
  double *mem_next = alloc(SRWNN_N_MEM), *th_next = alloc(SRWNN_N_THETA_U);
  double *z = alloc(SRWNN_N_Z), *z_next = alloc(SRWNN_N_Z), *lg = alloc(SRWNN_N_LOG);
  double *t = alloc(3), *Z = alloc(3L * SRWNN_N_Z), *LOG = alloc(3L * SRWNN_N_LOG);
#ifdef SRWNN_FUZZ_SHORT_A
  double *A = alloc(SRWNN_N_A - 1);
#else
  double *A = alloc(SRWNN_N_A);
#endif
#if SRWNN_RECURRENT
  double *S = alloc(SRWNN_N_SENS), *S_next = alloc(SRWNN_N_SENS);
#endif
  double acc = 0.0;
  if (argc > 2) rng_state ^= (unsigned long long)atol(argv[2]) * 0x2545F4914F6CDD1DULL;
  for (it = 0; it < n_iter; ++it) {
    x[0] = wide(1e3);
    x[1] = wide(1e2);
    for (i = 0; i < SRWNN_N_REF; ++i) ref[i] = wide(1e3);
    for (i = 0; i < SRWNN_N_A; ++i) {
#ifdef SRWNN_FUZZ_SHORT_A
      if (i == SRWNN_N_A - 1) break;
#endif
      A[i] = wide(1e3);
    }
    /* dilations d_jk > 0: indices N_X + N_MEM .. N_X + 2 N_MEM - 1 of A (eq. 9 order) */
    for (q = 0; q < SRWNN_N_MEM; ++q) {
      double v = wide(1e2);
      A[SRWNN_N_X + SRWNN_N_MEM + q] = (v < 0 ? -v : v) + 1e-3;
    }
    for (i = 0; i < SRWNN_N_MEM; ++i) mem[i] = uniform(-1.0, 1.0);
    for (i = 0; i < SRWNN_N_THETA_U; ++i) {
      double v = wide(1e2);
      th[i] = v < 0 ? -v : v;
    }
#if SRWNN_RECURRENT
    for (i = 0; i < SRWNN_N_SENS; ++i) S[i] = wide(1.0);
    srwnn_step(x, ref, A, mem, th, S, delta, A_next, mem_next, th_next, S_next);
    acc += S_next[0];
#else
    srwnn_step(x, ref, A, mem, th, delta, A_next, mem_next, th_next);
#endif
    acc += *delta + A_next[0] + mem_next[0] + th_next[0];
#if !SRWNN_RECURRENT
    if (it % 32 == 0) {
      /* The safety path under the sanitizers: NaN in one input, status 1, delta = 0. */
      double *ins[5];
      int which = (int)(it / 32 % 5), status;
      ins[0] = x; ins[1] = ref; ins[2] = A; ins[3] = mem; ins[4] = th;
      ins[which][0] = NAN;
      status = srwnn_step(x, ref, A, mem, th, delta, A_next, mem_next, th_next);
      if (status != SRWNN_ERR_NONFINITE_INPUT || *delta != 0.0) {
        fprintf(stderr, "srwnn_fuzz: NaN input gave status %d, delta %g\n", status, *delta);
        return 4;
      }
    }
#endif
    if (it % 16 == 0) {
      z[0] = wide(10.0);
      z[1] = wide(2.0);
      for (i = 0; i < SRWNN_N_A; ++i) z[SRWNN_N_X + i] = A_next[i] * 1e-3;
      for (q = 0; q < SRWNN_N_MEM; ++q) z[2 * SRWNN_N_X + SRWNN_N_MEM + q] = uniform(0.1, 1.0);
      for (i = SRWNN_N_X + SRWNN_N_A; i < SRWNN_N_Z; ++i) z[i] = uniform(0.0, 1.0);
      t[0] = uniform(0.0, 100.0);
      t[1] = t[0] + 0.1;
      t[2] = t[1] + 0.1;
      srwnn_sample(z, t[0], z_next, lg);
      srwnn_rollout(z, t, 3, Z, LOG);
      acc += z_next[0] + lg[0] + Z[3L * SRWNN_N_Z - 1] + LOG[3L * SRWNN_N_LOG - 1];
    }
  }
  printf("srwnn_fuzz: %ld iterations, checksum %.6g\n", n_iter, acc);
  free(x); free(ref); free(A); free(mem); free(th); free(delta); free(A_next);
  free(mem_next); free(th_next); free(z); free(z_next); free(lg); free(t); free(Z); free(LOG);
#if SRWNN_RECURRENT
  free(S); free(S_next);
#endif
  return 0;
}
