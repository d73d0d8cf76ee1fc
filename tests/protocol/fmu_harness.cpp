#include "fmu_harness.hpp"

// The portable part of the harness: the FMU list, the log sink, the function table and the
// flat description. The loaders: fmu_loader_posix.cpp (unzip, libxml2, dlopen) and
// fmu_loader_win32.cpp (an unpacked folder, LoadLibrary).

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <type_traits>

// A tree that builds no FMI 3.0 twins (tests/dist) gives no list of them; built_fmus3() then
// needs FLM_PROTOCOL_FMU3_LIST at run time.
#ifndef FLM_PROTOCOL_FMU3_LIST
#define FLM_PROTOCOL_FMU3_LIST ""
#endif

namespace flm::protocol {

namespace {

std::vector<fmu_under_test> read_fmu_list(const char* variable, const char* built) {
    std::vector<fmu_under_test> out;
    const char* list = std::getenv(variable);
    const std::string path = list != nullptr && *list != '\0' ? list : built;
    std::ifstream f(path);
    if (!f)
        throw std::runtime_error("cannot read the FMU list " + path);
    std::string line;
    while (std::getline(f, line)) {
        if (line.empty())
            continue;
        std::istringstream ls(line);
        fmu_under_test t;
        ls >> t.id >> t.fmu_path;
        std::string hint;
        while (ls >> hint) {
            const auto eq = hint.find('=');
            if (eq != std::string::npos)
                t.hints[hint.substr(0, eq)] = hint.substr(eq + 1);
        }
        out.push_back(t);
    }
    return out;
}

} // namespace

std::vector<fmu_under_test> built_fmus() {
    return read_fmu_list("FLM_PROTOCOL_FMU_LIST", FLM_PROTOCOL_FMU_LIST);
}

std::vector<fmu_under_test> built_fmus3() {
    return read_fmu_list("FLM_PROTOCOL_FMU3_LIST", FLM_PROTOCOL_FMU3_LIST);
}

const scalar* description::find(const std::string& name) const {
    for (const auto& v : variables) {
        if (v.name == name)
            return &v;
    }
    return nullptr;
}

bool description::capability(const std::string& flag) const {
    const auto it = cosim.find(flag);
    return it != cosim.end() && it->second == "true";
}

loaded_fmu& load(const fmu_under_test& f) {
    // Tests load from several threads at once (instances side by side and in threads).
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<loaded_fmu>> cache;
    const std::lock_guard lock(mutex);
    auto& slot = cache[f.id];
    if (!slot)
        slot = std::make_unique<loaded_fmu>(f);
    return *slot;
}

bool log_sink::contains(const std::string& needle) const {
    for (const auto& r : records) {
        if (r.message.find(needle) != std::string::npos)
            return true;
    }
    return false;
}

bool log_sink::has_error_mentioning(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& r : records) {
        if (r.status == fmi2Error && r.message.find(needle) != std::string::npos)
            return true;
    }
    return false;
}

void log_sink::clear() {
    std::lock_guard<std::mutex> lock(mutex);
    records.clear();
}

void logger(fmi2ComponentEnvironment env, fmi2String, fmi2Status status, fmi2String category,
            fmi2String message, ...) {
    char buf[4096];
    va_list args;
    va_start(args, message);
    std::vsnprintf(buf, sizeof buf, message, args);
    va_end(args);
    auto* sink = static_cast<log_sink*>(env);
    if (sink == nullptr)
        return;
    std::lock_guard<std::mutex> lock(sink->mutex);
    sink->records.push_back({status, category ? category : "", buf});
}

fmi2CallbackFunctions callbacks(log_sink* sink) {
    return fmi2CallbackFunctions{logger, nullptr, nullptr, nullptr, sink};
}

double parse_double(const std::string& s) {
    return std::strtod(s.c_str(), nullptr);
}

} // namespace flm::protocol

namespace flm::protocol {

void bind_api(api& fmi, const std::function<void*(const char*)>& lookup) {
    auto sym = [&lookup](const char* name, auto*& out) {
        void* p = lookup(name);
        if (p == nullptr)
            throw std::runtime_error(std::string("missing symbol ") + name);
        out = reinterpret_cast<std::remove_reference_t<decltype(out)>>(p);
    };
    sym("fmi2GetTypesPlatform", fmi.GetTypesPlatform);
    sym("fmi2GetVersion", fmi.GetVersion);
    sym("fmi2SetDebugLogging", fmi.SetDebugLogging);
    sym("fmi2Instantiate", fmi.Instantiate);
    sym("fmi2FreeInstance", fmi.FreeInstance);
    sym("fmi2SetupExperiment", fmi.SetupExperiment);
    sym("fmi2EnterInitializationMode", fmi.EnterInitializationMode);
    sym("fmi2ExitInitializationMode", fmi.ExitInitializationMode);
    sym("fmi2Terminate", fmi.Terminate);
    sym("fmi2Reset", fmi.Reset);
    sym("fmi2GetReal", fmi.GetReal);
    sym("fmi2GetInteger", fmi.GetInteger);
    sym("fmi2GetBoolean", fmi.GetBoolean);
    sym("fmi2GetString", fmi.GetString);
    sym("fmi2SetReal", fmi.SetReal);
    sym("fmi2SetInteger", fmi.SetInteger);
    sym("fmi2SetBoolean", fmi.SetBoolean);
    sym("fmi2SetString", fmi.SetString);
    sym("fmi2GetFMUstate", fmi.GetFMUstate);
    sym("fmi2SetFMUstate", fmi.SetFMUstate);
    sym("fmi2FreeFMUstate", fmi.FreeFMUstate);
    sym("fmi2SerializedFMUstateSize", fmi.SerializedFMUstateSize);
    sym("fmi2SerializeFMUstate", fmi.SerializeFMUstate);
    sym("fmi2DeSerializeFMUstate", fmi.DeSerializeFMUstate);
    sym("fmi2GetDirectionalDerivative", fmi.GetDirectionalDerivative);
    sym("fmi2SetRealInputDerivatives", fmi.SetRealInputDerivatives);
    sym("fmi2GetRealOutputDerivatives", fmi.GetRealOutputDerivatives);
    sym("fmi2DoStep", fmi.DoStep);
    sym("fmi2CancelStep", fmi.CancelStep);
    sym("fmi2GetStatus", fmi.GetStatus);
    sym("fmi2GetRealStatus", fmi.GetRealStatus);
    sym("fmi2GetIntegerStatus", fmi.GetIntegerStatus);
    sym("fmi2GetBooleanStatus", fmi.GetBooleanStatus);
    sym("fmi2GetStringStatus", fmi.GetStringStatus);
}

// One record per line, fields separated by one space; a start value, the only field that may hold
// spaces, comes last. Numbers in %.17g, which reads back to the same double.
void write_flat_description(const description& md, std::ostream& out) {
    char num[40];
    out << "guid " << md.guid << "\nmodel_identifier " << md.model_identifier << "\n";
    std::snprintf(num, sizeof num, "%.17g", md.default_step);
    out << "default_step " << num << "\n";
    std::snprintf(num, sizeof num, "%.17g", md.default_stop);
    out << "default_stop " << num << "\n";
    for (const auto& [name, value] : md.cosim)
        out << "cosim " << name << " " << value << "\n";
    for (const auto& v : md.variables) {
        out << "var " << v.vr << " " << v.type << " " << v.causality << " " << v.variability << " "
            << (v.initial.empty() ? "-" : v.initial) << " " << v.name;
        if (v.start)
            out << " " << *v.start;
        out << "\n";
        if (v.min)
            out << "min " << v.vr << " " << *v.min << "\n";
        if (v.max)
            out << "max " << v.vr << " " << *v.max << "\n";
    }
}

description read_flat_description(std::istream& in) {
    description md;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "guid") {
            ls >> md.guid;
        } else if (key == "model_identifier") {
            ls >> md.model_identifier;
        } else if (key == "default_step") {
            ls >> key;
            md.default_step = parse_double(key);
        } else if (key == "default_stop") {
            ls >> key;
            md.default_stop = parse_double(key);
        } else if (key == "cosim") {
            std::string name, value;
            ls >> name >> value;
            md.cosim[name] = value;
        } else if (key == "var") {
            scalar s;
            ls >> s.vr >> s.type >> s.causality >> s.variability >> s.initial >> s.name;
            if (s.initial == "-")
                s.initial.clear();
            if (ls.get() == ' ') {
                std::string start;
                std::getline(ls, start);
                s.start = start;
            }
            md.variables.push_back(s);
        } else if (key == "min" || key == "max") { // a bound of the variable just read
            fmi2ValueReference vr = 0;
            std::string value;
            ls >> vr >> value;
            if (md.variables.empty() || md.variables.back().vr != vr)
                throw std::runtime_error("flat description: bound of no variable '" + line + "'");
            (key == "min" ? md.variables.back().min : md.variables.back().max) = value;
        } else if (!key.empty()) {
            throw std::runtime_error("flat description: unknown line '" + line + "'");
        }
        if (ls.fail() && !ls.eof())
            throw std::runtime_error("flat description: bad line '" + line + "'");
    }
    return md;
}

} // namespace flm::protocol
