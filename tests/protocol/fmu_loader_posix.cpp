// The host's loader of the protocol suites: unzip (libzip), modelDescription.xml (libxml2), dlopen.

#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <zip.h>

#include "fmu_harness.hpp"

namespace flm::protocol {
namespace fs = std::filesystem;

namespace {

std::string attr(xmlNode* n, const char* name) {
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (v == nullptr)
        return {};
    std::string s(reinterpret_cast<char*>(v));
    xmlFree(v);
    return s;
}

bool has_attr(xmlNode* n, const char* name) {
    return xmlHasProp(n, reinterpret_cast<const xmlChar*>(name)) != nullptr;
}

bool is(xmlNode* n, const char* name) {
    return n->type == XML_ELEMENT_NODE && std::strcmp(reinterpret_cast<const char*>(n->name), name) == 0;
}

} // namespace

description read_description(const std::string& path) {
    xmlDoc* doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET);
    if (doc == nullptr)
        throw std::runtime_error("cannot parse " + path);
    description md;
    xmlNode* root = xmlDocGetRootElement(doc);
    md.guid = attr(root, "guid");
    for (xmlNode* n = root->children; n; n = n->next) {
        if (is(n, "CoSimulation")) {
            for (xmlAttr* a = n->properties; a; a = a->next) {
                md.cosim[reinterpret_cast<const char*>(a->name)] =
                    attr(n, reinterpret_cast<const char*>(a->name));
            }
            md.model_identifier = md.cosim["modelIdentifier"];
        } else if (is(n, "DefaultExperiment")) {
            if (has_attr(n, "stepSize"))
                md.default_step = parse_double(attr(n, "stepSize"));
            if (has_attr(n, "stopTime"))
                md.default_stop = parse_double(attr(n, "stopTime"));
        } else if (is(n, "ModelVariables")) {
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
                }
                md.variables.push_back(s);
            }
        }
    }
    xmlFreeDoc(doc);
    return md;
}

void extract(const std::string& fmu, const std::string& dir) {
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

loaded_fmu::loaded_fmu(const fmu_under_test& f) {
    char tmpl[] = "/tmp/flm-protocol-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    extract(f.fmu_path, dir_);
    md_ = read_description(dir_ + "/modelDescription.xml");
    const std::string so = dir_ + "/binaries/linux64/" + md_.model_identifier + ".so";
    int flags = RTLD_NOW | RTLD_LOCAL;
#ifdef FLM_PROTOCOL_NODELETE
    flags |= RTLD_NODELETE; // leak reports keep their symbols after dlclose
#endif
    handle_ = dlopen(so.c_str(), flags);
    if (handle_ == nullptr)
        throw std::runtime_error(std::string("dlopen failed: ") + dlerror());
    void* h = handle_;
    bind_api(api_, [h](const char* name) { return dlsym(h, name); });
}

loaded_fmu::~loaded_fmu() {
    if (handle_)
        dlclose(handle_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
}

} // namespace flm::protocol
