#include "builtin_models.hpp"

#include <map>
#include <string>
#include <vector>

namespace flm::fuzz {

namespace {

struct var {
    const char* name;
    const char* causality;
    const char* type; ///< Real, Integer, Boolean, String or Enumeration (declaredType Mode)
};

std::string xml_for(const std::string& id, const std::vector<var>& vars) {
    std::string x = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" + id +
                    "\" guid=\"{" + id + "}\">\n<CoSimulation modelIdentifier=\"" + id +
                    "\" canHandleVariableCommunicationStepSize=\"true\"/>\n"
                    "<TypeDefinitions><SimpleType name=\"Mode\"><Enumeration>"
                    "<Item name=\"scale\" value=\"1\"/><Item name=\"negate\" value=\"2\"/>"
                    "</Enumeration></SimpleType></TypeDefinitions>\n<ModelVariables>\n";
    std::string outputs;
    for (std::size_t i = 0; i < vars.size(); ++i) {
        const std::string c = vars[i].causality;
        const std::string t = vars[i].type;
        const bool real = t == "Real";
        const char* variability = c == "parameter" ? "fixed" : real ? "continuous" : "discrete";
        x += "<ScalarVariable name=\"" + std::string(vars[i].name) + "\" valueReference=\"" +
             std::to_string(i) + "\" causality=\"" + c + "\" variability=\"" + variability + "\"><" + t;
        if (t == "Enumeration")
            x += " declaredType=\"Mode\"";
        if (c != "output")
            x += t == "String" ? " start=\"s\"" : t == "Boolean" ? " start=\"false\"" : " start=\"1\"";
        x += "/></ScalarVariable>\n";
        if (c == "output")
            outputs += "<Unknown index=\"" + std::to_string(i + 1) + "\"/>";
    }
    return x + "</ModelVariables>\n<ModelStructure><Outputs>" + outputs +
           "</Outputs></ModelStructure>\n</fmiModelDescription>\n";
}

std::shared_ptr<const master::model_description> make(const char* kind) {
    static const std::map<std::string, std::vector<var>> tables = {
        {"reference",
         {{"r", "output", "Real"},
          {"r_initial", "parameter", "Real"},
          {"r_final", "parameter", "Real"},
          {"t_step", "parameter", "Real"}}},
        {"plant",
         {{"V_m", "input", "Real"},
          {"der_x", "input", "Real"},
          {"theta", "output", "Real"},
          {"alpha", "output", "Real"},
          {"theta_dot", "output", "Real"},
          {"alpha_dot", "output", "Real"},
          {"tip", "output", "Real"},
          {"x", "output", "Real"},
          {"L", "parameter", "Real"},
          {"K_s", "parameter", "Real"},
          {"disturbance_angle", "parameter", "Real"}}},
        {"controller",
         {{"r", "input", "Real"},
          {"theta", "input", "Real"},
          {"alpha", "input", "Real"},
          {"theta_dot", "input", "Real"},
          {"alpha_dot", "input", "Real"},
          {"u", "input", "Real"},
          {"n", "input", "Integer"},
          {"on", "input", "Boolean"},
          {"label_in", "input", "String"},
          {"mode_in", "input", "Enumeration"},
          {"V_m", "output", "Real"},
          {"y", "output", "Real"},
          {"count", "output", "Integer"},
          {"k", "parameter", "Real"},
          {"L_design", "parameter", "Real"},
          {"mode", "parameter", "Enumeration"},
          {"label", "parameter", "String"},
          {"steps", "parameter", "Integer"},
          {"active", "parameter", "Boolean"}}},
    };
    const auto& vars = tables.at(kind);
    return std::make_shared<const master::model_description>(
        master::parse_model_description_text(xml_for(kind, vars), std::string(kind) + ".xml"));
}

} // namespace

std::shared_ptr<const master::model_description> builtin_model(const char* kind) {
    static const std::map<std::string, std::shared_ptr<const master::model_description>> models = {
        {"reference", make("reference")}, {"plant", make("plant")}, {"controller", make("controller")}};
    return models.at(kind);
}

std::shared_ptr<const master::model_description> builtin_model_for(const std::filesystem::path& fmu) {
    const std::string stem = fmu.stem().string();
    if (stem.find("step") != std::string::npos || stem.find("reference") != std::string::npos)
        return builtin_model("reference");
    if (stem.find("plant") != std::string::npos || stem.find("integrator") != std::string::npos)
        return builtin_model("plant");
    return builtin_model("controller");
}

} // namespace flm::fuzz
