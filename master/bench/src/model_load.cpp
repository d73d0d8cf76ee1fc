#include "flm/bench/model_load.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <vector>

#include "flm/bench/machine.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"

namespace flm::bench {

namespace {

/// "u12": built by appending (GCC 12 warns falsely on "literal" + std::string&& at -O3).
std::string indexed(const char* prefix, std::size_t i) {
    std::string s(prefix);
    s += std::to_string(i);
    return s;
}

void append_variable(std::string& out, const std::string& name, std::size_t vr, const char* attributes,
                     const std::string& type_element) {
    out += "    <ScalarVariable name=\"";
    out += name;
    out += "\" valueReference=\"";
    out += std::to_string(vr);
    out += "\" ";
    out += attributes;
    out += ">";
    out += type_element;
    out += "</ScalarVariable>\n";
}

void append_unknown(std::string& out, std::size_t index, const std::string& dependencies) {
    out += "      <Unknown index=\"";
    out += std::to_string(index);
    out += "\" dependencies=\"";
    out += dependencies;
    out += "\"/>\n";
}

} // namespace

std::string large_model_description(std::size_t variables, const std::string& model_identifier) {
    FLM_INPUT_CHECK(variables >= 10);
    const std::size_t states = variables / 5;
    const std::size_t aliases = variables / 10;
    const std::size_t inputs = variables - 2 - 2 * states - aliases;
    // 1-based indices and value references of each group.
    const std::size_t first_input = 2, first_state = first_input + inputs,
                      first_derivative = first_state + states, first_alias = first_derivative + states,
                      sum_index = first_alias + aliases;
    auto state_vr = [&](std::size_t i) {
        return inputs + i;
    }; // i = 1..states

    std::string out;
    out.reserve(variables * 150 + variables * 16);
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"";
    out += model_identifier;
    out += "\" guid=\"{1a2e0000-0000-4000-8000-";
    std::string digits = std::to_string(variables);
    out += std::string(digits.size() < 12 ? 12 - digits.size() : 0, '0') + digits;
    out += "}\" generationTool=\"flm-cosim bench\">\n  <CoSimulation modelIdentifier=\"";
    out += model_identifier;
    out +=
        "\"/>\n  <DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.1\"/>\n  <ModelVariables>\n";
    append_variable(out, "time", 0, "causality=\"independent\" variability=\"continuous\"", "<Real/>");
    for (std::size_t i = 1; i <= inputs; ++i)
        append_variable(out, indexed("u", i), i, "causality=\"input\" variability=\"continuous\"",
                        "<Real start=\"0\"/>");
    for (std::size_t i = 1; i <= states; ++i)
        append_variable(out, indexed("x", i), state_vr(i),
                        "causality=\"output\" variability=\"continuous\" initial=\"exact\"",
                        "<Real start=\"0\"/>");
    for (std::size_t i = 1; i <= states; ++i)
        append_variable(out, indexed("der_x", i), inputs + states + i,
                        "causality=\"local\" variability=\"continuous\"",
                        indexed("<Real derivative=\"", first_state + i - 1) + "\"/>");
    for (std::size_t i = 1; i <= aliases; ++i)
        append_variable(out, indexed("x_alias", i), state_vr(i),
                        "causality=\"local\" variability=\"continuous\"", "<Real/>");
    append_variable(out, "sum", inputs + 2 * states + 1, "causality=\"output\" variability=\"continuous\"",
                    "<Real/>");
    out += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    for (std::size_t i = 0; i < states; ++i)
        append_unknown(out, first_state + i, std::to_string(first_state + i));
    std::string every_known;
    for (std::size_t k = first_input; k < first_derivative; ++k) {
        every_known += std::to_string(k);
        if (k + 1 < first_derivative)
            every_known += ' ';
    }
    append_unknown(out, sum_index, every_known);
    out += "    </Outputs>\n    <Derivatives>\n";
    auto derivative_dependencies = [&](std::size_t i) { // der_x<i> = f(x<i>, u<i>)
        std::string d = std::to_string(first_state + i);
        if (i < inputs)
            d = std::to_string(first_input + i) + " " + d;
        return d;
    };
    for (std::size_t i = 0; i < states; ++i)
        append_unknown(out, first_derivative + i, derivative_dependencies(i));
    out += "    </Derivatives>\n    <InitialUnknowns>\n";
    for (std::size_t i = 0; i < states; ++i)
        append_unknown(out, first_derivative + i, derivative_dependencies(i));
    out += indexed("      <Unknown index=\"", sum_index) + "\"/>\n";
    out += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    return out;
}

load_result time_model_load(const std::filesystem::path& xml) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    const master::model_description md = master::parse_model_description(xml);
    std::size_t found = 0;
    for (const auto& v : md.variables)
        found += md.index_of(v.name) != 0 ? 1 : 0;
    const double cpu1 = thread_cpu_seconds();
    const auto wall1 = std::chrono::steady_clock::now();
    if (found != md.variables.size())
        throw master::error(master::errc::bad_model_description,
                            xml.string() + ": a variable cannot be found by its name");
    return {md.variables.size(), std::chrono::duration<double>(wall1 - wall0).count(), cpu1 - cpu0};
}

load_result measure_model_load(std::size_t variables, const std::filesystem::path& scratch_xml, int repeat) {
    FLM_INPUT_CHECK(repeat >= 1);
    {
        std::ofstream out(scratch_xml, std::ios::binary | std::ios::trunc);
        out << large_model_description(variables, "any_vr");
        if (!out)
            throw master::error(master::errc::io_error, scratch_xml.string() + ": cannot write");
    }
    std::vector<load_result> runs;
    for (int i = 0; i < repeat; ++i)
        runs.push_back(time_model_load(scratch_xml));
    std::error_code ec;
    std::filesystem::remove(scratch_xml, ec);
    // The fastest: what the code costs, less what the other processes of a shared machine add.
    return *std::min_element(runs.begin(), runs.end(), [](const load_result& a, const load_result& b) {
        return a.cpu_seconds < b.cpu_seconds;
    });
}

} // namespace flm::bench
