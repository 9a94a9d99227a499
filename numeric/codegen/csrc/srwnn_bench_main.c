/* srwnn_bench_main.c: run srwnn_bench_step from the command line, for instruction counts.
 *
 * Usage: srwnn_bench_main N x0 x1 ref0 ref1 ref2 A... mem... theta_u...  (hex or decimal)
 * `valgrind --tool=callgrind` counts the instructions of a run with N steps and of one with
 * none; their difference over N is the step's cost (numeric/bench/instructions.py). */
#include <stdio.h>
#include <stdlib.h>

#include "srwnn_controller.h"

double srwnn_bench_step(long n_iter, const double x[SRWNN_N_X], const double ref[SRWNN_N_REF],
    const double A[SRWNN_N_A], const double mem[SRWNN_N_MEM],
    const double theta_u[SRWNN_N_THETA_U], double *checksum);

int main(int argc, char **argv) {
  enum { N_IN = SRWNN_N_X + SRWNN_N_REF + SRWNN_N_A + SRWNN_N_MEM + SRWNN_N_THETA_U };
  double v[N_IN + 1], chk = 0.0;
  int i;
  if (argc != N_IN + 2) {
    fprintf(stderr, "srwnn_bench_main: want N and %d inputs, got %d arguments\n", N_IN,
            argc - 1);
    return 2;
  }
  for (i = 0; i < N_IN; ++i) v[i] = strtod(argv[i + 2], 0);
  srwnn_bench_step(atol(argv[1]), v, v + SRWNN_N_X, v + SRWNN_N_X + SRWNN_N_REF,
                   v + SRWNN_N_X + SRWNN_N_REF + SRWNN_N_A,
                   v + SRWNN_N_X + SRWNN_N_REF + SRWNN_N_A + SRWNN_N_MEM, &chk);
  printf("%.17g\n", chk);
  return 0;
}
