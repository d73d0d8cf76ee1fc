/* C ABI of the FMI 2.0 headers (standard sections 2.1.2-2.1.5), checked from plain C99, as an
 * importer written in C sees them, plus the two version queries of the real flm_test_lag.so.
 *
 * C99 has no _Static_assert (C11), and GCC -std=c99 -Wpedantic rejects it, so the compile-time
 * checks use the classic negative-array-size typedef. Type identity (fmi2Boolean *is* int, not
 * just the same size) is checked by redeclaring one object with both types: conflicting types in
 * a redeclaration are a hard error in every C standard. Exit 0 on success, 1 with a message. */

#define _POSIX_C_SOURCE 200809L

#include <dlfcn.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <fmi2/fmi2Functions.h>

#define FLM_STATIC_CHECK(cond, name) typedef char flm_static_check_##name[(cond) ? 1 : -1]

/* Platform types */
extern fmi2Boolean flm_abi_boolean_is_int;
extern int flm_abi_boolean_is_int;
extern fmi2Real flm_abi_real_is_double;
extern double flm_abi_real_is_double;
extern fmi2Integer flm_abi_integer_is_int;
extern int flm_abi_integer_is_int;
extern fmi2ValueReference flm_abi_vr_is_unsigned;
extern unsigned int flm_abi_vr_is_unsigned;
extern fmi2Byte flm_abi_byte_is_char;
extern char flm_abi_byte_is_char;
extern fmi2String flm_abi_string_is_const_char_ptr;
extern const char* flm_abi_string_is_const_char_ptr;
extern fmi2Component flm_abi_component_is_void_ptr;
extern void* flm_abi_component_is_void_ptr;

FLM_STATIC_CHECK(sizeof(fmi2Boolean) == sizeof(int), boolean_size);
FLM_STATIC_CHECK(fmi2True == 1, true_is_1);
FLM_STATIC_CHECK(fmi2False == 0, false_is_0);
FLM_STATIC_CHECK(sizeof(fmi2Real) == 8, real_is_8_bytes);
FLM_STATIC_CHECK(sizeof(fmi2TypesPlatform) == sizeof("default"), types_platform_length);

/* fmi2Status */
FLM_STATIC_CHECK(fmi2OK == 0, ok_0);
FLM_STATIC_CHECK(fmi2Warning == 1, warning_1);
FLM_STATIC_CHECK(fmi2Discard == 2, discard_2);
FLM_STATIC_CHECK(fmi2Error == 3, error_3);
FLM_STATIC_CHECK(fmi2Fatal == 4, fatal_4);
FLM_STATIC_CHECK(fmi2Pending == 5, pending_5);

/* fmi2Type */
FLM_STATIC_CHECK(fmi2ModelExchange == 0, model_exchange_0);
FLM_STATIC_CHECK(fmi2CoSimulation == 1, co_simulation_1);

/* fmi2StatusKind */
FLM_STATIC_CHECK(fmi2DoStepStatus == 0, do_step_status_0);
FLM_STATIC_CHECK(fmi2PendingStatus == 1, pending_status_1);
FLM_STATIC_CHECK(fmi2LastSuccessfulTime == 2, last_successful_time_2);
FLM_STATIC_CHECK(fmi2Terminated == 3, terminated_3);

/* fmi2CallbackFunctions field order */
FLM_STATIC_CHECK(offsetof(fmi2CallbackFunctions, logger) == 0, logger_first);
FLM_STATIC_CHECK(offsetof(fmi2CallbackFunctions, logger) < offsetof(fmi2CallbackFunctions, allocateMemory),
                 allocate_after_logger);
FLM_STATIC_CHECK(offsetof(fmi2CallbackFunctions, allocateMemory) <
                     offsetof(fmi2CallbackFunctions, freeMemory),
                 free_after_allocate);
FLM_STATIC_CHECK(offsetof(fmi2CallbackFunctions, freeMemory) < offsetof(fmi2CallbackFunctions, stepFinished),
                 step_finished_after_free);
FLM_STATIC_CHECK(offsetof(fmi2CallbackFunctions, stepFinished) <
                     offsetof(fmi2CallbackFunctions, componentEnvironment),
                 environment_last);
FLM_STATIC_CHECK(sizeof(fmi2CallbackFunctions) == 5 * sizeof(void*), five_pointers);

/* The exported declarations have the standard's prototypes (a conflicting redeclaration would
 * not compile; declarations alone create no link-time reference). */
extern const char* fmi2GetTypesPlatform(void);
extern const char* fmi2GetVersion(void);
extern fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                     fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                                     fmi2Boolean visible, fmi2Boolean loggingOn);
extern void fmi2FreeInstance(fmi2Component c);
extern fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]);
extern fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                              const fmi2Real value[]);
extern fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                             fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint);
extern fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value);

static int failures = 0;

static void check(int ok, const char* what) {
    if (!ok) {
        fprintf(stderr, "abi_test: FAILED: %s\n", what);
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
    version_fn* platform;
    version_fn* version;

    check(strcmp(fmi2TypesPlatform, "default") == 0, "fmi2TypesPlatform is \"default\"");

    lib = dlopen(FLM_TEST_LAG_SO, RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        fprintf(stderr, "abi_test: cannot dlopen %s: %s\n", FLM_TEST_LAG_SO, dlerror());
        return 1;
    }
    platform = symbol(lib, "fmi2GetTypesPlatform");
    version = symbol(lib, "fmi2GetVersion");
    check(platform != NULL, "flm_test_lag.so exports fmi2GetTypesPlatform");
    check(version != NULL, "flm_test_lag.so exports fmi2GetVersion");
    if (platform != NULL)
        check(strcmp(platform(), "default") == 0, "fmi2GetTypesPlatform() == \"default\"");
    if (version != NULL)
        check(strcmp(version(), "2.0") == 0, "fmi2GetVersion() == \"2.0\"");
    dlclose(lib);

    if (failures != 0) {
        fprintf(stderr, "abi_test: %d check(s) failed\n", failures);
        return 1;
    }
    return 0;
}
