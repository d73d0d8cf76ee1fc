#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "entries.hpp"
#include "fmu_under_test.hpp"

namespace flm::fuzz {

namespace {

// Every fmi2 function must return one of the five statuses a co-simulation FMU may give here.
fmi2Status checked(fmi2Status s, const char* fn) {
    if (s != fmi2OK && s != fmi2Warning && s != fmi2Discard && s != fmi2Error && s != fmi2Fatal) {
        std::fprintf(stderr, "flm fuzz: %s returned the invalid status %d\n", fn, static_cast<int>(s));
        std::abort();
    }
    return s;
}

} // namespace

void fmu_state(bytes data) {
    // A fresh instance per input: no input can depend on what an earlier one left behind.
    fmi2Component c = instantiate_initialised();
    fmi2FMUstate state = nullptr;
    const auto* raw = reinterpret_cast<const fmi2Byte*>(data.data());
    if (checked(fmi2DeSerializeFMUstate(c, raw, data.size(), &state), "fmi2DeSerializeFMUstate") == fmi2OK) {
        if (checked(fmi2SetFMUstate(c, state), "fmi2SetFMUstate") == fmi2OK) {
            fmi2Real t = 0.0;
            if (checked(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t), "fmi2GetRealStatus") == fmi2OK &&
                std::isfinite(t)) {
                checked(fmi2DoStep(c, t, 1e-3, fmi2True), "fmi2DoStep");
                const auto& vrs = facts().reals;
                std::vector<fmi2Real> values(vrs.size());
                checked(fmi2GetReal(c, vrs.data(), vrs.size(), values.data()), "fmi2GetReal");
            }
            // Serialise the restored state again: the size and the bytes must be consistent.
            fmi2FMUstate again = nullptr;
            if (checked(fmi2GetFMUstate(c, &again), "fmi2GetFMUstate") == fmi2OK) {
                std::size_t size = 0;
                if (checked(fmi2SerializedFMUstateSize(c, again, &size), "fmi2SerializedFMUstateSize") ==
                    fmi2OK) {
                    std::vector<fmi2Byte> buf(size);
                    checked(fmi2SerializeFMUstate(c, again, buf.data(), buf.size()), "fmi2SerializeFMUstate");
                }
                checked(fmi2FreeFMUstate(c, &again), "fmi2FreeFMUstate");
            }
        }
        checked(fmi2FreeFMUstate(c, &state), "fmi2FreeFMUstate");
    }
    checked(fmi2Terminate(c), "fmi2Terminate");
    fmi2FreeInstance(c);
}

} // namespace flm::fuzz
