#include "fmu_under_test.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/model.hpp"

namespace flm::fuzz {

namespace {

void logger(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String message, ...) {
    if (message == nullptr)
        return;
    char buf[512];
    va_list args;
    va_start(args, message);
    std::vsnprintf(buf, sizeof buf, message, args);
    va_end(args);
}

fmu_facts compute() {
    fmu_facts f;
    const auto info = fmu::describe_model();
    fmu::model_context ctx;
    const auto m = fmu::create_model(ctx);
    f.guid = fmu::interface_guid(info, m->variables());
    for (const auto& v : m->variables().entries())
        if (v.ref.index() == 0)
            f.reals.push_back(v.spec.value_reference);
    return f;
}

} // namespace

const fmu_facts& facts() {
    static const fmu_facts f = compute();
    return f;
}

fmi2CallbackFunctions callbacks() {
    return fmi2CallbackFunctions{&logger, nullptr, nullptr, nullptr, nullptr};
}

fmi2Component instantiate_initialised() {
    static const fmi2CallbackFunctions cb = callbacks();
    fmi2Component c =
        fmi2Instantiate("fuzz", fmi2CoSimulation, facts().guid.c_str(), "", &cb, fmi2False, fmi2False);
    if (c == nullptr || fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        fmi2EnterInitializationMode(c) != fmi2OK || fmi2ExitInitializationMode(c) != fmi2OK) {
        std::fprintf(stderr, "flm fuzz: the FMU under test does not initialise\n");
        std::abort();
    }
    return c;
}

} // namespace flm::fuzz
