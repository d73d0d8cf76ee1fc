/* flm_fmu_driver SO GUID STEP STEPS INPUT_VRS OUTPUT_VRS
 * A small C99 importer for the old-glibc check: it is built inside the old-glibc root (Debian
 * bullseye) and on the host, loads one FMU binary, instantiates, initialises and steps it STEPS
 * times with a fixed input schedule, and prints every listed output after every step (%.17g), so
 * that the two systems' results can be compared as text. VR lists are comma-separated, "-" for none.
 * Exit status 0 only if every call returned fmi2OK. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fmi2/fmi2Functions.h>

#define MAX_VRS 64

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env;
    (void)category;
    if (status < fmi2Warning)
        return;
    va_start(args, message);
    fprintf(stderr, "%s: ", instance);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static size_t parse_vrs(const char* text, fmi2ValueReference* out) {
    size_t n = 0;
    const char* p = text;
    if (strcmp(text, "-") == 0)
        return 0;
    while (*p != '\0' && n < MAX_VRS) {
        char* end = NULL;
        out[n++] = (fmi2ValueReference)strtoul(p, &end, 10);
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p != '\0')
            break;
    }
    return n;
}

/* dlsym's object pointer into a function pointer without the cast ISO C does not define. */
static void* symbol(void* lib, const char* name) {
    void* p = dlsym(lib, name);
    if (p == NULL) {
        fprintf(stderr, "flm_fmu_driver: missing %s\n", name);
        exit(1);
    }
    return p;
}
#define BIND(lib, type, var, name)                                                                           \
    type* var;                                                                                               \
    do {                                                                                                     \
        void* p_ = symbol(lib, name);                                                                        \
        memcpy(&var, &p_, sizeof var);                                                                       \
    } while (0)

int main(int argc, char** argv) {
    fmi2ValueReference in[MAX_VRS], out[MAX_VRS];
    fmi2Real values[MAX_VRS];
    size_t n_in, n_out, j;
    long k, steps;
    double h;
    int failed = 0;
    void* lib;
    fmi2Component c;
    fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    if (argc != 7) {
        fprintf(stderr, "usage: flm_fmu_driver SO GUID STEP STEPS INPUT_VRS OUTPUT_VRS\n");
        return 2;
    }
    h = strtod(argv[3], NULL);
    steps = strtol(argv[4], NULL, 10);
    n_in = parse_vrs(argv[5], in);
    n_out = parse_vrs(argv[6], out);
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        fprintf(stderr, "flm_fmu_driver: %s\n", dlerror());
        return 1;
    }
    {
        BIND(lib, fmi2InstantiateTYPE, instantiate, "fmi2Instantiate");
        BIND(lib, fmi2SetupExperimentTYPE, setup, "fmi2SetupExperiment");
        BIND(lib, fmi2EnterInitializationModeTYPE, enter, "fmi2EnterInitializationMode");
        BIND(lib, fmi2ExitInitializationModeTYPE, leave, "fmi2ExitInitializationMode");
        BIND(lib, fmi2SetRealTYPE, set_real, "fmi2SetReal");
        BIND(lib, fmi2GetRealTYPE, get_real, "fmi2GetReal");
        BIND(lib, fmi2DoStepTYPE, do_step, "fmi2DoStep");
        BIND(lib, fmi2TerminateTYPE, terminate, "fmi2Terminate");
        BIND(lib, fmi2FreeInstanceTYPE, free_instance, "fmi2FreeInstance");

        c = instantiate("driver", fmi2CoSimulation, argv[2], NULL, &cb, fmi2False, fmi2False);
        if (c == NULL) {
            fprintf(stderr, "flm_fmu_driver: fmi2Instantiate failed\n");
            return 1;
        }
        failed |= setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK;
        failed |= enter(c) != fmi2OK;
        failed |= leave(c) != fmi2OK;
        for (k = 0; k < steps && !failed; ++k) {
            /* A sawtooth per input, without libm (whose last bits may differ between C libraries). */
            for (j = 0; j < n_in; ++j)
                values[j] = 0.2 * ((double)((k + 37 * (long)j) % 200) / 100.0 - 1.0);
            failed |= n_in > 0 && set_real(c, in, n_in, values) != fmi2OK;
            failed |= do_step(c, (double)k * h, h, fmi2True) != fmi2OK;
            failed |= n_out > 0 && get_real(c, out, n_out, values) != fmi2OK;
            printf("%ld", k + 1);
            for (j = 0; j < n_out; ++j)
                printf(" %.17g", values[j]);
            printf("\n");
        }
        failed |= terminate(c) != fmi2OK;
        free_instance(c);
    }
    dlclose(lib);
    if (failed)
        fprintf(stderr, "flm_fmu_driver: %s: a call failed\n", argv[1]);
    return failed ? 1 : 0;
}
