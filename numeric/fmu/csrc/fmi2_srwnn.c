/* fmi2_srwnn.c: the FMI 2.0 co-simulation interface of an srwnn FMU.
 *
 * The behaviour (one step per sample, direct feedthrough of delta, the refusals, the error
 * state) is srwnn_fmu_core.h's; this file maps the FMI 2.0 functions onto it. Memory comes
 * from the importer's callbacks (allocateMemory/freeMemory), in fmi2Instantiate and
 * fmi2GetFMUstate only.
 */
#include "fmi2Functions.h"
#include "srwnn_fmu_core.h"

typedef struct {
  srwnn_fmu core; /* first: a srwnn_fmu pointer is a pointer to this struct */
  fmi2CallbackFunctions cb;
  char *name;
} fmi2_srwnn;

static void srwnn_fmu_emit(const srwnn_fmu *core, int status, const char *category,
                           const char *message) {
  const fmi2_srwnn *c = (const fmi2_srwnn *)core;
  /* FMI 2.0 loggers take a printf format: the finished message goes through "%s". */
  if (c->cb.logger) c->cb.logger(c->cb.componentEnvironment, c->name, (fmi2Status)status,
                                 category, "%s", message);
}

static void *fmi2_alloc(const fmi2CallbackFunctions *cb, size_t n, size_t size) {
  return cb->allocateMemory ? cb->allocateMemory(n, size) : calloc(n, size);
}

static void fmi2_free(const fmi2CallbackFunctions *cb, void *p) {
  if (cb->freeMemory) cb->freeMemory(p); else free(p);
}

/* ---- common functions ---- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  (void)nCategories;
  (void)categories;
  if (!core_allowed(c, MODE_ANY, "fmi2SetDebugLogging")) return fmi2Error;
  c->debug = loggingOn ? 1 : 0;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  fmi2_srwnn *c;
  size_t len;
  const char *name = instanceName ? instanceName : "srwnn";
  (void)fmuResourceLocation;
  (void)visible;
  if (!functions) return NULL;
  if (fmuType != fmi2CoSimulation || !fmuGUID || strcmp(fmuGUID, SRWNN_FMU_TOKEN) != 0) {
    if (functions->logger) {
      functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                        "%s", fmuType != fmi2CoSimulation
                        ? "fmi2Instantiate: this FMU is for co-simulation only"
                        : "fmi2Instantiate: the GUID is not this FMU's (modelDescription.xml "
                          "and binary from different exports?)");
    }
    return NULL;
  }
  c = (fmi2_srwnn *)fmi2_alloc(functions, 1, sizeof *c);
  if (!c) return NULL;
  memset(c, 0, sizeof *c);
  c->cb = *functions;
  len = strlen(name) + 1;
  c->name = (char *)fmi2_alloc(functions, len, 1);
  if (!c->name) {
    fmi2_free(functions, c);
    return NULL;
  }
  memcpy(c->name, name, len);
  c->core.debug = loggingOn ? 1 : 0;
  core_defaults(&c->core);
  c->core.mode = MODE_INSTANTIATED;
  core_log(&c->core, CORE_OK, "logAll", "fmi2Instantiate: %s, design fingerprint %s",
           SRWNN_FMU_KIND, SRWNN_FMU_FINGERPRINT);
  return c;
}

void fmi2FreeInstance(fmi2Component comp) {
  fmi2_srwnn *c = (fmi2_srwnn *)comp;
  fmi2CallbackFunctions cb;
  if (!c) return;
  cb = c->cb;
  fmi2_free(&cb, c->name);
  fmi2_free(&cb, c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  (void)toleranceDefined;
  (void)tolerance;
  (void)stopTimeDefined;
  (void)stopTime;
  if (!core_allowed(c, MODE_INSTANTIATED, "fmi2SetupExperiment")) return fmi2Error;
  if (!isfinite(startTime)) return (fmi2Status)core_error(c, "startTime = %g must be finite",
                                                          startTime);
  c->t_start = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!core_allowed(c, MODE_INSTANTIATED, "fmi2EnterInitializationMode")) return fmi2Error;
  c->mode = MODE_INIT;
  core_load_start(c);
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!core_allowed(c, MODE_INIT, "fmi2ExitInitializationMode")) return fmi2Error;
  c->mode = MODE_STEP;
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!core_allowed(c, MODE_STEP | MODE_INIT, "fmi2Terminate")) return fmi2Error;
  c->mode = MODE_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!core_allowed(c, MODE_ANY, "fmi2Reset")) return fmi2Error;
  core_defaults(c);
  c->mode = MODE_INSTANTIATED;
  return fmi2OK;
}

/* ---- variables ---- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  size_t k;
  if (!core_allowed(c, MODE_ANY, "fmi2GetReal")) return fmi2Error;
  if (nvr > 0 && (!vr || !value)) return (fmi2Status)core_error(c, "fmi2GetReal: NULL array");
  for (k = 0; k < nvr; ++k) {
    if (core_get(c, vr[k], &value[k], "fmi2GetReal") != CORE_OK) return fmi2Error;
  }
  return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  size_t k;
  if (!core_allowed(c, MODE_INSTANTIATED | MODE_INIT | MODE_STEP, "fmi2SetReal")) {
    return fmi2Error;
  }
  if (nvr > 0 && (!vr || !value)) return (fmi2Status)core_error(c, "fmi2SetReal: NULL array");
  for (k = 0; k < nvr; ++k) {
    if (core_set(c, vr[k], value[k], "fmi2SetReal") != CORE_OK) return fmi2Error;
  }
  return fmi2OK;
}

static fmi2Status no_variables(srwnn_fmu *c, size_t nvr, const char *fname) {
  if (!core_allowed(c, MODE_ANY, fname)) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  core_log(c, CORE_ERROR, "logStatusError", "%s: this FMU has no such variables", fname);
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

/* ---- FMU state: a copy of the core (allocated here, never in fmi2DoStep) ---- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
  fmi2_srwnn *c = (fmi2_srwnn *)comp;
  srwnn_fmu *s;
  if (!core_allowed(&c->core, MODE_INSTANTIATED | MODE_INIT | MODE_STEP | MODE_TERMINATED,
                    "fmi2GetFMUstate")) return fmi2Error;
  if (!state) return (fmi2Status)core_error(&c->core, "fmi2GetFMUstate: NULL state");
  s = (srwnn_fmu *)*state;
  if (!s) {
    s = (srwnn_fmu *)fmi2_alloc(&c->cb, 1, sizeof *s);
    if (!s) return (fmi2Status)core_error(&c->core, "fmi2GetFMUstate: out of memory");
  }
  memcpy(s, &c->core, sizeof *s);
  *state = s;
  return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (!core_allowed(c, MODE_ANY, "fmi2SetFMUstate")) return fmi2Error;
  if (!state) return (fmi2Status)core_error(c, "fmi2SetFMUstate: NULL state");
  core_restore(c, (const srwnn_fmu *)state);
  return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
  fmi2_srwnn *c = (fmi2_srwnn *)comp;
  if (!core_allowed(&c->core, MODE_ANY, "fmi2FreeFMUstate")) return fmi2Error;
  if (!state || !*state) return fmi2OK;
  fmi2_free(&c->cb, *state);
  *state = NULL;
  return fmi2OK;
}

static fmi2Status unsupported(fmi2Component comp, const char *fname) {
  srwnn_fmu *c = (srwnn_fmu *)comp;
  if (c) core_log(c, CORE_ERROR, "logStatusError", "%s: not supported by this FMU", fname);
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
  (void)noSetFMUStatePriorToCurrentPoint;
  if (!core_allowed(c, MODE_STEP, "fmi2DoStep")) return fmi2Error;
  return (fmi2Status)core_do_step(c, currentCommunicationPoint, communicationStepSize);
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
  *value = core_time(c);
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
