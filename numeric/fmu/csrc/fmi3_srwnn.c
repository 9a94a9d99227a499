/* fmi3_srwnn.c: the FMI 3.0 co-simulation interface of an srwnn FMU.
 *
 * The behaviour (one step per sample, direct feedthrough of delta, the refusals, the error
 * state) is srwnn_fmu_core.h's; this file maps the FMI 3.0 functions onto it. Co-simulation
 * only, without event mode, early return or intermediate update (the modelDescription says
 * so); every other function of the standard is present and returns fmi3Error. FMI 3.0 has
 * no memory callbacks: the instance is malloc'ed in fmi3InstantiateCoSimulation, an FMU state
 * in fmi3GetFMUState, nothing anywhere else.
 */
#include "fmi3Functions.h"
#include "srwnn_fmu_core.h"

typedef struct {
  srwnn_fmu core; /* first: a srwnn_fmu pointer is a pointer to this struct */
  fmi3InstanceEnvironment env;
  fmi3LogMessageCallback log;
} fmi3_srwnn;

static void srwnn_fmu_emit(const srwnn_fmu *core, int status, const char *category,
                           const char *message) {
  const fmi3_srwnn *c = (const fmi3_srwnn *)core;
  if (c->log) c->log(c->env, (fmi3Status)status, category, message);
}

static fmi3Status unsupported(fmi3Instance instance, const char *fname) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (c) core_log(c, CORE_ERROR, "logStatusError", "%s: not supported by this FMU", fname);
  return fmi3Error;
}

/* ---- common functions ---- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  (void)nCategories;
  (void)categories;
  if (!core_allowed(c, MODE_ANY, "fmi3SetDebugLogging")) return fmi3Error;
  c->debug = loggingOn ? 1 : 0;
  return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
  (void)instanceName;
  (void)instantiationToken;
  (void)resourcePath;
  (void)visible;
  (void)loggingOn;
  if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                             "fmi3InstantiateModelExchange: this FMU is for co-simulation only");
  return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
  fmi3_srwnn *c;
  const char *why = NULL;
  (void)instanceName;
  (void)resourcePath;
  (void)visible;
  (void)earlyReturnAllowed; /* the FMU never returns early */
  (void)requiredIntermediateVariables;
  (void)intermediateUpdate;
  if (!instantiationToken || strcmp(instantiationToken, SRWNN_FMU_TOKEN) != 0) {
    why = "fmi3InstantiateCoSimulation: the instantiation token is not this FMU's "
          "(modelDescription.xml and binary from different exports?)";
  } else if (eventModeUsed) {
    why = "fmi3InstantiateCoSimulation: this FMU has no event mode (hasEventMode=false)";
  } else if (nRequiredIntermediateVariables > 0) {
    why = "fmi3InstantiateCoSimulation: this FMU provides no intermediate update";
  }
  if (why) {
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError", why);
    return NULL;
  }
  c = (fmi3_srwnn *)calloc(1, sizeof *c);
  if (!c) return NULL;
  c->env = instanceEnvironment;
  c->log = logMessage;
  c->core.debug = loggingOn ? 1 : 0;
  core_defaults(&c->core);
  c->core.mode = MODE_INSTANTIATED;
  core_log(&c->core, CORE_OK, "logAll", "fmi3InstantiateCoSimulation: %s, design fingerprint "
           "%s", SRWNN_FMU_KIND, SRWNN_FMU_FINGERPRINT);
  return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption,
    fmi3UnlockPreemptionCallback unlockPreemption) {
  (void)instanceName;
  (void)instantiationToken;
  (void)resourcePath;
  (void)visible;
  (void)loggingOn;
  (void)clockUpdate;
  (void)lockPreemption;
  (void)unlockPreemption;
  if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                             "fmi3InstantiateScheduledExecution: this FMU is for "
                             "co-simulation only");
  return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  (void)toleranceDefined;
  (void)tolerance;
  (void)stopTimeDefined;
  (void)stopTime;
  if (!core_allowed(c, MODE_INSTANTIATED, "fmi3EnterInitializationMode")) return fmi3Error;
  if (!isfinite(startTime)) return (fmi3Status)core_error(c, "startTime = %g must be finite",
                                                          startTime);
  c->t_start = startTime;
  c->mode = MODE_INIT;
  core_load_start(c);
  return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_INIT, "fmi3ExitInitializationMode")) return fmi3Error;
  c->mode = MODE_STEP; /* no event mode: straight to step mode */
  return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3EnterEventMode");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_STEP | MODE_INIT, "fmi3Terminate")) return fmi3Error;
  c->mode = MODE_TERMINATED;
  return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_ANY, "fmi3Reset")) return fmi3Error;
  core_defaults(c);
  c->mode = MODE_INSTANTIATED;
  return fmi3OK;
}

/* ---- variables: every one is a Float64 scalar ---- */

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  size_t k;
  if (!core_allowed(c, MODE_ANY, "fmi3GetFloat64")) return fmi3Error;
  if (nValues != nValueReferences) {
    return (fmi3Status)core_error(c, "fmi3GetFloat64: %zu values for %zu scalar variables",
                                  nValues, nValueReferences);
  }
  if (nValues > 0 && (!valueReferences || !values)) {
    return (fmi3Status)core_error(c, "fmi3GetFloat64: NULL array");
  }
  for (k = 0; k < nValues; ++k) {
    if (core_get(c, valueReferences[k], &values[k], "fmi3GetFloat64") != CORE_OK) {
      return fmi3Error;
    }
  }
  return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[],
                          size_t nValues) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  size_t k;
  if (!core_allowed(c, MODE_INSTANTIATED | MODE_INIT | MODE_STEP, "fmi3SetFloat64")) {
    return fmi3Error;
  }
  if (nValues != nValueReferences) {
    return (fmi3Status)core_error(c, "fmi3SetFloat64: %zu values for %zu scalar variables",
                                  nValues, nValueReferences);
  }
  if (nValues > 0 && (!valueReferences || !values)) {
    return (fmi3Status)core_error(c, "fmi3SetFloat64: NULL array");
  }
  for (k = 0; k < nValues; ++k) {
    if (core_set(c, valueReferences[k], values[k], "fmi3SetFloat64") != CORE_OK) {
      return fmi3Error;
    }
  }
  return fmi3OK;
}

static fmi3Status no_variables(fmi3Instance instance, size_t nvr, const char *fname) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_ANY, fname)) return fmi3Error;
  if (nvr == 0) return fmi3OK;
  core_log(c, CORE_ERROR, "logStatusError", "%s: this FMU has no such variables", fname);
  return fmi3Error;
}

/* The getters and setters of the types this FMU has no variable of. */
#define NO_GET(Name, T)                                                                    \
  fmi3Status fmi3Get##Name(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                           T values[], size_t nValues) {                                   \
    (void)vr;                                                                              \
    (void)values;                                                                          \
    (void)nValues;                                                                         \
    return no_variables(instance, nvr, "fmi3Get" #Name);                                   \
  }
#define NO_SET(Name, T)                                                                    \
  fmi3Status fmi3Set##Name(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                           const T values[], size_t nValues) {                             \
    (void)vr;                                                                              \
    (void)values;                                                                          \
    (void)nValues;                                                                         \
    return no_variables(instance, nvr, "fmi3Set" #Name);                                   \
  }

NO_GET(Float32, fmi3Float32)
NO_GET(Int8, fmi3Int8)
NO_GET(UInt8, fmi3UInt8)
NO_GET(Int16, fmi3Int16)
NO_GET(UInt16, fmi3UInt16)
NO_GET(Int32, fmi3Int32)
NO_GET(UInt32, fmi3UInt32)
NO_GET(Int64, fmi3Int64)
NO_GET(UInt64, fmi3UInt64)
NO_GET(Boolean, fmi3Boolean)
NO_GET(String, fmi3String)
NO_SET(Float32, fmi3Float32)
NO_SET(Int8, fmi3Int8)
NO_SET(UInt8, fmi3UInt8)
NO_SET(Int16, fmi3Int16)
NO_SET(UInt16, fmi3UInt16)
NO_SET(Int32, fmi3Int32)
NO_SET(UInt32, fmi3UInt32)
NO_SET(Int64, fmi3Int64)
NO_SET(UInt64, fmi3UInt64)
NO_SET(Boolean, fmi3Boolean)
NO_SET(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
  (void)valueReferences;
  (void)valueSizes;
  (void)values;
  (void)nValues;
  return no_variables(instance, nValueReferences, "fmi3GetBinary");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
  (void)valueReferences;
  (void)valueSizes;
  (void)values;
  (void)nValues;
  return no_variables(instance, nValueReferences, "fmi3SetBinary");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
  (void)valueReferences;
  (void)values;
  return no_variables(instance, nValueReferences, "fmi3GetClock");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
  (void)valueReferences;
  (void)values;
  return no_variables(instance, nValueReferences, "fmi3SetClock");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
  (void)valueReference;
  (void)nDependencies;
  return unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
  (void)dependent;
  (void)elementIndicesOfDependent;
  (void)independents;
  (void)elementIndicesOfIndependents;
  (void)dependencyKinds;
  (void)nDependencies;
  return unsupported(instance, "fmi3GetVariableDependencies");
}

/* ---- FMU state: a copy of the core (allocated here, never in fmi3DoStep) ---- */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
  srwnn_fmu *c = (srwnn_fmu *)instance, *s;
  if (!core_allowed(c, MODE_INSTANTIATED | MODE_INIT | MODE_STEP | MODE_TERMINATED,
                    "fmi3GetFMUState")) return fmi3Error;
  if (!FMUState) return (fmi3Status)core_error(c, "fmi3GetFMUState: NULL state");
  s = (srwnn_fmu *)*FMUState;
  if (!s) {
    s = (srwnn_fmu *)malloc(sizeof *s);
    if (!s) return (fmi3Status)core_error(c, "fmi3GetFMUState: out of memory");
  }
  memcpy(s, c, sizeof *s);
  *FMUState = s;
  return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_ANY, "fmi3SetFMUState")) return fmi3Error;
  if (!FMUState) return (fmi3Status)core_error(c, "fmi3SetFMUState: NULL state");
  core_restore(c, (const srwnn_fmu *)FMUState);
  return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!core_allowed(c, MODE_ANY, "fmi3FreeFMUState")) return fmi3Error;
  if (!FMUState || !*FMUState) return fmi3OK;
  free(*FMUState);
  *FMUState = NULL;
  return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size) {
  (void)FMUState;
  (void)size;
  return unsupported(instance, "fmi3SerializedFMUStateSize");
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
  (void)FMUState;
  (void)serializedState;
  (void)size;
  return unsupported(instance, "fmi3SerializeFMUState");
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
  (void)serializedState;
  (void)size;
  (void)FMUState;
  return unsupported(instance, "fmi3DeserializeFMUState");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance,
                                        const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
  (void)unknowns;
  (void)nUnknowns;
  (void)knowns;
  (void)nKnowns;
  (void)seed;
  (void)nSeed;
  (void)sensitivity;
  (void)nSensitivity;
  return unsupported(instance, "fmi3GetDirectionalDerivative");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
  (void)unknowns;
  (void)nUnknowns;
  (void)knowns;
  (void)nKnowns;
  (void)seed;
  (void)nSeed;
  (void)sensitivity;
  (void)nSensitivity;
  return unsupported(instance, "fmi3GetAdjointDerivative");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3EnterConfigurationMode");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3ExitConfigurationMode");
}

/* ---- clocks (none) ---- */

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
  (void)valueReferences;
  (void)intervals;
  (void)qualifiers;
  return no_variables(instance, nValueReferences, "fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
  (void)valueReferences;
  (void)counters;
  (void)resolutions;
  (void)qualifiers;
  return no_variables(instance, nValueReferences, "fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
  (void)valueReferences;
  (void)shifts;
  return no_variables(instance, nValueReferences, "fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance,
                                const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
  (void)valueReferences;
  (void)counters;
  (void)resolutions;
  return no_variables(instance, nValueReferences, "fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
  (void)valueReferences;
  (void)intervals;
  return no_variables(instance, nValueReferences, "fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
  (void)valueReferences;
  (void)counters;
  (void)resolutions;
  return no_variables(instance, nValueReferences, "fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
  (void)valueReferences;
  (void)shifts;
  return no_variables(instance, nValueReferences, "fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance,
                                const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
  (void)valueReferences;
  (void)counters;
  (void)resolutions;
  return no_variables(instance, nValueReferences, "fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
  return unsupported(instance, "fmi3EvaluateDiscreteStates");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance,
                                    fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
  (void)discreteStatesNeedUpdate;
  (void)terminateSimulation;
  (void)nominalsOfContinuousStatesChanged;
  (void)valuesOfContinuousStatesChanged;
  (void)nextEventTimeDefined;
  (void)nextEventTime;
  return unsupported(instance, "fmi3UpdateDiscreteStates");
}

/* ---- model exchange (not this FMU's interface) ---- */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3EnterContinuousTimeMode");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
  (void)noSetFMUStatePriorToCurrentPoint;
  (void)enterEventMode;
  (void)terminateSimulation;
  return unsupported(instance, "fmi3CompletedIntegratorStep");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
  (void)time;
  return unsupported(instance, "fmi3SetTime");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  (void)continuousStates;
  (void)nContinuousStates;
  return unsupported(instance, "fmi3SetContinuousStates");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
  (void)derivatives;
  (void)nContinuousStates;
  return unsupported(instance, "fmi3GetContinuousStateDerivatives");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
  (void)eventIndicators;
  (void)nEventIndicators;
  return unsupported(instance, "fmi3GetEventIndicators");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  (void)continuousStates;
  (void)nContinuousStates;
  return unsupported(instance, "fmi3GetContinuousStates");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
  (void)nominals;
  (void)nContinuousStates;
  return unsupported(instance, "fmi3GetNominalsOfContinuousStates");
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!c || !nEventIndicators) return fmi3Error;
  *nEventIndicators = 0;
  return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  if (!c || !nContinuousStates) return fmi3Error;
  *nContinuousStates = 0;
  return fmi3OK;
}

/* ---- co-simulation ---- */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3EnterStepMode (no event mode: step mode follows "
                               "initialization)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
  (void)valueReferences;
  (void)nValueReferences;
  (void)orders;
  (void)values;
  (void)nValues;
  return unsupported(instance, "fmi3GetOutputDerivatives");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
  srwnn_fmu *c = (srwnn_fmu *)instance;
  int status;
  (void)noSetFMUStatePriorToCurrentPoint;
  if (!core_allowed(c, MODE_STEP, "fmi3DoStep")) return fmi3Error;
  status = core_do_step(c, currentCommunicationPoint, communicationStepSize);
  if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
  if (terminateSimulation) *terminateSimulation = fmi3False;
  if (earlyReturn) *earlyReturn = fmi3False;
  if (lastSuccessfulTime) *lastSuccessfulTime = core_time(c);
  return (fmi3Status)status;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
  (void)clockReference;
  (void)activationTime;
  return unsupported(instance, "fmi3ActivateModelPartition");
}
