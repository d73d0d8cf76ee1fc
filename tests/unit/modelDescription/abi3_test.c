/* C ABI of the FMI 3.0 headers (standard sections 2.2.2-2.2.5), checked from plain C99 as an
 * importer written in C sees them, plus fmi3GetVersion of the real flm_test_lag.so (the same binary
 * that answers fmi2GetVersion). Compile-time checks as in abi_test.c: negative array sizes, and type
 * identity by redeclaring one object with both types. Exit 0 on success, 1 with a message. */

#define _POSIX_C_SOURCE 200809L

#include <dlfcn.h>
#include <fmi3/fmi3Functions.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define FLM_STATIC_CHECK(cond, name) typedef char flm_static_check_##name[(cond) ? 1 : -1]

/* Platform types: exactly the standard's C types */
extern fmi3Float32 flm_abi_float32;
extern float flm_abi_float32;
extern fmi3Float64 flm_abi_float64;
extern double flm_abi_float64;
extern fmi3Int8 flm_abi_int8;
extern int8_t flm_abi_int8;
extern fmi3UInt8 flm_abi_uint8;
extern uint8_t flm_abi_uint8;
extern fmi3Int16 flm_abi_int16;
extern int16_t flm_abi_int16;
extern fmi3UInt16 flm_abi_uint16;
extern uint16_t flm_abi_uint16;
extern fmi3Int32 flm_abi_int32;
extern int32_t flm_abi_int32;
extern fmi3UInt32 flm_abi_uint32;
extern uint32_t flm_abi_uint32;
extern fmi3Int64 flm_abi_int64;
extern int64_t flm_abi_int64;
extern fmi3UInt64 flm_abi_uint64;
extern uint64_t flm_abi_uint64;
extern fmi3Boolean flm_abi_boolean;
extern bool flm_abi_boolean;
extern fmi3Clock flm_abi_clock;
extern bool flm_abi_clock;
extern fmi3Char flm_abi_char;
extern char flm_abi_char;
extern fmi3String flm_abi_string;
extern const char* flm_abi_string;
extern fmi3Byte flm_abi_byte;
extern uint8_t flm_abi_byte;
extern fmi3Binary flm_abi_binary;
extern const uint8_t* flm_abi_binary;
extern fmi3ValueReference flm_abi_vr;
extern uint32_t flm_abi_vr;
extern fmi3Instance flm_abi_instance;
extern void* flm_abi_instance;
extern fmi3InstanceEnvironment flm_abi_environment;
extern void* flm_abi_environment;
extern fmi3FMUState flm_abi_state;
extern void* flm_abi_state;

FLM_STATIC_CHECK(sizeof(fmi3Boolean) == 1, boolean_is_one_byte);
FLM_STATIC_CHECK(fmi3True == 1 && fmi3False == 0, boolean_values);
FLM_STATIC_CHECK(fmi3ClockActive == 1 && fmi3ClockInactive == 0, clock_values);
FLM_STATIC_CHECK(sizeof(fmi3Float64) == 8 && sizeof(fmi3Float32) == 4, float_sizes);
FLM_STATIC_CHECK(sizeof(fmi3Version) == sizeof("3.0"), version_length);

/* fmi3Status */
FLM_STATIC_CHECK(fmi3OK == 0, ok_0);
FLM_STATIC_CHECK(fmi3Warning == 1, warning_1);
FLM_STATIC_CHECK(fmi3Discard == 2, discard_2);
FLM_STATIC_CHECK(fmi3Error == 3, error_3);
FLM_STATIC_CHECK(fmi3Fatal == 4, fatal_4);

/* fmi3DependencyKind and fmi3IntervalQualifier */
FLM_STATIC_CHECK(fmi3Independent == 0 && fmi3Constant == 1 && fmi3Fixed == 2, dependency_0_2);
FLM_STATIC_CHECK(fmi3Tunable == 3 && fmi3Discrete == 4 && fmi3Dependent == 5, dependency_3_5);
FLM_STATIC_CHECK(fmi3IntervalNotYetKnown == 0 && fmi3IntervalUnchanged == 1 && fmi3IntervalChanged == 2,
                 interval_qualifier);

/* The exported declarations have the standard's prototypes (a conflicting redeclaration would not
 * compile; declarations alone create no link-time reference). */
extern const char* fmi3GetVersion(void);
extern fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,
    fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
    fmi3IntermediateUpdateCallback intermediateUpdate);
extern void fmi3FreeInstance(fmi3Instance instance);
extern fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                              fmi3Float64 tolerance, fmi3Float64 startTime,
                                              fmi3Boolean stopTimeDefined, fmi3Float64 stopTime);
extern fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                 size_t nValueReferences, fmi3Float64 values[], size_t nValues);
extern fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const size_t valueSizes[], const fmi3Binary values[],
                                size_t nValues);
extern fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                          size_t size, fmi3FMUState* FMUState);
extern fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                             fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                             fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                             fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime);
extern fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate,
                                           fmi3Boolean* terminateSimulation,
                                           fmi3Boolean* nominalsOfContinuousStatesChanged,
                                           fmi3Boolean* valuesOfContinuousStatesChanged,
                                           fmi3Boolean* nextEventTimeDefined, fmi3Float64* nextEventTime);

/* The callback types */
static void my_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                      fmi3String message) {
    (void)env;
    (void)status;
    (void)category;
    (void)message;
}
static const fmi3LogMessageCallback flm_abi_logger = my_logger;

static int failures = 0;

static void check(int ok, const char* what) {
    if (!ok) {
        fprintf(stderr, "abi3_test: FAILED: %s\n", what);
        ++failures;
    }
}

typedef const char* version_fn(void);

static version_fn* symbol(void* lib, const char* name) {
    version_fn* fn = NULL;
    void* p = dlsym(lib, name);
    if (p == NULL)
        return NULL;
    /* ISO C has no object-to-function pointer conversion; POSIX guarantees the representation. */
    memcpy(&fn, &p, sizeof fn);
    return fn;
}

int main(void) {
    void* lib;
    version_fn* v3;
    version_fn* v2;

    check(strcmp(fmi3Version, "3.0") == 0, "fmi3Version is \"3.0\"");
    check(flm_abi_logger != NULL, "fmi3LogMessageCallback takes (environment, status, category, message)");

    lib = dlopen(FLM_TEST_LAG_SO, RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        fprintf(stderr, "abi3_test: cannot dlopen %s: %s\n", FLM_TEST_LAG_SO, dlerror());
        return 1;
    }
    v3 = symbol(lib, "fmi3GetVersion");
    v2 = symbol(lib, "fmi2GetVersion");
    check(v3 != NULL, "flm_test_lag.so exports fmi3GetVersion");
    check(v2 != NULL, "the same binary exports fmi2GetVersion");
    if (v3 != NULL)
        check(strcmp(v3(), "3.0") == 0, "fmi3GetVersion() == \"3.0\"");
    if (v2 != NULL)
        check(strcmp(v2(), "2.0") == 0, "fmi2GetVersion() == \"2.0\"");
    check(dlsym(lib, "fmi3GetContinuousStates") == NULL, "no Model Exchange functions are exported");
    dlclose(lib);

    if (failures != 0) {
        fprintf(stderr, "abi3_test: %d check(s) failed\n", failures);
        return 1;
    }
    return 0;
}
