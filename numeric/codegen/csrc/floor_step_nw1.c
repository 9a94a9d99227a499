/* floor_step_nw1.c: the controller step for N_w = 1, fused by hand. The floor of the
 * benchmark: what a careful engineer would write for Table 1's design (K1 = 0.5, K2 = 0.3,
 * lambda1 = 0.001, lambda2 = 0.01, beta = 0.7, T = 0.1 s, delta_max = 0.5 rad, the linear
 * plant split of docs/paper-notes.md, truncated gradient). Same signature as the generated
 * srwnn_step, so srwnn_bench.c times both with the same loop.
 *
 * Hand-written on purpose (benchmark material, shipped with the package so an installed
 * `srwnn bench` has it; srwnn's product code never contains it): the gradient below is the
 * paper's dOmega_hat/dA_hat, typed in, not derived. srwnn bench checks it against CasADi's
 * VM before timing it.
 */
#include <math.h>

#include "srwnn_controller.h"

#if SRWNN_N_A != 9 || SRWNN_N_MEM != 2
#error "floor_step_nw1.c is the N_w = 1 step (compile it with the N_w = 1 header)"
#endif

#define K1 0.5
#define K2 0.3
#define LAMBDA1 0.001
#define LAMBDA2 0.01
#define BETA 0.7
#define TS 0.1
#define DMAX 0.5
/* REMUS 100 at u0 = 1.54 m/s (Prestero): F_bar = N_ur u0 / (I_zz - N_rdot) r,
 * B = -N_uudr u0^2 / (I_zz - N_rdot). */
#define INERTIA (3.45 + 4.88)
#define F_LIN (-2.00 * 1.54 / INERTIA)
#define B_NOM (6.15 * 1.54 * 1.54 / INERTIA)

int srwnn_step(const double x[2], const double ref[3], const double A[9],
    const double mem[2], const double theta_u[3], double *delta, double A_next[9],
    double mem_next[2], double theta_u_next[3]) {
  /* A = [a1 a2 m1 m2 d1 d2 th1 th2 w] (eq. 9) */
  const double x1 = x[0], x2 = x[1];
  const double z1 = (x1 + A[6] * mem[0] - A[2]) / A[4];   /* eqs. (6)-(7) */
  const double z2 = (x2 + A[7] * mem[1] - A[3]) / A[5];
  const double g1 = exp(-0.5 * z1 * z1), g2 = exp(-0.5 * z2 * z2);
  const double p1 = -z1 * g1, p2 = -z2 * g2;
  const double dp1 = (z1 * z1 - 1.0) * g1, dp2 = (z2 * z2 - 1.0) * g2; /* phi'(z) */
  const double w = A[8], Phi = p1 * p2;
  const double omega = A[0] * x1 + A[1] * x2 + w * Phi;    /* eq. (8) */
  const double E1 = x1 - ref[0], E1d = x2 - ref[1];
  const double E2 = x2 + K1 * E1 - ref[1];
  const double ax1 = fabs(x1), ax2 = fabs(x2), aE2 = fabs(E2);
  const double du = theta_u[0] + theta_u[1] * ax1 + theta_u[2] * ax2;
  double u = (-F_LIN * x2 - omega - du * E2 / (aE2 + BETA) - K1 * E1d + ref[2] - K2 * E2 - E1)
             / B_NOM;                                      /* eq. (24) */
  const double c = TS * LAMBDA1 * E2;                      /* eq. (25), Euler step */
  const double c1 = c * w * p2 * dp1 / A[4], c2 = c * w * p1 * dp2 / A[5];
  const double cu = TS * LAMBDA2 * aE2;                    /* eq. (26), Euler step */
  u = u > DMAX ? DMAX : (u < -DMAX ? -DMAX : u);
  *delta = u;
  A_next[0] = A[0] + c * x1;
  A_next[1] = A[1] + c * x2;
  A_next[2] = A[2] - c1;
  A_next[3] = A[3] - c2;
  A_next[4] = A[4] - c1 * z1;
  A_next[5] = A[5] - c2 * z2;
  A_next[6] = A[6] + c1 * mem[0];
  A_next[7] = A[7] + c2 * mem[1];
  A_next[8] = w + c * Phi;
  mem_next[0] = p1;
  mem_next[1] = p2;
  theta_u_next[0] = theta_u[0] + cu;
  theta_u_next[1] = theta_u[1] + cu * ax1;
  theta_u_next[2] = theta_u[2] + cu * ax2;
  return 0;
}
