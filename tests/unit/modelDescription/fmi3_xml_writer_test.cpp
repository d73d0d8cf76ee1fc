// The FMI 3.0 modelDescription.xml writer: the same table as FMI 2.0 written as typed variables
// (Float64/Int32/Boolean/String), the instantiationToken, the implicit independent variable
// "time", <Output>/<InitialUnknown> by value reference, capability flags, byte-stable output and
// validity against the official FMI 3.0 XSD. Every document is parsed back with libxml2.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/rules.hpp"
#include "model_description_writer.hpp"
#include "test_models.hpp"
#include "xml_helpers.hpp"

namespace {

using flm::fmu::fmi_standard;
using flm::fmu::initial_kind;
using flm::fmu::variability;
using flm_test::attr;
using flm_test::child;
using flm_test::children;
using flm_test::open_model;

const flm::fmu::generation_info gen{"0.1.0", "flm-fmu 0.1.0", "", ""}; // no copyright or licence attributes

std::string write3(const open_model& m, const flm::fmu::model_info& info = flm_test::small_info()) {
    return flm::fmu::write_fmi3_model_description(info, m.variables(), gen);
}

xmlNode* root_of(const flm_test::doc_ptr& d) {
    return d ? xmlDocGetRootElement(d.get()) : nullptr;
}

/// The variable element named `name` (any type), or nullptr.
xmlNode* variable(xmlNode* root, const std::string& name) {
    for (xmlNode* v : children(child(root, "ModelVariables"))) {
        if (attr(v, "name") == name)
            return v;
    }
    return nullptr;
}

std::vector<unsigned long> numbers(const std::string& list) {
    std::vector<unsigned long> out;
    std::istringstream in(list);
    for (unsigned long i = 0; in >> i;)
        out.push_back(i);
    return out;
}

// p(0) parameter, u1(1) input, y1(2) output, c(3) calculatedParameter, u2(4) input,
// y2(5) output <- u2, u1, n(6) Integer parameter, flag(7) Boolean, label(8) String,
// y4(9) output approx <- u1.
void declare(open_model& m) {
    m.r[0] = 0.25;
    m.r[8] = 2.5;
    m.i[0] = 4;
    m.b[0] = true;
    m.s[0] = "a <&> \"b\"";
    m.parameter("p", &m.r[0]).unit("s").min(0.0).max(1.0).describe("a parameter");
    m.input("u1", &m.r[1]).unit("rad").display_unit("deg");
    m.output("y1", &m.r[2]);
    m.calculated_parameter("c", &m.r[3]);
    m.input("u2", &m.r[4]);
    m.output("y2", &m.r[5]).depends_on({"u2", "u1"});
    m.parameter("n", &m.i[0]).min(1).max(100000);
    m.parameter("flag", &m.b[0]);
    m.parameter("label", &m.s[0]);
    m.output("y4", &m.r[8]).initial(initial_kind::approx).depends_on({"u1"});
}

TEST(Fmi3XmlWriter, RootCarriesTheFmi3TokenAndNoTimestamp) {
    open_model m;
    declare(m);
    const auto info = flm_test::small_info();
    const auto doc = flm_test::parse_xml(write3(m, info));
    ASSERT_TRUE(doc);
    xmlNode* root = root_of(doc);
    EXPECT_EQ(attr(root, "fmiVersion"), "3.0");
    EXPECT_EQ(attr(root, "instantiationToken"),
              flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi3));
    EXPECT_NE(attr(root, "instantiationToken"),
              flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi2));
    EXPECT_FALSE(attr(root, "guid"));
    EXPECT_FALSE(attr(root, "generationDateAndTime"));
    EXPECT_FALSE(attr(root, "numberOfEventIndicators")) << "an FMI 2.0 attribute";
    EXPECT_EQ(attr(root, "variableNamingConvention"), "structured");
}

TEST(Fmi3XmlWriter, CopyrightAndLicenseAsInFmi2) {
    open_model m;
    const auto gen_flm = flm::fmu::flm_generation_info("9.8.7");
    const auto d2 = flm_test::parse_xml(
        flm::fmu::write_model_description(flm_test::small_info(), m.variables(), gen_flm));
    const auto d3 = flm_test::parse_xml(
        flm::fmu::write_fmi3_model_description(flm_test::small_info(), m.variables(), gen_flm));
    ASSERT_TRUE(d2 && d3);
    for (const char* a : {"copyright", "license", "version", "generationTool", "author"}) {
        EXPECT_TRUE(attr(root_of(d3), a)) << a;
        EXPECT_EQ(attr(root_of(d3), a), attr(root_of(d2), a)) << a;
    }
    EXPECT_FALSE(attr(root_of(flm_test::parse_xml(write3(m))), "copyright"));
}

TEST(Fmi3XmlWriter, CoSimulationFlagsSayWhatIsRefused) {
    open_model m;
    declare(m);
    const auto doc = flm_test::parse_xml(write3(m));
    xmlNode* cs = child(root_of(doc), "CoSimulation");
    ASSERT_NE(cs, nullptr);
    EXPECT_EQ(attr(cs, "modelIdentifier"), "flm_unit_model");
    EXPECT_EQ(attr(cs, "canGetAndSetFMUState"), "true");
    EXPECT_EQ(attr(cs, "canSerializeFMUState"), "true");
    for (const char* off :
         {"hasEventMode", "providesIntermediateUpdate", "mightReturnEarlyFromDoStep",
          "canReturnEarlyAfterIntermediateUpdate", "providesDirectionalDerivatives",
          "providesAdjointDerivatives", "providesPerElementDependencies", "providesEvaluateDiscreteStates",
          "needsExecutionTool", "canBeInstantiatedOnlyOncePerProcess"}) {
        EXPECT_EQ(attr(cs, off), "false") << off;
    }
    EXPECT_EQ(attr(cs, "maxOutputDerivativeOrder"), "0");
    EXPECT_FALSE(attr(cs, "canGetAndSetFMUstate")) << "FMI 2.0's spelling";
    EXPECT_FALSE(attr(cs, "canInterpolateInputs")) << "not an FMI 3.0 attribute";
    EXPECT_EQ(child(root_of(doc), "ModelExchange"), nullptr);
    EXPECT_EQ(child(root_of(doc), "ScheduledExecution"), nullptr);
}

TEST(Fmi3XmlWriter, EveryTableVariableIsATypedElementWithTheFmi2Attributes) {
    open_model m;
    declare(m);
    const auto doc = flm_test::parse_xml(write3(m));
    ASSERT_TRUE(doc);
    const auto& entries = m.variables().entries();
    for (const auto& e : entries) {
        const auto& s = e.spec;
        SCOPED_TRACE(s.name);
        xmlNode* v = variable(root_of(doc), s.name);
        ASSERT_NE(v, nullptr);
        EXPECT_EQ(flm_test::element_name(v), std::string(flm::fmu::fmi3_type_name(s.type)));
        EXPECT_EQ(attr(v, "valueReference"), std::to_string(s.value_reference));
        EXPECT_EQ(attr(v, "causality"), std::string(to_string(s.causality)));
        EXPECT_EQ(attr(v, "variability"), std::string(to_string(s.variability)));
        EXPECT_EQ(attr(v, "unit").value_or(""), s.unit);
        EXPECT_EQ(attr(v, "displayUnit").value_or(""), s.display_unit);
        EXPECT_EQ(attr(v, "description").value_or(""), s.description);
        EXPECT_EQ(attr(v, "min").has_value(), s.min.has_value());
        EXPECT_EQ(attr(v, "max").has_value(), s.max.has_value());
        const bool required = flm::fmu::start_required(s.causality, s.variability, s.initial);
        if (s.type == flm::fmu::var_type::string) {
            EXPECT_FALSE(attr(v, "start")) << "a String's start is a <Start value> child";
            const auto starts = children(v, "Start");
            ASSERT_EQ(starts.size(), required ? 1U : 0U);
            if (required) {
                EXPECT_EQ(attr(starts[0], "value"), *std::get<std::string*>(e.ref));
            }
        } else {
            EXPECT_EQ(attr(v, "start").has_value(), required);
            if (required) {
                EXPECT_EQ(*attr(v, "start"), flm::fmu::value_text(e.ref));
            }
        }
    }
    EXPECT_EQ(attr(variable(root_of(doc), "n"), "max"), "100000") << "Int32 bounds are xs:int";
    EXPECT_EQ(attr(variable(root_of(doc), "flag"), "start"), "true");
    EXPECT_EQ(attr(variable(root_of(doc), "y4"), "initial"), "approx");
}

TEST(Fmi3XmlWriter, TimeIsTheOneIndependentVariableAfterTheTable) {
    open_model m;
    declare(m);
    const auto doc = flm_test::parse_xml(write3(m));
    ASSERT_TRUE(doc);
    std::vector<xmlNode*> independent;
    std::vector<unsigned long> refs;
    for (xmlNode* v : children(child(root_of(doc), "ModelVariables"))) {
        refs.push_back(std::stoul(attr(v, "valueReference").value()));
        if (attr(v, "causality") == "independent")
            independent.push_back(v);
    }
    ASSERT_EQ(independent.size(), 1U);
    xmlNode* t = independent[0];
    EXPECT_EQ(attr(t, "name"), "time");
    EXPECT_EQ(flm_test::element_name(t), "Float64");
    EXPECT_EQ(attr(t, "variability"), "continuous");
    EXPECT_EQ(attr(t, "unit"), "s");
    EXPECT_FALSE(attr(t, "start"));
    EXPECT_FALSE(attr(t, "initial"));
    EXPECT_EQ(attr(t, "valueReference"), std::to_string(m.variables().entries().size()));
    std::sort(refs.begin(), refs.end());
    EXPECT_TRUE(std::adjacent_find(refs.begin(), refs.end()) == refs.end()) << "value references repeat";
    bool s_defined = false;
    for (xmlNode* u : children(child(root_of(doc), "UnitDefinitions"), "Unit"))
        s_defined = s_defined || attr(u, "name") == "s";
    EXPECT_TRUE(s_defined);
}

TEST(Fmi3XmlWriter, NoUnitsButTimeStillDefinesSeconds) {
    open_model m;
    m.parameter("k", &m.r[0]);
    const auto doc = flm_test::parse_xml(write3(m));
    ASSERT_TRUE(doc);
    const auto units = children(child(root_of(doc), "UnitDefinitions"), "Unit");
    ASSERT_EQ(units.size(), 1U);
    EXPECT_EQ(attr(units[0], "name"), "s");
}

TEST(Fmi3XmlWriter, ADeclaredIndependentVariableIsKeptAndNoTimeIsAdded) {
    open_model m;
    m.parameter("k", &m.r[0]);
    m.variables()
        .add("angle", &m.r[1], flm::fmu::causality::independent, variability::continuous)
        .unit("rad");
    const auto doc = flm_test::parse_xml(write3(m));
    ASSERT_TRUE(doc);
    EXPECT_EQ(variable(root_of(doc), "time"), nullptr);
    EXPECT_EQ(attr(variable(root_of(doc), "angle"), "causality"), "independent");
    EXPECT_FALSE(flm::fmu::implicit_time(m.variables()));
}

TEST(Fmi3XmlWriter, AVariableCalledTimeThatIsNotIndependentIsRefused) {
    open_model m;
    m.input("time", &m.r[0]);
    EXPECT_THROW((void)write3(m), flm::fmu::declaration_error);
}

TEST(Fmi3XmlWriter, OutputsAndInitialUnknownsByValueReference) {
    open_model m;
    declare(m);
    const auto doc = flm_test::parse_xml(write3(m));
    ASSERT_TRUE(doc);
    xmlNode* ms = child(root_of(doc), "ModelStructure");
    ASSERT_NE(ms, nullptr);
    const auto outs = children(ms, "Output");
    ASSERT_EQ(outs.size(), 3U);
    const unsigned long expected_vr[] = {2, 5, 9};
    const std::vector<std::vector<unsigned long>> expected_deps = {{}, {1, 4}, {1}};
    for (std::size_t k = 0; k < outs.size(); ++k) {
        SCOPED_TRACE(k);
        EXPECT_EQ(attr(outs[k], "valueReference"), std::to_string(expected_vr[k]));
        ASSERT_TRUE(attr(outs[k], "dependencies")) << "present, \"\" = no direct feedthrough";
        auto deps = numbers(*attr(outs[k], "dependencies"));
        std::sort(deps.begin(), deps.end());
        EXPECT_EQ(deps, expected_deps[k]);
    }
    std::vector<unsigned long> initial;
    for (xmlNode* u : children(ms, "InitialUnknown")) {
        initial.push_back(std::stoul(attr(u, "valueReference").value()));
        EXPECT_FALSE(attr(u, "dependencies"));
    }
    EXPECT_EQ(initial, (std::vector<unsigned long>{2, 3, 5, 9})); // y1, c, y2, y4
    EXPECT_EQ(children(ms).size(), outs.size() + initial.size()) << "Outputs first, then InitialUnknowns";
    EXPECT_EQ(flm_test::element_name(children(ms).back()), "InitialUnknown");
}

TEST(Fmi3XmlWriter, SharedElementsEqualTheFmi2Document) {
    open_model m;
    declare(m);
    auto info = flm_test::small_info();
    info.experiment.tolerance = 1e-7;
    info.extra_log_categories = {{"logModel", "model <messages>"}};
    const auto d2 = flm_test::parse_xml(flm::fmu::write_model_description(info, m.variables(), gen));
    const auto d3 = flm_test::parse_xml(write3(m, info));
    ASSERT_TRUE(d2 && d3);
    for (const char* name : {"LogCategories", "DefaultExperiment"}) {
        xmlNode* a = child(root_of(d2), name);
        xmlNode* b = child(root_of(d3), name);
        ASSERT_TRUE(a && b) << name;
        EXPECT_EQ(flm_test::attribute_names(a), flm_test::attribute_names(b)) << name;
        const auto ca = children(a), cb = children(b);
        ASSERT_EQ(ca.size(), cb.size()) << name;
        for (std::size_t k = 0; k < ca.size(); ++k) {
            EXPECT_EQ(attr(ca[k], "name"), attr(cb[k], "name"));
            EXPECT_EQ(attr(ca[k], "description"), attr(cb[k], "description"));
        }
        for (const auto& an : flm_test::attribute_names(a))
            EXPECT_EQ(attr(a, an.c_str()), attr(b, an.c_str())) << name << "@" << an;
    }
    // FMI 3.0's units are FMI 2.0's plus the seconds of time.
    std::vector<std::string> u2, u3;
    for (xmlNode* u : children(child(root_of(d2), "UnitDefinitions"), "Unit"))
        u2.push_back(attr(u, "name").value());
    for (xmlNode* u : children(child(root_of(d3), "UnitDefinitions"), "Unit"))
        u3.push_back(attr(u, "name").value());
    EXPECT_EQ(u2, u3) << "the table already uses s";
}

TEST(Fmi3XmlWriter, WritingTwiceGivesIdenticalBytes) {
    open_model a, b;
    declare(a);
    declare(b);
    EXPECT_EQ(write3(a), write3(b));
}

TEST(Fmi3XmlWriter, InvalidTableIsRefused) {
    open_model m;
    m.output("y", &m.r[0]).depends_on({"nope"});
    EXPECT_THROW((void)write3(m), flm::fmu::declaration_error);
}

TEST(Fmi3XmlWriter, ValidAgainstTheFmi3Schema) {
    const std::string schema = FLM_FMI3_SCHEMA;
    if (!std::filesystem::exists(schema)) {
        const char* ci = std::getenv("CI");
        if (ci != nullptr && std::string(ci) == "true")
            FAIL() << "CI=true but no FMI 3.0 schema at " << schema;
        GTEST_SKIP() << "FMI 3.0 schema not found at " << schema << " (../shared absent): XSD check skipped";
    }
    open_model m;
    declare(m);
    m.local("l", &m.r[10]);
    m.output("yd", &m.r[11]).variability(variability::discrete);
    m.tunable_parameter("angle", &m.r[12]).unit("rad").display_unit("deg").min(-1).max(1);
    auto info = flm_test::small_info();
    info.experiment.tolerance = 1e-6;
    info.extra_log_categories = {{"logModel", "model <messages>"}};
    const std::string xml = write3(m, info);
    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc);
    EXPECT_EQ(flm_test::xsd_errors(schema, doc.get()), "") << xml;
    open_model empty;
    const auto doc2 = flm_test::parse_xml(write3(empty));
    ASSERT_TRUE(doc2);
    EXPECT_EQ(flm_test::xsd_errors(schema, doc2.get()), "");
}

} // namespace
