/* fmi2_srwnn.c: the FMI 2.0 co-simulation interface around the generated srwnn controller.
 *
 * Written by hand once; everything design-specific (sizes, value references, names, the
 * compiled-in gains, the start weights, the GUID) comes from srwnn_fmu_config.h, which
 * `srwnn export-fmu` generates beside srwnn_controller.c/.h (numeric/codegen).
 *
 * Two kinds (SRWNN_FMU_CLOSED_LOOP):
 *   0  the controller: inputs psi, r, psi_d, psi_d_dot, psi_d_ddot; output delta, computed
 *      by srwnn_step from the inputs at the current communication point (direct
 *      feedthrough: delta_n = f(y(t_n)), the zero-order hold of srwnn's sampled loop);
 *      fmi2DoStep commits the next weights.
 *   1  the sampled closed loop: srwnn_sample (controller plus the RK4 plant over one period);
 *      outputs the plant state and the sample's log at the current communication point.
 *
 * One fmi2DoStep is one sample: the communication step must equal the period T and the
 * communication points must lie on the grid t_start + n T. A non-finite input, parameter or
 * state makes srwnn_step/srwnn_sample return a non-zero status: the FMU logs which entry,
 * returns fmi2Error and enters its error state; no rudder value is handed out after that.
 * The instance (every buffer) is allocated in fmi2Instantiate; fmi2DoStep, fmi2SetReal and
 * fmi2GetReal allocate nothing.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "srwnn_controller.h"
#include "srwnn_fmu_config.h"

#define MODE_INSTANTIATED 1
#define MODE_INIT 2
#define MODE_STEP 4
#define MODE_TERMINATED 8
#define MODE_ERROR 16
#define MODE_ANY (MODE_INSTANTIATED | MODE_INIT | MODE_STEP | MODE_TERMINATED | MODE_ERROR)

#define N_CTRL (SRWNN_N_Z - SRWNN_FMU_N_PLANT) /* A_hat, mem, theta_u_hat(, dmem_dA) */

typedef struct {
  fmi2CallbackFunctions cb;
  char *name;
  int debug;
  int mode;
  double t_start;
  long n; /* samples committed since the start */
  double u[SRWNN_FMU_N_IN > 0 ? SRWNN_FMU_N_IN : 1];
  double gains[SRWNN_FMU_N_GAIN];
  double A0[SRWNN_N_A];
  double x0[SRWNN_FMU_N_PLANT];
  double z[SRWNN_N_Z]; /* [x, A_hat, mem, theta_u_hat(, dmem_dA)]; x unused by the controller */
  double z_next[SRWNN_N_Z];
  double delta;
  double log[SRWNN_N_LOG];
  int fresh; /* z_next, delta and log belong to the current z, inputs and time */
} srwnn_fmu;

static void fmu_log(const srwnn_fmu *c, fmi2Status status, const char *category,
                    const char *fmt, ...) {
  char msg[512];
  va_list ap;
  /* Errors and warnings are always reported; the rest only with debug logging on. */
  if (!c || !c->cb.logger || (status == fmi2OK && !c->debug)) return;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  c->cb.logger(c->cb.componentEnvironment, c->name, status, category, "%s", msg);
}

static fmi2Status fail(srwnn_fmu *c, const char *fmt, const char *what, double value) {
  char text[400];
  snprintf(text, sizeof text, fmt, what, value);
  c->mode = MODE_ERROR;
  fmu_log(c, fmi2Error, "logStatusError", "%s", text);
  return fmi2Error;
}

static int allowed(srwnn_fmu *c, int modes, const char *fname) {
  if (!c) return 0;
  if (c->mode & modes) return 1;
  fmu_log(c, fmi2Error, "logStatusError", "%s: not allowed in the FMU's current state (%d)",
          fname, c->mode);
  return 0;
}

/* Whether value reference r lies in [first, first + n) (unsigned wrap-around: r < first
 * becomes a huge difference). */
static int in_block(fmi2ValueReference r, unsigned first, unsigned n) {
  return r - first < n;
}

/* The shortest of %.15g and %.17g that reads back as v (for messages a user retypes). */
static const char *number(char *buf, size_t n, double v) {
  snprintf(buf, n, "%.15g", v);
  if (strtod(buf, NULL) != v) snprintf(buf, n, "%.17g", v);
  return buf;
}

static double sample_time(const srwnn_fmu *c) {
  /* t_n = t_start + n T, as srwnn simulate's grid np.arange(n) * T. */
  return c->t_start + (double)c->n * SRWNN_FMU_T;
}

static void load_start(srwnn_fmu *c) {
  int i;
  for (i = 0; i < SRWNN_N_Z; ++i) c->z[i] = c->z_next[i] = 0.0;
#if SRWNN_FMU_CLOSED_LOOP
  for (i = 0; i < SRWNN_FMU_N_PLANT; ++i) c->z[i] = c->x0[i];
#endif
  for (i = 0; i < SRWNN_N_A; ++i) c->z[SRWNN_FMU_N_PLANT + i] = c->A0[i];
  c->n = 0;
  c->fresh = 0;
}

static void set_defaults(srwnn_fmu *c) {
  int i;
  for (i = 0; i < SRWNN_FMU_N_IN; ++i) c->u[i] = srwnn_fmu_input_start[i];
  for (i = 0; i < SRWNN_FMU_N_GAIN; ++i) c->gains[i] = srwnn_fmu_gain_value[i];
  for (i = 0; i < SRWNN_N_A; ++i) c->A0[i] = srwnn_fmu_A0_start[i];
  for (i = 0; i < SRWNN_FMU_N_PLANT; ++i) c->x0[i] = srwnn_fmu_x0_start[i];
  c->t_start = 0.0;
  c->delta = 0.0;
  for (i = 0; i < SRWNN_N_LOG; ++i) c->log[i] = 0.0;
  load_start(c);
}

/* Name and value of the first non-finite entry the step saw (inputs, then the state). */
static int first_nonfinite(const srwnn_fmu *c, const char **what, double *value) {
  int i;
#if !SRWNN_FMU_CLOSED_LOOP
  for (i = 0; i < SRWNN_FMU_N_IN; ++i) {
    if (!isfinite(c->u[i])) {
      *what = srwnn_fmu_name[SRWNN_FMU_VR_IN + i];
      *value = c->u[i];
      return 1;
    }
  }
#else
  for (i = 0; i < SRWNN_FMU_N_PLANT; ++i) {
    if (!isfinite(c->z[i])) {
      *what = srwnn_fmu_name[c->n == 0 ? SRWNN_FMU_VR_X0 + i : SRWNN_FMU_VR_OUT + i];
      *value = c->z[i];
      return 1;
    }
  }
#endif
  for (i = 0; i < N_CTRL; ++i) {
    if (!isfinite(c->z[SRWNN_FMU_N_PLANT + i])) {
      *what = (c->n == 0 && i < SRWNN_N_A) ? srwnn_fmu_name[SRWNN_FMU_VR_A0 + i]
                                           : srwnn_fmu_name[SRWNN_FMU_VR_STATE + i];
      *value = c->z[SRWNN_FMU_N_PLANT + i];
      return 1;
    }
  }
  return 0;
}

/* One sample at the current time for the current inputs and state (once: cached). */
static fmi2Status compute(srwnn_fmu *c) {
  int status;
  const char *what = "an input";
  double value = 0.0;
  if (c->fresh) return fmi2OK;
#if SRWNN_FMU_CLOSED_LOOP
  status = srwnn_sample(c->z, sample_time(c), c->z_next, c->log);
  c->delta = c->log[SRWNN_LOG_DELTA];
#else
  {
    const double x[SRWNN_N_X] = {c->u[0], c->u[1]};
    const double ref[SRWNN_N_REF] = {c->u[2], c->u[3], c->u[4]};
    const double *A = c->z + SRWNN_FMU_N_PLANT;
    double *An = c->z_next + SRWNN_FMU_N_PLANT;
    status = srwnn_step(x, ref, A, A + SRWNN_N_A, A + SRWNN_N_A + SRWNN_N_MEM,
#if SRWNN_RECURRENT
                        A + SRWNN_N_A + SRWNN_N_MEM + SRWNN_N_THETA_U,
#endif
                        &c->delta, An, An + SRWNN_N_A, An + SRWNN_N_A + SRWNN_N_MEM
#if SRWNN_RECURRENT
                        , An + SRWNN_N_A + SRWNN_N_MEM + SRWNN_N_THETA_U
#endif
    );
  }
#endif
  if (status == SRWNN_ERR_NONFINITE_INPUT) {
    first_nonfinite(c, &what, &value);
    return fail(c, "non-finite %s = %g: the controller refuses it (no rudder command; "
                "SRWNN_ERR_NONFINITE_INPUT)", what, value);
  }
  if (status != SRWNN_OK) {
    return fail(c, "%s: finite inputs gave a non-finite result (status %g, "
                "SRWNN_ERR_NONFINITE_OUTPUT); no rudder command", "srwnn_step",
                (double)status);
  }
  c->fresh = 1;
  return fmi2OK;
}

/* ---- common functions ---- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  (void)nCategories;
  (void)categories;
  if (!allowed(c, MODE_ANY, "fmi2SetDebugLogging")) return fmi2Error;
  c->debug = loggingOn ? 1 : 0;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  srwnn_fmu *c;
  size_t len;
  const char *name = instanceName ? instanceName : "srwnn";
  (void)fmuResourceLocation;
  (void)visible;
  if (!functions) return NULL;
  if (fmuType != fmi2CoSimulation || !fmuGUID || strcmp(fmuGUID, SRWNN_FMU_GUID) != 0) {
    if (functions->logger) {
      functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                        "%s", fmuType != fmi2CoSimulation
                        ? "fmi2Instantiate: this FMU is for co-simulation only"
                        : "fmi2Instantiate: the GUID is not this FMU's (modelDescription.xml "
                          "and binary from different exports?)");
    }
    return NULL;
  }
  c = functions->allocateMemory ? (srwnn_fmu *)functions->allocateMemory(1, sizeof *c)
                                : (srwnn_fmu *)calloc(1, sizeof *c);
  if (!c) return NULL;
  memset(c, 0, sizeof *c);
  c->cb = *functions;
  len = strlen(name) + 1;
  c->name = c->cb.allocateMemory ? (char *)c->cb.allocateMemory(len, 1) : (char *)calloc(len, 1);
  if (!c->name) {
    if (c->cb.freeMemory) c->cb.freeMemory(c); else free(c);
    return NULL;
  }
  memcpy(c->name, name, len);
  c->debug = loggingOn ? 1 : 0;
  set_defaults(c);
  c->mode = MODE_INSTANTIATED;
  fmu_log(c, fmi2OK, "logAll", "fmi2Instantiate: %s, design fingerprint %s",
          SRWNN_FMU_KIND, SRWNN_FMU_FINGERPRINT);
  return c;
}

void fmi2FreeInstance(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  fmi2CallbackFreeMemory release;
  if (!c) return;
  release = c->cb.freeMemory;
  if (release) {
    release(c->name);
    release(c);
  } else {
    free(c->name);
    free(c);
  }
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  (void)toleranceDefined;
  (void)tolerance;
  (void)stopTimeDefined;
  (void)stopTime;
  if (!allowed(c, MODE_INSTANTIATED, "fmi2SetupExperiment")) return fmi2Error;
  if (!isfinite(startTime)) return fail(c, "%s = %g: must be finite", "startTime", startTime);
  c->t_start = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!allowed(c, MODE_INSTANTIATED, "fmi2EnterInitializationMode")) return fmi2Error;
  c->mode = MODE_INIT;
  load_start(c);
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!allowed(c, MODE_INIT, "fmi2ExitInitializationMode")) return fmi2Error;
  c->mode = MODE_STEP;
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!allowed(c, MODE_STEP | MODE_INIT, "fmi2Terminate")) return fmi2Error;
  c->mode = MODE_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!allowed(c, MODE_ANY, "fmi2Reset")) return fmi2Error;
  set_defaults(c);
  c->mode = MODE_INSTANTIATED;
  return fmi2OK;
}

/* ---- variables ---- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  size_t k;
  if (!allowed(c, MODE_ANY, "fmi2GetReal")) return fmi2Error;
  if (nvr > 0 && (!vr || !value)) return fail(c, "fmi2GetReal: %s (%g)", "NULL array", 0.0);
  for (k = 0; k < nvr; ++k) {
    fmi2ValueReference r = vr[k];
    if (r >= SRWNN_FMU_N_VARS) return fail(c, "fmi2GetReal: %s %g", "no value reference",
                                           (double)r);
    if (in_block(r, SRWNN_FMU_VR_OUT, SRWNN_FMU_N_OUT)) {
      unsigned j = r - SRWNN_FMU_VR_OUT;
      /* An output: never in the error state (no rudder value after a refused step). */
      if (c->mode == MODE_ERROR) {
        fmu_log(c, fmi2Error, "logStatusError", "fmi2GetReal: %s is not available after an "
                "error", srwnn_fmu_name[r]);
        return fmi2Error;
      }
      if (!(c->mode & (MODE_INIT | MODE_STEP))) {
        fmu_log(c, fmi2Error, "logStatusError", "fmi2GetReal: %s is computed in "
                "initialization or step mode only", srwnn_fmu_name[r]);
        return fmi2Error;
      }
      if (SRWNN_FMU_CLOSED_LOOP && j < SRWNN_FMU_N_PLANT) {
        value[k] = c->z[j]; /* the plant state at t_n needs no sample */
        continue;
      }
      if (compute(c) != fmi2OK) return fmi2Error;
#if SRWNN_FMU_CLOSED_LOOP
      value[k] = c->log[srwnn_fmu_log_index[j - SRWNN_FMU_N_PLANT]];
#else
      value[k] = c->delta;
#endif
    } else if (in_block(r, SRWNN_FMU_VR_IN, SRWNN_FMU_N_IN)) {
      value[k] = c->u[r - SRWNN_FMU_VR_IN];
    } else if (in_block(r, SRWNN_FMU_VR_GAIN, SRWNN_FMU_N_GAIN)) {
      value[k] = c->gains[r - SRWNN_FMU_VR_GAIN];
    } else if (in_block(r, SRWNN_FMU_VR_A0, SRWNN_N_A)) {
      value[k] = c->A0[r - SRWNN_FMU_VR_A0];
    } else if (in_block(r, SRWNN_FMU_VR_X0, SRWNN_FMU_N_X0)) {
      value[k] = c->x0[r - SRWNN_FMU_VR_X0];
    } else {
      value[k] = c->z[SRWNN_FMU_N_PLANT + (r - SRWNN_FMU_VR_STATE)];
    }
  }
  return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  size_t k;
  if (!allowed(c, MODE_INSTANTIATED | MODE_INIT | MODE_STEP, "fmi2SetReal")) return fmi2Error;
  if (nvr > 0 && (!vr || !value)) return fail(c, "fmi2SetReal: %s (%g)", "NULL array", 0.0);
  for (k = 0; k < nvr; ++k) {
    fmi2ValueReference r = vr[k];
    double v = value[k];
    if (in_block(r, SRWNN_FMU_VR_IN, SRWNN_FMU_N_IN)) {
      /* Stored as given: a non-finite input is refused by the step (srwnn_step's status). */
      c->u[r - SRWNN_FMU_VR_IN] = v;
      c->fresh = 0;
      continue;
    }
    if (c->mode == MODE_STEP || r >= SRWNN_FMU_N_VARS
        || (in_block(r, SRWNN_FMU_VR_OUT, SRWNN_FMU_N_OUT))
        || r >= SRWNN_FMU_VR_STATE) {
      return fail(c, "fmi2SetReal: %s (value reference %g) cannot be set now",
                  r < SRWNN_FMU_N_VARS ? srwnn_fmu_name[r] : "?", (double)r);
    }
    if (in_block(r, SRWNN_FMU_VR_GAIN, SRWNN_FMU_N_GAIN)) {
      unsigned j = r - SRWNN_FMU_VR_GAIN;
      /* The gains are compiled into the certified step; another value is another design. */
      if (!(v == srwnn_fmu_gain_value[j])) {
        char text[400], a[32], b[32];
        snprintf(text, sizeof text, "%s = %s: this FMU's certified C step has %s = %s "
                 "compiled in (design %s); export another FMU: srwnn export-fmu %s %s",
                 srwnn_fmu_name[r], number(a, sizeof a, v), srwnn_fmu_name[r],
                 number(b, sizeof b, srwnn_fmu_gain_value[j]), SRWNN_FMU_FINGERPRINT,
                 srwnn_fmu_gain_option[j], a);
        c->mode = MODE_ERROR;
        fmu_log(c, fmi2Error, "logStatusError", "%s", text);
        return fmi2Error;
      }
      c->gains[j] = v;
    } else if (in_block(r, SRWNN_FMU_VR_A0, SRWNN_N_A)) {
      c->A0[r - SRWNN_FMU_VR_A0] = v;
    } else if (in_block(r, SRWNN_FMU_VR_X0, SRWNN_FMU_N_X0)) {
      c->x0[r - SRWNN_FMU_VR_X0] = v;
    }
    /* A start value set in initialization mode takes effect at once. */
    if (c->mode == MODE_INIT) load_start(c);
  }
  return fmi2OK;
}

static fmi2Status no_variables(srwnn_fmu *c, size_t nvr, const char *fname) {
  if (!allowed(c, MODE_ANY, fname)) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  fmu_log(c, fmi2Error, "logStatusError", "%s: this FMU has no such variables", fname);
  return fmi2Error;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2GetInteger");
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2GetBoolean");
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2GetString");
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2SetInteger");
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2SetBoolean");
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
  (void)vr;
  (void)value;
  return no_variables((srwnn_fmu *)c, nvr, "fmi2SetString");
}

/* ---- FMU state: a copy of the instance (allocated here, never in fmi2DoStep) ---- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
  srwnn_fmu *c = (srwnn_fmu *)comp, *s;
  if (!allowed(c, MODE_INSTANTIATED | MODE_INIT | MODE_STEP | MODE_TERMINATED,
               "fmi2GetFMUstate")) return fmi2Error;
  if (!state) return fail(c, "fmi2GetFMUstate: %s (%g)", "NULL state", 0.0);
  s = (srwnn_fmu *)*state;
  if (!s) {
    s = c->cb.allocateMemory ? (srwnn_fmu *)c->cb.allocateMemory(1, sizeof *s)
                             : (srwnn_fmu *)calloc(1, sizeof *s);
    if (!s) return fail(c, "fmi2GetFMUstate: %s (%g bytes)", "out of memory",
                        (double)sizeof *s);
  }
  memcpy(s, c, sizeof *s);
  *state = s;
  return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  const srwnn_fmu *s = (const srwnn_fmu *)state;
  fmi2CallbackFunctions cb;
  char *name;
  int debug;
  if (!allowed(c, MODE_ANY, "fmi2SetFMUstate")) return fmi2Error;
  if (!s) return fail(c, "fmi2SetFMUstate: %s (%g)", "NULL state", 0.0);
  cb = c->cb;
  name = c->name;
  debug = c->debug;
  memcpy(c, s, sizeof *c);
  c->cb = cb;
  c->name = name;
  c->debug = debug;
  return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!allowed(c, MODE_ANY, "fmi2FreeFMUstate")) return fmi2Error;
  if (!state || !*state) return fmi2OK;
  if (c->cb.freeMemory) c->cb.freeMemory(*state); else free(*state);
  *state = NULL;
  return fmi2OK;
}

static fmi2Status unsupported(fmi2Component comp, const char *fname) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (c) fmu_log(c, fmi2Error, "logStatusError", "%s: not supported by this FMU", fname);
  return fmi2Error;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
  (void)state;
  (void)size;
  return unsupported(c, "fmi2SerializedFMUstateSize");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size) {
  (void)state;
  (void)bytes;
  (void)size;
  return unsupported(c, "fmi2SerializeFMUstate");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state) {
  (void)bytes;
  (void)size;
  (void)state;
  return unsupported(c, "fmi2DeSerializeFMUstate");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  (void)vUnknown;
  (void)nUnknown;
  (void)vKnown;
  (void)nKnown;
  (void)dvKnown;
  (void)dvUnknown;
  return unsupported(c, "fmi2GetDirectionalDerivative");
}

/* ---- co-simulation ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2SetRealInputDerivatives");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  const double T = SRWNN_FMU_T, t_n = sample_time(c);
  (void)noSetFMUStatePriorToCurrentPoint;
  if (!allowed(c, MODE_STEP, "fmi2DoStep")) return fmi2Error;
  /* One step is one sample of the period the design was certified at. */
  if (!(fabs(communicationStepSize - T) <= 1e-9 * T)) {
    return fail(c, "fmi2DoStep: %s = %.17g must equal the sample period T of the design",
                "communicationStepSize", communicationStepSize);
  }
  if (!(fabs(currentCommunicationPoint - t_n) <= 1e-9 * (fabs(t_n) + T))) {
    return fail(c, "fmi2DoStep: %s = %.17g is not the next sample time t_start + n T",
                "currentCommunicationPoint", currentCommunicationPoint);
  }
  if (compute(c) != fmi2OK) return fmi2Error;
  memcpy(c->z, c->z_next, sizeof c->z);
  c->n += 1;
  c->fresh = 0;
  return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep"); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetStatus");
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!c || !value) return fmi2Error;
  if (s != fmi2LastSuccessfulTime) return unsupported(comp, "fmi2GetRealStatus");
  *value = sample_time(c);
  return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetStringStatus");
}
