/* fmu_step_bench.c: ns per sample of the controller FMU (fmi2SetReal of the five inputs,
 * fmi2GetReal of delta, fmi2DoStep) against ns per srwnn_step call, in one program and one
 * loop style (benchmarks/bench_fmu.py compiles it with the FMU's own sources/). Prints
 * "fmu_ns step_ns checksum". */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fmi2Functions.h"
#include "srwnn_controller.h"
#include "srwnn_fmu_config.h"

static void logger(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s, fmi2String cat,
                   fmi2String msg, ...) {
  (void)e; (void)name; (void)cat;
  if (s != fmi2OK) fprintf(stderr, "FMU: %s\n", msg);
}

static double seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
  fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
  fmi2ValueReference in[5] = {0, 1, 2, 3, 4}, out = 5;
  double u[5] = {2.0, 0.0, 2.0, 0.7, -0.18}, delta = 0.0, acc = 0.0, t0, t_fmu, t_step;
  double A[SRWNN_N_A], mem[SRWNN_N_MEM] = {0}, th[SRWNN_N_THETA_U] = {0};
  double A1[SRWNN_N_A], mem1[SRWNN_N_MEM], th1[SRWNN_N_THETA_U];
  const double ref[SRWNN_N_REF] = {2.0, 0.7, -0.18};
  double x[SRWNN_N_X] = {2.0, 0.0};
  fmi2ValueReference a0[SRWNN_N_A];
  long n, iters = argc > 2 ? atol(argv[2]) : 1000000;
  int i;
  fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, argv[1], "", &cb, 0, 0);
  if (!c) return 3;
  if (fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) || fmi2EnterInitializationMode(c)
      || fmi2ExitInitializationMode(c)) return 4;
  for (i = 0; i < SRWNN_N_A; ++i) a0[i] = SRWNN_FMU_VR_A0 + (fmi2ValueReference)i;
  if (fmi2GetReal(c, a0, SRWNN_N_A, A)) return 5;
  /* The same nudged input in both loops: a few ulps per call, so nothing is hoisted. */
  t0 = seconds();
  for (n = 0; n < iters; ++n) {
    u[0] = 2.0 + 1e-12 * (double)(n & 7);
    if (fmi2SetReal(c, in, 5, u) || fmi2GetReal(c, &out, 1, &delta)
        || fmi2DoStep(c, (double)n * 0.1, 0.1, fmi2True)) return 6;
    acc += delta;
  }
  t_fmu = seconds() - t0;
  t0 = seconds();
  for (n = 0; n < iters; ++n) {
    x[0] = 2.0 + 1e-12 * (double)(n & 7);
    srwnn_step(x, ref, A, mem, th, &delta, A1, mem1, th1);
    for (i = 0; i < SRWNN_N_A; ++i) A[i] = A1[i]; /* carry the state, as the FMU does */
    for (i = 0; i < SRWNN_N_MEM; ++i) mem[i] = mem1[i];
    for (i = 0; i < SRWNN_N_THETA_U; ++i) th[i] = th1[i];
    acc += delta;
  }
  t_step = seconds() - t0;
  fmi2FreeInstance(c);
  printf("%.3f %.3f %.17g\n", 1e9 * t_fmu / (double)iters, 1e9 * t_step / (double)iters, acc);
  return 0;
}
