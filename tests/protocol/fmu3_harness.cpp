#include "fmu3_harness.hpp"

#include <dlfcn.h>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include <libxml/parser.h>

#include "harness_detail.hpp"

namespace flm::protocol {
namespace {

using detail::attr;
using detail::has_attr;
using detail::is;

description read_description3(const std::string& path) {
    xmlDoc* doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET);
    if (doc == nullptr)
        throw std::runtime_error("cannot parse " + path);
    description md;
    xmlNode* root = xmlDocGetRootElement(doc);
    md.guid = attr(root, "instantiationToken");
    for (xmlNode* n = root->children; n; n = n->next) {
        if (detail::read_common_element(n, md) || !is(n, "ModelVariables"))
            continue;
        for (xmlNode* v = n->children; v; v = v->next) {
            if (v->type != XML_ELEMENT_NODE)
                continue;
            scalar s;
            s.type = reinterpret_cast<const char*>(v->name);
            s.name = attr(v, "name");
            s.vr = static_cast<fmi3ValueReference>(std::stoul(attr(v, "valueReference")));
            s.causality = has_attr(v, "causality") ? attr(v, "causality") : "local";
            // FMI 3.0's default variability: continuous for floats, discrete for the rest.
            s.variability = has_attr(v, "variability")                     ? attr(v, "variability")
                            : (s.type == "Float64" || s.type == "Float32") ? "continuous"
                                                                           : "discrete";
            s.initial = attr(v, "initial");
            if (has_attr(v, "start"))
                s.start = attr(v, "start");
            detail::read_bounds(v, s);
            for (xmlNode* c = v->children; c; c = c->next) {
                if (is(c, "Start"))
                    s.start = attr(c, "value");
            }
            md.variables.push_back(s);
        }
    }
    xmlFreeDoc(doc);
    return md;
}

} // namespace

loaded_fmu3::loaded_fmu3(const fmu_under_test& f) : dir_(make_temp_dir()) {
    extract(f.fmu_path, dir_);
    md_ = read_description3(dir_ + "/modelDescription.xml");
    handle_ = open_binary(binary_path());
    void* h = handle_;
    auto sym = [h](const char* name, auto*& out) {
        void* p = dlsym(h, name);
        if (p == nullptr)
            throw std::runtime_error(std::string("missing symbol ") + name);
        out = reinterpret_cast<std::remove_reference_t<decltype(out)>>(p);
    };
#define FLM_LOAD3(name) sym("fmi3" #name, api_.name);
    FLM_LOAD3(GetVersion)
    FLM_LOAD3(SetDebugLogging)
    FLM_LOAD3(InstantiateModelExchange)
    FLM_LOAD3(InstantiateCoSimulation)
    FLM_LOAD3(InstantiateScheduledExecution)
    FLM_LOAD3(FreeInstance)
    FLM_LOAD3(EnterInitializationMode)
    FLM_LOAD3(ExitInitializationMode)
    FLM_LOAD3(EnterEventMode)
    FLM_LOAD3(Terminate)
    FLM_LOAD3(Reset)
    FLM_LOAD3(GetFloat32)
    FLM_LOAD3(GetFloat64)
    FLM_LOAD3(GetInt8)
    FLM_LOAD3(GetUInt8)
    FLM_LOAD3(GetInt16)
    FLM_LOAD3(GetUInt16)
    FLM_LOAD3(GetInt32)
    FLM_LOAD3(GetUInt32)
    FLM_LOAD3(GetInt64)
    FLM_LOAD3(GetUInt64)
    FLM_LOAD3(GetBoolean)
    FLM_LOAD3(GetString)
    FLM_LOAD3(GetBinary)
    FLM_LOAD3(GetClock)
    FLM_LOAD3(SetFloat32)
    FLM_LOAD3(SetFloat64)
    FLM_LOAD3(SetInt8)
    FLM_LOAD3(SetUInt8)
    FLM_LOAD3(SetInt16)
    FLM_LOAD3(SetUInt16)
    FLM_LOAD3(SetInt32)
    FLM_LOAD3(SetUInt32)
    FLM_LOAD3(SetInt64)
    FLM_LOAD3(SetUInt64)
    FLM_LOAD3(SetBoolean)
    FLM_LOAD3(SetString)
    FLM_LOAD3(SetBinary)
    FLM_LOAD3(SetClock)
    FLM_LOAD3(GetNumberOfVariableDependencies)
    FLM_LOAD3(GetVariableDependencies)
    FLM_LOAD3(GetFMUState)
    FLM_LOAD3(SetFMUState)
    FLM_LOAD3(FreeFMUState)
    FLM_LOAD3(SerializedFMUStateSize)
    FLM_LOAD3(SerializeFMUState)
    FLM_LOAD3(DeserializeFMUState)
    FLM_LOAD3(GetDirectionalDerivative)
    FLM_LOAD3(GetAdjointDerivative)
    FLM_LOAD3(EnterConfigurationMode)
    FLM_LOAD3(ExitConfigurationMode)
    FLM_LOAD3(GetIntervalDecimal)
    FLM_LOAD3(GetIntervalFraction)
    FLM_LOAD3(GetShiftDecimal)
    FLM_LOAD3(GetShiftFraction)
    FLM_LOAD3(SetIntervalDecimal)
    FLM_LOAD3(SetIntervalFraction)
    FLM_LOAD3(SetShiftDecimal)
    FLM_LOAD3(SetShiftFraction)
    FLM_LOAD3(EvaluateDiscreteStates)
    FLM_LOAD3(UpdateDiscreteStates)
    FLM_LOAD3(EnterStepMode)
    FLM_LOAD3(GetOutputDerivatives)
    FLM_LOAD3(DoStep)
#undef FLM_LOAD3
}

loaded_fmu3::~loaded_fmu3() {
    if (handle_)
        dlclose(handle_);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
}

loaded_fmu3& load3(const fmu_under_test& f) {
    // Tests load from several threads at once (instances side by side and in threads).
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<loaded_fmu3>> cache;
    const std::lock_guard lock(mutex);
    auto& slot = cache[f.id];
    if (!slot)
        slot = std::make_unique<loaded_fmu3>(f);
    return *slot;
}

void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    auto* sink = static_cast<log_sink*>(env);
    if (sink == nullptr)
        return;
    std::lock_guard<std::mutex> lock(sink->mutex);
    sink->records.push_back(
        {static_cast<fmi2Status>(status), category ? category : "", message ? message : ""});
}

} // namespace flm::protocol
