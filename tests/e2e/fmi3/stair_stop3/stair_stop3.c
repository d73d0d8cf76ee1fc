/* The FMI 3.0 twin of the fixture stair_stop, in plain C outside the flm-fmu framework: the Int32
 * output `counter` counts the whole seconds elapsed, the Float64 output `time_reached` is the end
 * of the last step, and the step that would pass t = stop_at (default 9) ends at stop_at with
 * fmi3OK and terminateSimulation = fmi3True (the FMI 3.0 way for a co-simulation FMU to end the
 * simulation) when the Boolean parameter `terminate` is true, and returns fmi3Discard without it
 * otherwise (a failed step). Every later fmi3DoStep is refused. The String parameter `label` is
 * echoed by the String output `label_out`. */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3/fmi3Functions.h"

enum {
    VR_COUNTER = 1,
    VR_TIME = 2,
    VR_STOP_AT = 3,
    VR_TERMINATE = 4,
    VR_LABEL = 5,
    VR_LABEL_OUT = 6,
    VR_T = 7
};

typedef struct {
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    double time, stop_at;
    fmi3Boolean terminate;
    int stopped;
    char label[64];
} stair_t;

static void say(stair_t* s, fmi3Status status, const char* category, const char* what) {
    if (s->log != NULL)
        s->log(s->env, status, category, what);
}

const char* fmi3GetVersion(void) {
    return fmi3Version;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean logging_on,
                                         fmi3Boolean event_mode_used, fmi3Boolean early_return_allowed,
                                         const fmi3ValueReference required[], size_t n_required,
                                         fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                         fmi3IntermediateUpdateCallback update) {
    stair_t* s;
    (void)name;
    (void)resources;
    (void)visible;
    (void)logging_on;
    (void)early_return_allowed;
    (void)required;
    (void)update;
    if (token == NULL || strcmp(token, "{3b3f0e92-41d5-4c8a-b6e0-57a1257a1209}") != 0 || event_mode_used ||
        n_required != 0)
        return NULL;
    s = (stair_t*)calloc(1, sizeof *s);
    if (s == NULL)
        return NULL;
    s->env = env;
    s->log = log;
    s->stop_at = 9;
    s->terminate = fmi3True;
    strcpy(s->label, "stairs");
    return s;
}

void fmi3FreeInstance(fmi3Instance c) {
    free(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolerance_defined, fmi3Float64 tolerance,
                                       fmi3Float64 start, fmi3Boolean stop_defined, fmi3Float64 stop) {
    stair_t* s = (stair_t*)c;
    (void)tolerance_defined;
    (void)tolerance;
    (void)stop_defined;
    (void)stop;
    s->time = start;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    (void)c;
    return fmi3OK;
}
fmi3Status fmi3Terminate(fmi3Instance c) {
    (void)c;
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean no_set_prior,
                      fmi3Boolean* event_handling_needed, fmi3Boolean* terminate_simulation,
                      fmi3Boolean* early_return, fmi3Float64* last_successful_time) {
    stair_t* s = (stair_t*)c;
    (void)no_set_prior;
    *event_handling_needed = fmi3False;
    *terminate_simulation = fmi3False;
    *early_return = fmi3False;
    *last_successful_time = s->time;
    if (s->stopped) {
        say(s, fmi3Error, "logStatusError", "fmi3DoStep after the simulation stopped");
        return fmi3Error;
    }
    if (t + h > s->stop_at + 1e-9 * (s->stop_at < 0 ? -s->stop_at : s->stop_at)) {
        s->time = t > s->stop_at ? t : s->stop_at;
        *last_successful_time = s->time;
        s->stopped = 1;
        if (s->terminate) {
            say(s, fmi3OK, "logEvents", "stop_at reached: terminating");
            *terminate_simulation = fmi3True;
            return fmi3OK;
        }
        say(s, fmi3Discard, "logStatusDiscard", "stop_at reached");
        return fmi3Discard;
    }
    s->time = t + h;
    *last_successful_time = s->time;
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[],
                          size_t nv) {
    const stair_t* s = (const stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] == VR_TIME || vr[i] == VR_T)
            v[i] = s->time;
        else if (vr[i] == VR_STOP_AT)
            v[i] = s->stop_at;
        else
            return fmi3Error;
    }
    return fmi3OK;
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[],
                          size_t nv) {
    stair_t* s = (stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_STOP_AT)
            return fmi3Error;
        s->stop_at = v[i];
    }
    return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int32 v[], size_t nv) {
    const stair_t* s = (const stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_COUNTER)
            return fmi3Error;
        v[i] = (fmi3Int32)(s->time + 1e-9); /* times are not negative here */
    }
    return fmi3OK;
}
fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int32 v[],
                        size_t nv) {
    (void)c;
    (void)vr;
    (void)v;
    return n == 0 && nv == 0 ? fmi3OK : fmi3Error;
}
fmi3Status fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Boolean v[],
                          size_t nv) {
    const stair_t* s = (const stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_TERMINATE)
            return fmi3Error;
        v[i] = s->terminate;
    }
    return fmi3OK;
}
fmi3Status fmi3SetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Boolean v[],
                          size_t nv) {
    stair_t* s = (stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_TERMINATE)
            return fmi3Error;
        s->terminate = v[i];
    }
    return fmi3OK;
}
fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3String v[], size_t nv) {
    const stair_t* s = (const stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_LABEL && vr[i] != VR_LABEL_OUT)
            return fmi3Error;
        v[i] = s->label;
    }
    return fmi3OK;
}
fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3String v[],
                         size_t nv) {
    stair_t* s = (stair_t*)c;
    size_t i;
    if (nv != n)
        return fmi3Error;
    for (i = 0; i < n; ++i) {
        if (vr[i] != VR_LABEL || v[i] == NULL || strlen(v[i]) >= sizeof s->label)
            return fmi3Error;
        strcpy(s->label, v[i]);
    }
    return fmi3OK;
}
