/* Batched rollouts of the parametric closed-loop sample, for srwnn tune.
 *
 * Appended after CasADi's generated srwnn_tune_sample(z, t, p) -> (z_next, log) and the
 * TUNE_* defines (numeric/tuning/kernel.py). Each run has its own initial state and its own
 * gain vector p, so one library serves every candidate of a search. A run stops at the first
 * sample whose state or log is non-finite or exceeds `bound` in magnitude (divergence);
 * out[b] = {sum E1^2, sum |delta_n - delta_(n-1)|, samples before divergence, max |delta|,
 * max |A_hat| over the first and the second half of the samples, the same of theta_u_hat,
 * and from sample `settle` on: sum E1^2, max |E1|, the rudder's total variation (between
 * samples from `settle` on) and the count of saturated samples}. The noise generator's
 * state (index TUNE_RNG, -1 if none) is an integer up to 2^31 by design and is not checked
 * against `bound`.
 */
#include <math.h>

static double tune_maxabs(const double *v, int lo, int hi, double m) {
  int i;
  for (i = lo; i < hi; ++i) {
    if (fabs(v[i]) > m) m = fabs(v[i]);
  }
  return m;
}

static int tune_ok(const double *v, int n, double bound, int skip) {
  int i;
  for (i = 0; i < n; ++i) {
    if (!isfinite(v[i]) || (i != skip && fabs(v[i]) > bound)) return 0;
  }
  return 1;
}

CASADI_SYMBOL_EXPORT int srwnn_tune_batch(int n_batch, const double *z0, const double *p,
    const double *t, int n_steps, double bound, int settle, double *out) {
  casadi_int iw[TUNE_SZ_IW];
  casadi_real w[TUNE_SZ_W];
  double za[TUNE_N_Z], zb[TUNE_N_Z], lg[TUNE_N_LOG];
  const casadi_real *arg[TUNE_SZ_ARG];
  casadi_real *res[TUNE_SZ_RES];
  int b, n, i;
  if (!z0 || !p || !t || !out || n_steps < 0 || n_batch < 0 || settle < 0) return -1;
  for (b = 0; b < n_batch; ++b) {
    double *cur = za, *nxt = zb, *tmp, sumsq = 0.0, tv = 0.0, dmax = 0.0, prev = 0.0;
    double half[4] = {0.0, 0.0, 0.0, 0.0};
    double s_sumsq = 0.0, s_emax = 0.0, s_tv = 0.0, s_sat = 0.0;
    double *o = out + (long)TUNE_N_OUT * b;
    int good = 0, h;
    for (i = 0; i < TUNE_N_Z; ++i) za[i] = z0[(long)b * TUNE_N_Z + i];
    for (n = 0; n < n_steps; ++n) {
      double tn = t[n], d;
      arg[0] = cur;
      arg[1] = &tn;
      arg[2] = p + (long)b * TUNE_N_P;
      res[0] = nxt;
      res[1] = lg;
      srwnn_tune_sample(arg, res, iw, w, 0);
      if (!tune_ok(nxt, TUNE_N_Z, bound, TUNE_RNG) || !tune_ok(lg, TUNE_N_LOG, bound, -1))
        break;
      d = lg[TUNE_LOG_DELTA];
      sumsq += lg[TUNE_LOG_E1] * lg[TUNE_LOG_E1];
      if (n > 0) tv += fabs(d - prev);
      if (n >= settle) {
        double e = fabs(lg[TUNE_LOG_E1]);
        s_sumsq += e * e;
        if (e > s_emax) s_emax = e;
        if (n > settle) s_tv += fabs(d - prev);
        s_sat += lg[TUNE_LOG_SAT] > 0.5 ? 1.0 : 0.0;
      }
      if (fabs(d) > dmax) dmax = fabs(d);
      prev = d;
      h = (n < n_steps / 2) ? 0 : 1;
      half[h] = tune_maxabs(nxt, TUNE_A_LO, TUNE_A_HI, half[h]);
      half[2 + h] = tune_maxabs(nxt, TUNE_TH_LO, TUNE_TH_HI, half[2 + h]);
      ++good;
      tmp = cur;
      cur = nxt;
      nxt = tmp;
    }
    o[0] = sumsq;
    o[1] = tv;
    o[2] = (double)good;
    o[3] = dmax;
    for (h = 0; h < 4; ++h) o[4 + h] = half[h];
    o[8] = s_sumsq;
    o[9] = s_emax;
    o[10] = s_tv;
    o[11] = s_sat;
  }
  return 0;
}
