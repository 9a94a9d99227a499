/* srwnn_bench.c: timing loop of srwnn_step, linked against the generated controller or
 * against a hand-written step with the same signature (floor_step_nw1.c, beside this file),
 * so both are timed by the very same loop and call. */
#define _POSIX_C_SOURCE 199309L
#include <time.h>

#include "srwnn_controller.h"

/* Time n_iter calls of srwnn_step on inputs near the given ones; return ns per call.
 * x[0] moves by a few ulps per call so no call can be hoisted out of the loop, and every
 * output feeds a checksum the caller receives. */
double srwnn_bench_step(long n_iter, const double x[SRWNN_N_X], const double ref[SRWNN_N_REF],
    const double A[SRWNN_N_A], const double mem[SRWNN_N_MEM],
    const double theta_u[SRWNN_N_THETA_U], double *checksum) {
  double xx[SRWNN_N_X], delta = 0.0, A_next[SRWNN_N_A], mem_next[SRWNN_N_MEM];
  double th_next[SRWNN_N_THETA_U], acc = 0.0;
  struct timespec t0, t1;
  long i;
  int k;
  for (k = 0; k < SRWNN_N_X; ++k) xx[k] = x[k];
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (i = 0; i < n_iter; ++i) {
    xx[0] = x[0] + 1e-12 * (double)(i & 7);
#if SRWNN_RECURRENT
#error "the step benchmark times the truncated-gradient step"
#else
    srwnn_step(xx, ref, A, mem, theta_u, &delta, A_next, mem_next, th_next);
#endif
    acc += delta + A_next[SRWNN_N_A - 1] + mem_next[0] + th_next[0];
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  *checksum = acc;
  return ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec))
         / (double)(n_iter > 0 ? n_iter : 1);
}
