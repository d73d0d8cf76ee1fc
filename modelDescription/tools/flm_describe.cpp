// Build-time tool linked with one model: writes its modelDescription.xml and
// documentation/index.html from the compiled variable table of a default-constructed model.

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>

#include "flm/fmu/guid.hpp"
#include "model_description_writer.hpp"

namespace {

void write_file(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f)
        throw std::runtime_error("cannot write " + path);
}

} // namespace

int main(int argc, char** argv) {
    std::string xml_path, html_path, expect_id, version;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i];
        if (key == "--xml")
            xml_path = argv[i + 1];
        else if (key == "--html")
            html_path = argv[i + 1];
        else if (key == "--model-identifier")
            expect_id = argv[i + 1];
        else if (key == "--version")
            version = argv[i + 1];
        else {
            std::fprintf(stderr, "flm_describe: unknown option %s\n", key.c_str());
            return 2;
        }
    }
    if (xml_path.empty() || version.empty()) {
        std::fprintf(stderr,
                     "usage: flm_describe --xml FILE --version V [--html FILE] [--model-identifier ID]\n");
        return 2;
    }
    try {
        const flm::fmu::model_info info = flm::fmu::describe_model();
        if (!expect_id.empty() && info.model_identifier != expect_id) {
            throw std::runtime_error("model identifier '" + info.model_identifier +
                                     "' differs from the CMake name '" + expect_id + "'");
        }
        flm::fmu::model_context ctx; // no logger: the build's model must construct silently
        const auto m = flm::fmu::create_model(ctx);
        const flm::fmu::generation_info gen = flm::fmu::flm_generation_info(version);
        write_file(xml_path, flm::fmu::write_model_description(info, m->variables(), gen));
        if (!html_path.empty())
            write_file(html_path, flm::fmu::write_documentation(info, m->variables(), gen));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "flm_describe: %s\n", e.what());
        return 1;
    }
    return 0;
}
