#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/model_description.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

// Line 1: XML declaration; line 2: root; line 3: CoSimulation; then `body` from line 4.
std::string document(const std::string& body,
                     const std::string& root_attrs = R"(fmiVersion="2.0" modelName="m" guid="{g}")",
                     const std::string& cosim = R"(<CoSimulation modelIdentifier="m"/>)") {
    return "<?xml version=\"1.0\"?>\n<fmiModelDescription " + root_attrs + ">\n" + cosim + "\n" + body +
           "\n</fmiModelDescription>\n";
}

const std::string simple_vars = R"(<ModelVariables>
<ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
<ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
</ModelVariables>
<ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure>)";

class md_test : public ::testing::Test {
protected:
    temp_dir dir_{"flm-md-test-"};
    fs::path write(const std::string& text) {
        const fs::path p = dir_.path() / "modelDescription.xml";
        write_file(p, text);
        return p;
    }
    // Expects an error naming the file and `line`, containing `fragment`.
    void expect_error(const std::string& text, long line, const std::string& fragment) {
        const fs::path p = write(text);
        try {
            parse_model_description(p);
            FAIL() << "accepted:\n" << text;
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_model_description);
            const std::string msg = e.what();
            EXPECT_NE(msg.find(p.string() + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << msg;
        }
    }
};

TEST_F(md_test, parses_a_simple_model) {
    const auto md = parse_model_description(write(document(simple_vars)));
    EXPECT_EQ(md.model_name, "m");
    EXPECT_EQ(md.co_simulation.model_identifier, "m");
    ASSERT_EQ(md.variables.size(), 2u);
    EXPECT_EQ(md.variables[0].causality_, causality::input);
    EXPECT_EQ(md.variables[1].initial, initial_kind::calculated);
    EXPECT_EQ(md.variables[1].line, 6);
    // Absent dependencies attribute: the output depends on everything.
    EXPECT_TRUE(md.output_depends_on(2, 1));
}

TEST_F(md_test, missing_required_attributes_name_file_and_line) {
    expect_error(document(simple_vars, R"(fmiVersion="2.0" modelName="m")"), 2, "'guid'");
    expect_error(document(simple_vars, R"(fmiVersion="2.0" guid="g")"), 2, "'modelName'");
    expect_error(document(simple_vars, R"(modelName="m" guid="g")"), 2, "'fmiVersion'");
    expect_error(document(simple_vars, R"(fmiVersion="2.0" modelName="m" guid="g")", "<CoSimulation/>"), 3,
                 "'modelIdentifier'");
    expect_error(document("<ModelVariables>\n<ScalarVariable valueReference=\"1\"><Real/></ScalarVariable>\n"
                          "</ModelVariables><ModelStructure/>"),
                 5, "'name'");
    expect_error(document("<ModelVariables>\n\n<ScalarVariable name=\"a\"><Real/></ScalarVariable>\n"
                          "</ModelVariables><ModelStructure/>"),
                 6, "'valueReference'");
    expect_error(
        document("<TypeDefinitions>\n<SimpleType><Real/></SimpleType>\n</TypeDefinitions>" + simple_vars), 5,
        "'name'");
    expect_error(
        document("<ModelVariables/>\n<ModelStructure><Outputs>\n<Unknown/></Outputs></ModelStructure>"), 6,
        "'index'");
    expect_error(document("<TypeDefinitions><SimpleType name=\"E\"><Enumeration>\n<Item name=\"a\"/>"
                          "</Enumeration></SimpleType></TypeDefinitions>" +
                          simple_vars),
                 5, "'value'");
}

TEST_F(md_test, type_definitions_and_declared_type_are_resolved) {
    const auto md =
        parse_model_description(write(document(R"(<UnitDefinitions><Unit name="V"/></UnitDefinitions>
<TypeDefinitions>
<SimpleType name="Voltage"><Real quantity="Voltage" unit="V" min="-10" max="10"/></SimpleType>
</TypeDefinitions>
<ModelVariables>
<ScalarVariable name="v" valueReference="5" causality="input"><Real declaredType="Voltage" start="1" max="5"/></ScalarVariable>
</ModelVariables><ModelStructure/>)")));
    const auto* v = md.find("v");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->unit, "V");
    EXPECT_EQ(v->min, -10.0);
    EXPECT_EQ(v->max, 5.0); // own attribute overrides the type's
    EXPECT_EQ(std::get<double>(*v->start), 1.0);
}

TEST_F(md_test, enumeration_through_integer_api) {
    const auto md = parse_model_description(write(document(R"(<TypeDefinitions>
<SimpleType name="Mode"><Enumeration><Item name="off" value="0"/><Item name="on" value="7"/></Enumeration></SimpleType>
</TypeDefinitions>
<ModelVariables>
<ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="7"/></ScalarVariable>
</ModelVariables><ModelStructure/>)")));
    const auto& v = md.variables.at(0);
    EXPECT_EQ(v.type, var_type::enumeration);
    EXPECT_EQ(std::get<int>(*v.start), 7);
    EXPECT_EQ(md.types.at(0).items.at(1).name, "on");
    EXPECT_TRUE(same_api_type(var_type::enumeration, var_type::integer));
}

TEST_F(md_test, enumeration_needs_declared_type) {
    expect_error(
        document("<ModelVariables>\n<ScalarVariable name=\"e\" valueReference=\"1\" causality=\"parameter\" "
                 "variability=\"fixed\">\n<Enumeration start=\"1\"/></ScalarVariable></ModelVariables>"
                 "<ModelStructure/>"),
        6, "declaredType");
}

TEST_F(md_test, unknown_declared_type_is_refused) {
    expect_error(document("<ModelVariables>\n<ScalarVariable name=\"e\" valueReference=\"1\">\n"
                          "<Real declaredType=\"Nope\"/></ScalarVariable></ModelVariables><ModelStructure/>"),
                 6, "'Nope'");
}

TEST_F(md_test, aliases_share_type_and_value_reference) {
    const auto md = parse_model_description(write(document(R"(<ModelVariables>
<ScalarVariable name="x" valueReference="9" causality="output"><Real/></ScalarVariable>
<ScalarVariable name="x_alias" valueReference="9"><Real/></ScalarVariable>
<ScalarVariable name="n" valueReference="9" causality="output"><Integer/></ScalarVariable>
</ModelVariables>
<ModelStructure><Outputs><Unknown index="1" dependencies=""/><Unknown index="3"/></Outputs></ModelStructure>)")));
    EXPECT_EQ(md.variables[1].alias_of, 1u);
    EXPECT_EQ(md.variables[2].alias_of, 3u); // same VR, another type: not an alias
    EXPECT_FALSE(md.output_depends_on(1, 2));
}

TEST_F(md_test, alias_of_different_type_in_same_value_class_is_refused) {
    expect_error(
        document(
            R"(<TypeDefinitions><SimpleType name="E"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType></TypeDefinitions>
<ModelVariables>
<ScalarVariable name="i" valueReference="4"><Integer/></ScalarVariable>
<ScalarVariable name="e" valueReference="4"><Enumeration declaredType="E"/></ScalarVariable>
</ModelVariables><ModelStructure/>)"),
        7, "shares valueReference 4");
}

TEST_F(md_test, model_structure_indices_are_one_based_and_checked) {
    expect_error(
        document("<ModelVariables><ScalarVariable name=\"y\" valueReference=\"1\" causality=\"output\">"
                 "<Real/></ScalarVariable></ModelVariables>\n<ModelStructure><Outputs>\n"
                 "<Unknown index=\"0\"/></Outputs></ModelStructure>"),
        6, "1-based");
    expect_error(
        document("<ModelVariables><ScalarVariable name=\"y\" valueReference=\"1\" causality=\"output\">"
                 "<Real/></ScalarVariable></ModelVariables>\n<ModelStructure><Outputs>\n"
                 "<Unknown index=\"1\" dependencies=\"2\"/></Outputs></ModelStructure>"),
        6, "dependency '2'");
}

TEST_F(md_test, doctype_is_refused) {
    expect_error("<?xml version=\"1.0\"?>\n<!DOCTYPE x [<!ENTITY a \"aaaa\">]>\n<fmiModelDescription/>", 2,
                 "DOCTYPE");
}

TEST_F(md_test, malformed_xml_names_line) {
    expect_error(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\">\n<oops>\n</fmiModelDescription>\n",
        5, "Premature end of data"); // libxml2 reports where it noticed
}

TEST_F(md_test, bad_enumerations_are_refused) {
    expect_error(
        document("<ModelVariables>\n<ScalarVariable name=\"a\" valueReference=\"1\" causality=\"sideways\">"
                 "<Real/></ScalarVariable></ModelVariables><ModelStructure/>"),
        5, "unknown causality 'sideways'");
    expect_error(
        document("<ModelVariables>\n<ScalarVariable name=\"a\" valueReference=\"1\" causality=\"parameter\" "
                 "variability=\"continuous\"><Real start=\"1\"/></ScalarVariable></ModelVariables>"
                 "<ModelStructure/>"),
        5, "not allowed");
}

TEST_F(md_test, duplicate_names_and_missing_cosimulation) {
    expect_error(
        document("<ModelVariables><ScalarVariable name=\"a\" valueReference=\"1\"><Real/></ScalarVariable>\n"
                 "<ScalarVariable name=\"a\" valueReference=\"2\"><Real/></ScalarVariable>"
                 "</ModelVariables><ModelStructure/>"),
        5, "duplicate variable name 'a'");
    expect_error(document(simple_vars, R"(fmiVersion="2.0" modelName="m" guid="g")",
                          "<ModelExchange modelIdentifier=\"m\"/>"),
                 2, "CoSimulation");
}

TEST_F(md_test, input_needs_start) {
    expect_error(
        document("<ModelVariables><ScalarVariable name=\"u\" valueReference=\"1\" causality=\"input\">\n"
                 "<Real/></ScalarVariable></ModelVariables><ModelStructure/>"),
        5, "start value is required");
}

} // namespace
