/* The yardstick of `flm-cosim bench`: the plainest C importer of the dahlquist fixture FMU's binary.
 * dlopen, fmi2Instantiate, fmi2SetupExperiment, initialisation, then per step fmi2DoStep and
 * fmi2GetReal, every row printed with printf("%.16g"); no checks beyond the statuses, no files other
 * than stdout. `flm-cosim simulate` of the same FMU, with every step recorded, is compared with it.
 *
 * usage: flm-dahlquist-loop BINARY.so STEPS STEP_SIZE > rows.csv */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fmi2/fmi2FunctionTypes.h>

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    (void)name;
    (void)status;
    (void)category;
    (void)message;
}

/* dlsym's result as a function pointer: copied, the way POSIX allows (ISO C has no cast for it). */
#define LOAD(type, name)                                                                                     \
    type* name = NULL;                                                                                       \
    {                                                                                                        \
        void* symbol = dlsym(lib, #name);                                                                    \
        if (symbol == NULL) {                                                                                \
            fprintf(stderr, "missing %s\n", #name);                                                          \
            return 2;                                                                                        \
        }                                                                                                    \
        memcpy(&name, &symbol, sizeof symbol);                                                               \
    }

int main(int argc, char** argv) {
    void* lib;
    long long steps, k;
    double h, x = 0.0;
    fmi2Component c;
    const fmi2ValueReference vr_x = 0;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    if (argc != 4) {
        fprintf(stderr, "usage: %s BINARY.so STEPS STEP_SIZE\n", argv[0]);
        return 2;
    }
    steps = atoll(argv[2]);
    h = atof(argv[3]);
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    {
        LOAD(fmi2InstantiateTYPE, fmi2Instantiate)
        LOAD(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
        LOAD(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
        LOAD(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode)
        LOAD(fmi2DoStepTYPE, fmi2DoStep)
        LOAD(fmi2GetRealTYPE, fmi2GetReal)
        LOAD(fmi2TerminateTYPE, fmi2Terminate)
        LOAD(fmi2FreeInstanceTYPE, fmi2FreeInstance)
        c = fmi2Instantiate("dahlquist", fmi2CoSimulation, "{2d6a1b58-0c3e-4f7a-9d21-da41c0157e01}", "", &cb,
                            fmi2False, fmi2False);
        if (c == NULL || fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, (double)steps * h) != fmi2OK ||
            fmi2EnterInitializationMode(c) != fmi2OK || fmi2ExitInitializationMode(c) != fmi2OK ||
            fmi2GetReal(c, &vr_x, 1, &x) != fmi2OK)
            return 3;
        printf("time,x\n%.16g,%.16g\n", 0.0, x);
        for (k = 0; k < steps; ++k) {
            if (fmi2DoStep(c, (double)k * h, h, fmi2True) != fmi2OK || fmi2GetReal(c, &vr_x, 1, &x) != fmi2OK)
                return 3;
            printf("%.16g,%.16g\n", (double)(k + 1) * h, x);
        }
        fmi2Terminate(c);
        fmi2FreeInstance(c);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
