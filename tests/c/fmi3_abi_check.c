/* Compiled by tests/fmi_header.rs against the official fmi3Functions.h AND the cbindgen header
 * of the Rust exports: a signature that differs from the standard is a compile error (the two
 * declarations conflict), and every export is assigned to a pointer of its official typedef.
 * At run time it instantiates the FMU from argv[1] (resource path) and argv[2] (instantiation
 * token), reads the arrays of argv[3] thrusters, steps with early return, and leaves an FMU
 * state to fmi3FreeInstance (valgrind, when the test runs it, sees that it is freed). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"
#include "tmf_fmi3.h"

#define CHECK_TYPE(name) name##TYPE *const p_##name = name;
CHECK_TYPE(fmi3GetVersion)
CHECK_TYPE(fmi3SetDebugLogging)
CHECK_TYPE(fmi3InstantiateModelExchange)
CHECK_TYPE(fmi3InstantiateCoSimulation)
CHECK_TYPE(fmi3InstantiateScheduledExecution)
CHECK_TYPE(fmi3FreeInstance)
CHECK_TYPE(fmi3EnterInitializationMode)
CHECK_TYPE(fmi3ExitInitializationMode)
CHECK_TYPE(fmi3EnterEventMode)
CHECK_TYPE(fmi3Terminate)
CHECK_TYPE(fmi3Reset)
CHECK_TYPE(fmi3GetFloat32)
CHECK_TYPE(fmi3GetFloat64)
CHECK_TYPE(fmi3GetInt8)
CHECK_TYPE(fmi3GetUInt8)
CHECK_TYPE(fmi3GetInt16)
CHECK_TYPE(fmi3GetUInt16)
CHECK_TYPE(fmi3GetInt32)
CHECK_TYPE(fmi3GetUInt32)
CHECK_TYPE(fmi3GetInt64)
CHECK_TYPE(fmi3GetUInt64)
CHECK_TYPE(fmi3GetBoolean)
CHECK_TYPE(fmi3GetString)
CHECK_TYPE(fmi3GetBinary)
CHECK_TYPE(fmi3GetClock)
CHECK_TYPE(fmi3SetFloat32)
CHECK_TYPE(fmi3SetFloat64)
CHECK_TYPE(fmi3SetInt8)
CHECK_TYPE(fmi3SetUInt8)
CHECK_TYPE(fmi3SetInt16)
CHECK_TYPE(fmi3SetUInt16)
CHECK_TYPE(fmi3SetInt32)
CHECK_TYPE(fmi3SetUInt32)
CHECK_TYPE(fmi3SetInt64)
CHECK_TYPE(fmi3SetUInt64)
CHECK_TYPE(fmi3SetBoolean)
CHECK_TYPE(fmi3SetString)
CHECK_TYPE(fmi3SetBinary)
CHECK_TYPE(fmi3SetClock)
CHECK_TYPE(fmi3GetNumberOfVariableDependencies)
CHECK_TYPE(fmi3GetVariableDependencies)
CHECK_TYPE(fmi3GetFMUState)
CHECK_TYPE(fmi3SetFMUState)
CHECK_TYPE(fmi3FreeFMUState)
CHECK_TYPE(fmi3SerializedFMUStateSize)
CHECK_TYPE(fmi3SerializeFMUState)
CHECK_TYPE(fmi3DeserializeFMUState)
CHECK_TYPE(fmi3GetDirectionalDerivative)
CHECK_TYPE(fmi3GetAdjointDerivative)
CHECK_TYPE(fmi3EnterConfigurationMode)
CHECK_TYPE(fmi3ExitConfigurationMode)
CHECK_TYPE(fmi3GetIntervalDecimal)
CHECK_TYPE(fmi3GetIntervalFraction)
CHECK_TYPE(fmi3GetShiftDecimal)
CHECK_TYPE(fmi3GetShiftFraction)
CHECK_TYPE(fmi3SetIntervalDecimal)
CHECK_TYPE(fmi3SetIntervalFraction)
CHECK_TYPE(fmi3SetShiftDecimal)
CHECK_TYPE(fmi3SetShiftFraction)
CHECK_TYPE(fmi3EvaluateDiscreteStates)
CHECK_TYPE(fmi3UpdateDiscreteStates)
CHECK_TYPE(fmi3EnterStepMode)
CHECK_TYPE(fmi3GetOutputDerivatives)
CHECK_TYPE(fmi3DoStep)
CHECK_TYPE(fmi3EnterContinuousTimeMode)
CHECK_TYPE(fmi3CompletedIntegratorStep)
CHECK_TYPE(fmi3SetTime)
CHECK_TYPE(fmi3SetContinuousStates)
CHECK_TYPE(fmi3GetContinuousStateDerivatives)
CHECK_TYPE(fmi3GetEventIndicators)
CHECK_TYPE(fmi3GetContinuousStates)
CHECK_TYPE(fmi3GetNominalsOfContinuousStates)
CHECK_TYPE(fmi3GetNumberOfEventIndicators)
CHECK_TYPE(fmi3GetNumberOfContinuousStates)
CHECK_TYPE(fmi3ActivateModelPartition)

static int messages = 0;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    printf("LOG [%s] status=%d category=%s: %s\n", (const char *)env, (int)status, category,
           message);
    messages++;
}

#define EXPECT(cond) do { if (!(cond)) { printf("FAILED: %s (line %d)\n", #cond, __LINE__); return 1; } } while (0)

int main(int argc, char **argv) {
    fmi3Instance c;
    fmi3ValueReference vr_fx, vr_thrust, vr_available, vr_n;
    fmi3Float64 fx = 4.0, t = 0.0, last = 0.0, *thrust;
    fmi3Boolean event, terminate, early, *available;
    fmi3UInt64 n = 0;
    fmi3FMUState state = NULL;
    size_t n_thrusters, size = 0;
    int k, early_returns = 0;
    EXPECT(argc == 8);
    vr_fx = (fmi3ValueReference)atoi(argv[3]);
    vr_thrust = (fmi3ValueReference)atoi(argv[4]);
    vr_available = (fmi3ValueReference)atoi(argv[5]);
    vr_n = (fmi3ValueReference)atoi(argv[6]);
    n_thrusters = (size_t)atoi(argv[7]);
    thrust = calloc(n_thrusters, sizeof(fmi3Float64));
    available = calloc(n_thrusters, sizeof(fmi3Boolean));
    EXPECT(strcmp(p_fmi3GetVersion(), fmi3Version) == 0);
    /* Model exchange and scheduled execution are not offered; the refusals are logged. */
    EXPECT(p_fmi3InstantiateModelExchange("x", argv[2], argv[1], fmi3False, fmi3False, "me", logger) == NULL);
    EXPECT(p_fmi3InstantiateScheduledExecution("x", argv[2], argv[1], fmi3False, fmi3False, "se", logger, NULL, NULL, NULL) == NULL);
    EXPECT(messages == 2);
    /* A wrong token is refused. */
    EXPECT(p_fmi3InstantiateCoSimulation("x", "{wrong}", argv[1], fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, "cs", logger, NULL) == NULL);
    EXPECT(p_fmi3DoStep(NULL, 0.0, 1.0, fmi3True, &event, &terminate, &early, &last) == fmi3Error);
    p_fmi3FreeInstance(NULL);

    c = p_fmi3InstantiateCoSimulation("abi", argv[2], argv[1], fmi3False, fmi3True, fmi3False, fmi3True, NULL, 0, "abi", logger, NULL);
    EXPECT(c != NULL);
    {
        fmi3String categories[1] = {"100%d%s"};
        EXPECT(p_fmi3SetDebugLogging(c, fmi3True, 1, categories) == fmi3Error);
    }
    EXPECT(p_fmi3EnterConfigurationMode(c) == fmi3OK);
    EXPECT(p_fmi3SetFloat64(c, &vr_fx, 1, &fx, 1) == fmi3Error); /* only structural parameters */
    EXPECT(p_fmi3SetUInt64(c, &vr_n, 1, &n, 1) == fmi3Error); /* the layout fixes it */
    n = n_thrusters;
    EXPECT(p_fmi3SetUInt64(c, &vr_n, 1, &n, 1) == fmi3OK);
    EXPECT(p_fmi3ExitConfigurationMode(c) == fmi3OK);
    EXPECT(p_fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK);
    EXPECT(p_fmi3ExitInitializationMode(c) == fmi3OK);
    EXPECT(p_fmi3SetFloat64(c, &vr_fx, 1, &fx, 1) == fmi3OK);
    {
        /* An array one byte off its alignment is refused, not read. */
        unsigned char raw[2 * sizeof(fmi3Float64)];
        fmi3Float64 *odd = (fmi3Float64 *)(void *)(raw + 1);
        EXPECT(p_fmi3GetFloat64(c, &vr_fx, 1, odd, 1) == fmi3Error);
    }
    for (k = 0; k < 40 && t < 1.2 - 1e-9; k++) {
        EXPECT(p_fmi3DoStep(c, t, 1.2 - t, fmi3True, &event, &terminate, &early, &last) == fmi3OK);
        EXPECT(!event && !terminate && last > t);
        early_returns += early ? 1 : 0;
        t = last;
    }
    EXPECT(early_returns >= 2);
    EXPECT(p_fmi3GetFloat64(c, &vr_thrust, 1, thrust, n_thrusters) == fmi3OK);
    EXPECT(p_fmi3GetFloat64(c, &vr_thrust, 1, thrust, n_thrusters - 1) == fmi3Error);
    EXPECT(p_fmi3GetBoolean(c, &vr_available, 1, available, n_thrusters) == fmi3OK);
    EXPECT(available[0] && available[n_thrusters - 1]);
    EXPECT(p_fmi3GetFMUState(c, &state) == fmi3OK && state != NULL);
    EXPECT(p_fmi3SerializedFMUStateSize(c, state, &size) == fmi3OK && size > 0);
    EXPECT(p_fmi3SetTime(c, 1.0) == fmi3Error);
    EXPECT(p_fmi3ActivateModelPartition(c, 0, 1.0) == fmi3Error);
    EXPECT(p_fmi3Terminate(c) == fmi3OK);
    /* The state is left to fmi3FreeInstance. */
    p_fmi3FreeInstance(c);
    free(thrust);
    free(available);
    printf("ABI OK, %d messages, %d early returns\n", messages, early_returns);
    return 0;
}
