/* Compiled by tests/fmi_header.rs against the official fmi2Functions.h AND the cbindgen header
 * of the Rust exports: a signature that differs from the standard is a compile error (the two
 * declarations conflict), and every export is assigned to a pointer of its official typedef.
 * At run time it instantiates the FMU from argv[1] (resource URI) and argv[2] (GUID), checks
 * that messages arrive as a "%s" format with one argument, and runs a few steps. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "tmf_fmi2.h"

#define CHECK_TYPE(name) name##TYPE *const p_##name = name;
CHECK_TYPE(fmi2GetTypesPlatform)
CHECK_TYPE(fmi2GetVersion)
CHECK_TYPE(fmi2SetDebugLogging)
CHECK_TYPE(fmi2Instantiate)
CHECK_TYPE(fmi2FreeInstance)
CHECK_TYPE(fmi2SetupExperiment)
CHECK_TYPE(fmi2EnterInitializationMode)
CHECK_TYPE(fmi2ExitInitializationMode)
CHECK_TYPE(fmi2Terminate)
CHECK_TYPE(fmi2Reset)
CHECK_TYPE(fmi2GetReal)
CHECK_TYPE(fmi2GetInteger)
CHECK_TYPE(fmi2GetBoolean)
CHECK_TYPE(fmi2GetString)
CHECK_TYPE(fmi2SetReal)
CHECK_TYPE(fmi2SetInteger)
CHECK_TYPE(fmi2SetBoolean)
CHECK_TYPE(fmi2SetString)
CHECK_TYPE(fmi2GetFMUstate)
CHECK_TYPE(fmi2SetFMUstate)
CHECK_TYPE(fmi2FreeFMUstate)
CHECK_TYPE(fmi2SerializedFMUstateSize)
CHECK_TYPE(fmi2SerializeFMUstate)
CHECK_TYPE(fmi2DeSerializeFMUstate)
CHECK_TYPE(fmi2GetDirectionalDerivative)
CHECK_TYPE(fmi2SetRealInputDerivatives)
CHECK_TYPE(fmi2GetRealOutputDerivatives)
CHECK_TYPE(fmi2DoStep)
CHECK_TYPE(fmi2CancelStep)
CHECK_TYPE(fmi2GetStatus)
CHECK_TYPE(fmi2GetRealStatus)
CHECK_TYPE(fmi2GetIntegerStatus)
CHECK_TYPE(fmi2GetBooleanStatus)
CHECK_TYPE(fmi2GetStringStatus)

static int messages = 0;
static int bad_formats = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String format, ...) {
    va_list args;
    (void)env;
    if (strcmp(format, "%s") != 0) {
        bad_formats++;
    }
    va_start(args, format);
    printf("LOG [%s] status=%d category=%s: ", name, (int)status, category);
    vprintf(format, args);
    printf("\n");
    va_end(args);
    messages++;
}

#define EXPECT(cond) do { if (!(cond)) { printf("FAILED: %s (line %d)\n", #cond, __LINE__); return 1; } } while (0)

int main(int argc, char **argv) {
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2CallbackFunctions no_logger = {NULL, NULL, NULL, NULL, NULL};
    fmi2Component c;
    fmi2ValueReference vr_fx = 0;
    fmi2Real value = 0.0;
    int k;
    EXPECT(argc == 4);
    EXPECT(strcmp(p_fmi2GetVersion(), fmi2Version) == 0);
    EXPECT(strcmp(p_fmi2GetTypesPlatform(), fmi2TypesPlatform) == 0);
    /* A null function table and a null logger are rejected. */
    EXPECT(p_fmi2Instantiate("x", fmi2CoSimulation, argv[2], argv[1], NULL, fmi2False, fmi2False) == NULL);
    EXPECT(p_fmi2Instantiate("x", fmi2CoSimulation, argv[2], argv[1], &no_logger, fmi2False, fmi2False) == NULL);
    /* Model exchange is not offered; the refusal is logged. */
    EXPECT(p_fmi2Instantiate("x", fmi2ModelExchange, argv[2], argv[1], &callbacks, fmi2False, fmi2False) == NULL);
    EXPECT(messages == 1);
    /* A null component is rejected without crashing. */
    EXPECT(p_fmi2DoStep(NULL, 0.0, 1.0, fmi2True) == fmi2Error);
    p_fmi2FreeInstance(NULL);

    c = p_fmi2Instantiate("abi", fmi2CoSimulation, argv[2], argv[1], &callbacks, fmi2False, fmi2True);
    EXPECT(c != NULL);
    vr_fx = (fmi2ValueReference)atoi(argv[3]);
    EXPECT(p_fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    EXPECT(p_fmi2EnterInitializationMode(c) == fmi2OK);
    EXPECT(p_fmi2ExitInitializationMode(c) == fmi2OK);
    /* A message containing '%' must reach the logger verbatim: unknown category "100%". */
    {
        fmi2String categories[1] = {"100%d%s"};
        EXPECT(p_fmi2SetDebugLogging(c, fmi2True, 1, categories) == fmi2Error);
    }
    value = 1.0;
    EXPECT(p_fmi2SetReal(c, &vr_fx, 1, &value) == fmi2OK);
    for (k = 0; k < 10; k++) {
        EXPECT(p_fmi2DoStep(c, k * 0.003, 0.003, fmi2True) == fmi2OK);
    }
    EXPECT(p_fmi2GetReal(c, &vr_fx, 1, &value) == fmi2OK && value == 1.0);
    EXPECT(p_fmi2GetReal(c, &vr_fx, 1, NULL) == fmi2Error);
    EXPECT(p_fmi2Terminate(c) == fmi2OK);
    p_fmi2FreeInstance(c);
    EXPECT(bad_formats == 0);
    printf("ABI OK, %d messages\n", messages);
    return 0;
}
