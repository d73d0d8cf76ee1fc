#include "fmu_harness.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <zip.h>

#include "harness_detail.hpp"

namespace flm::protocol {
namespace fs = std::filesystem;

namespace {

std::vector<fmu_under_test> read_fmu_list(const char* path) {
    std::vector<fmu_under_test> out;
    std::ifstream f(path);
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
    return read_fmu_list(FLM_PROTOCOL_FMU_LIST);
}

std::vector<fmu_under_test> built_fmus3() {
    return read_fmu_list(FLM_PROTOCOL_FMU3_LIST);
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

namespace {

using detail::attr;
using detail::has_attr;
using detail::is;

description read_description(const std::string& path) {
    xmlDoc* doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET);
    if (doc == nullptr)
        throw std::runtime_error("cannot parse " + path);
    description md;
    xmlNode* root = xmlDocGetRootElement(doc);
    md.guid = attr(root, "guid");
    for (xmlNode* n = root->children; n; n = n->next) {
        if (detail::read_common_element(n, md))
            continue;
        if (is(n, "ModelVariables")) {
            for (xmlNode* v = n->children; v; v = v->next) {
                if (!is(v, "ScalarVariable"))
                    continue;
                scalar s;
                s.name = attr(v, "name");
                s.vr = static_cast<fmi2ValueReference>(std::stoul(attr(v, "valueReference")));
                s.causality = has_attr(v, "causality") ? attr(v, "causality") : "local";
                s.variability = has_attr(v, "variability") ? attr(v, "variability") : "continuous";
                s.initial = attr(v, "initial");
                for (xmlNode* t = v->children; t; t = t->next) {
                    if (t->type != XML_ELEMENT_NODE)
                        continue;
                    s.type = reinterpret_cast<const char*>(t->name);
                    if (has_attr(t, "start"))
                        s.start = attr(t, "start");
                    if (has_attr(t, "min"))
                        s.min = attr(t, "min");
                    if (has_attr(t, "max"))
                        s.max = attr(t, "max");
                }
                md.variables.push_back(s);
            }
        }
    }
    xmlFreeDoc(doc);
    return md;
}

} // namespace

void extract_fmu(const std::string& fmu, const std::string& dir) {
    int err = 0;
    zip_t* z = zip_open(fmu.c_str(), ZIP_RDONLY, &err);
    if (z == nullptr)
        throw std::runtime_error("cannot open " + fmu + " as a zip archive");
    const zip_int64_t n = zip_get_num_entries(z, 0);
    for (zip_int64_t i = 0; i < n; ++i) {
        const char* name = zip_get_name(z, static_cast<zip_uint64_t>(i), 0);
        const std::string entry = name ? name : "";
        if (entry.empty() || entry.front() == '/' || entry.find("..") != std::string::npos) {
            zip_close(z);
            throw std::runtime_error(fmu + ": unsafe entry name '" + entry + "'");
        }
        const fs::path out = fs::path(dir) / entry;
        if (entry.back() == '/') {
            fs::create_directories(out);
            continue;
        }
        fs::create_directories(out.parent_path());
        zip_file_t* zf = zip_fopen_index(z, static_cast<zip_uint64_t>(i), 0);
        if (zf == nullptr) {
            zip_close(z);
            throw std::runtime_error(fmu + ": cannot read entry " + entry);
        }
        std::ofstream o(out, std::ios::binary);
        char buf[65536];
        zip_int64_t got = 0;
        while ((got = zip_fread(zf, buf, sizeof buf)) > 0)
            o.write(buf, got);
        zip_fclose(zf);
    }
    zip_close(z);
}

std::string make_temp_dir() {
    char tmpl[] = "/tmp/flm-protocol-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    return tmpl;
}

void* open_binary(const std::string& so) {
    int flags = RTLD_NOW | RTLD_LOCAL;
#ifdef FLM_PROTOCOL_NODELETE
    flags |= RTLD_NODELETE; // leak reports keep their symbols after dlclose
#endif
    void* handle = dlopen(so.c_str(), flags);
    if (handle == nullptr)
        throw std::runtime_error(std::string("dlopen failed: ") + dlerror());
    return handle;
}

loaded_fmu::loaded_fmu(const fmu_under_test& f) : dir_(make_temp_dir()) {
    extract_fmu(f.fmu_path, dir_);
    md_ = read_description(dir_ + "/modelDescription.xml");
    handle_ = open_binary(dir_ + "/binaries/linux64/" + md_.model_identifier + ".so");
    void* h = handle_;
    detail::load_symbol(h, "fmi2GetTypesPlatform", api_.GetTypesPlatform);
    detail::load_symbol(h, "fmi2GetVersion", api_.GetVersion);
    detail::load_symbol(h, "fmi2SetDebugLogging", api_.SetDebugLogging);
    detail::load_symbol(h, "fmi2Instantiate", api_.Instantiate);
    detail::load_symbol(h, "fmi2FreeInstance", api_.FreeInstance);
    detail::load_symbol(h, "fmi2SetupExperiment", api_.SetupExperiment);
    detail::load_symbol(h, "fmi2EnterInitializationMode", api_.EnterInitializationMode);
    detail::load_symbol(h, "fmi2ExitInitializationMode", api_.ExitInitializationMode);
    detail::load_symbol(h, "fmi2Terminate", api_.Terminate);
    detail::load_symbol(h, "fmi2Reset", api_.Reset);
    detail::load_symbol(h, "fmi2GetReal", api_.GetReal);
    detail::load_symbol(h, "fmi2GetInteger", api_.GetInteger);
    detail::load_symbol(h, "fmi2GetBoolean", api_.GetBoolean);
    detail::load_symbol(h, "fmi2GetString", api_.GetString);
    detail::load_symbol(h, "fmi2SetReal", api_.SetReal);
    detail::load_symbol(h, "fmi2SetInteger", api_.SetInteger);
    detail::load_symbol(h, "fmi2SetBoolean", api_.SetBoolean);
    detail::load_symbol(h, "fmi2SetString", api_.SetString);
    detail::load_symbol(h, "fmi2GetFMUstate", api_.GetFMUstate);
    detail::load_symbol(h, "fmi2SetFMUstate", api_.SetFMUstate);
    detail::load_symbol(h, "fmi2FreeFMUstate", api_.FreeFMUstate);
    detail::load_symbol(h, "fmi2SerializedFMUstateSize", api_.SerializedFMUstateSize);
    detail::load_symbol(h, "fmi2SerializeFMUstate", api_.SerializeFMUstate);
    detail::load_symbol(h, "fmi2DeSerializeFMUstate", api_.DeSerializeFMUstate);
    detail::load_symbol(h, "fmi2GetDirectionalDerivative", api_.GetDirectionalDerivative);
    detail::load_symbol(h, "fmi2SetRealInputDerivatives", api_.SetRealInputDerivatives);
    detail::load_symbol(h, "fmi2GetRealOutputDerivatives", api_.GetRealOutputDerivatives);
    detail::load_symbol(h, "fmi2DoStep", api_.DoStep);
    detail::load_symbol(h, "fmi2CancelStep", api_.CancelStep);
    detail::load_symbol(h, "fmi2GetStatus", api_.GetStatus);
    detail::load_symbol(h, "fmi2GetRealStatus", api_.GetRealStatus);
    detail::load_symbol(h, "fmi2GetIntegerStatus", api_.GetIntegerStatus);
    detail::load_symbol(h, "fmi2GetBooleanStatus", api_.GetBooleanStatus);
    detail::load_symbol(h, "fmi2GetStringStatus", api_.GetStringStatus);
}

loaded_fmu::~loaded_fmu() {
    if (handle_)
        dlclose(handle_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
}

loaded_fmu& load(const fmu_under_test& f) {
    static std::map<std::string, std::unique_ptr<loaded_fmu>> cache;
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
