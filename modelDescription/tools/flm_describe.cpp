// Build-time tool linked with one model: writes its modelDescription.xml for FMI 2.0 (--xml) and
// for FMI 3.0 (--fmi3-xml), documentation/index.html (--html) and the model's section of
// docs/variables.md (--markdown) from the compiled variable table of a default-constructed model.

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>

#include "flm/fmu/guid.hpp"
#include "model_description_writer.hpp"

namespace {

std::string read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!f && !f.eof())
        throw std::runtime_error("cannot read " + path);
    if (text.empty())
        throw std::runtime_error(path + ": the model's documentation is missing or empty");
    return text;
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f)
        throw std::runtime_error("cannot write " + path);
}

} // namespace

int main(int argc, char** argv) {
    std::string xml_path, fmi3_xml_path, html_path, markdown_path, doc_path, expect_id, version;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i];
        if (key == "--xml")
            xml_path = argv[i + 1];
        else if (key == "--fmi3-xml")
            fmi3_xml_path = argv[i + 1];
        else if (key == "--html")
            html_path = argv[i + 1];
        else if (key == "--markdown")
            markdown_path = argv[i + 1];
        else if (key == "--doc")
            doc_path = argv[i + 1];
        else if (key == "--model-identifier")
            expect_id = argv[i + 1];
        else if (key == "--version")
            version = argv[i + 1];
        else {
            std::fprintf(stderr, "flm_describe: unknown option %s\n", key.c_str());
            return 2;
        }
    }
    if ((xml_path.empty() && fmi3_xml_path.empty() && html_path.empty() && markdown_path.empty()) ||
        version.empty()) {
        std::fprintf(stderr, "usage: flm_describe [--xml FILE] [--fmi3-xml FILE] --version V "
                             "[--html FILE [--doc FRAGMENT]] [--markdown FILE] "
                             "[--model-identifier ID]\n");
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
        if (!xml_path.empty())
            write_file(xml_path, flm::fmu::write_model_description(info, m->variables(), gen));
        if (!fmi3_xml_path.empty())
            write_file(fmi3_xml_path, flm::fmu::write_fmi3_model_description(info, m->variables(), gen));
        if (!html_path.empty())
            write_file(html_path,
                       flm::fmu::write_documentation(info, m->variables(), gen,
                                                     doc_path.empty() ? std::string() : read_file(doc_path)));
        if (!markdown_path.empty())
            write_file(markdown_path, flm::fmu::write_variables_markdown(info, m->variables()));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "flm_describe: %s\n", e.what());
        return 1;
    }
    return 0;
}
