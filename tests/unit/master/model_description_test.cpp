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

// --- The reader and its diagnostics sink ---

namespace {

struct collected {
    std::string rule;
    long line;
    bool fatal;
    std::string message;
    bool operator==(const collected& o) const { return rule == o.rule && line == o.line && fatal == o.fatal; }
};

std::ostream& operator<<(std::ostream& out, const collected& c) {
    return out << c.rule << "@" << c.line << (c.fatal ? " fatal" : "") << ": " << c.message;
}

class collecting_sink final : public diagnostics_sink {
public:
    void report(const diagnostic& d) override { found.push_back({d.rule_id(), d.line, d.fatal, d.message}); }
    std::vector<collected> found;
};

std::vector<collected> findings_of(const std::string& xml, const reader_options& options = {}) {
    collecting_sink sink;
    read_model_description_text(xml, "m.xml", sink, options);
    return sink.found;
}

// Violations an importer can run with: check reports them, the master does not stop.
const std::string tolerable = R"(<ModelVariables>
<ScalarVariable name="u" valueReference="1" causality="input"><Real start="0" min="1"/></ScalarVariable>
<ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
<ScalarVariable name="z" valueReference="3" causality="output"><Real/></ScalarVariable>
<ScalarVariable name="w" valueReference="4"><Real/></ScalarVariable>
</ModelVariables>
<ModelStructure><Outputs><Unknown index="2" dependencies="4"/></Outputs></ModelStructure>)";

} // namespace

TEST_F(md_test, the_reader_reports_every_finding_with_its_rule_line_and_fatality) {
    const auto found = findings_of(document(tolerable));
    // start 0 below min 1 (line 5), output z not in <Outputs>, y depending on the local w (line 10),
    // and no <InitialUnknowns> although y and z are initial unknowns.
    EXPECT_EQ(found, (std::vector<collected>{{"MD-021", 5, false, ""},
                                             {"MS-004", 10, false, ""},
                                             {"MS-001", 10, false, ""},
                                             {"MS-009", 10, false, ""}}));
    // The master runs with them: no exception, the description as written.
    const auto md = parse_model_description_text(document(tolerable), "m.xml");
    EXPECT_EQ(md.variables.size(), 4u);
    ASSERT_EQ(md.outputs.size(), 1u);
    EXPECT_EQ(md.outputs[0].dependencies, (std::vector<std::size_t>{4}));
}

TEST_F(md_test, the_master_stops_at_the_first_fatal_finding) {
    const std::string two_fatal = document(
        "<ModelVariables>\n"
        "<ScalarVariable name=\"a\" valueReference=\"x\"><Real/></ScalarVariable>\n"
        "<ScalarVariable name=\"b\" valueReference=\"1\" causality=\"sideways\"><Real/></ScalarVariable>\n"
        "</ModelVariables><ModelStructure/>");
    const auto found = findings_of(two_fatal);
    ASSERT_EQ(found.size(), 2u);
    EXPECT_EQ(found[0], (collected{"MD-005", 5, true, ""}));
    EXPECT_EQ(found[1], (collected{"MD-005", 6, true, ""}));
    expect_error(two_fatal, 5, "valueReference='x' is not an unsigned 32-bit integer");
}

TEST_F(md_test, lookups_by_name_and_value_reference) {
    const auto md = parse_model_description(write(document(R"(<ModelVariables>
<ScalarVariable name="b" valueReference="7" causality="output"><Real/></ScalarVariable>
<ScalarVariable name="a" valueReference="7"><Real/></ScalarVariable>
<ScalarVariable name="c" valueReference="7" causality="output"><Integer/></ScalarVariable>
<ScalarVariable name="d" valueReference="7"><Real/></ScalarVariable>
</ModelVariables>
<ModelStructure><Outputs><Unknown index="1"/><Unknown index="3"/></Outputs></ModelStructure>)")));
    EXPECT_EQ(md.index_of("a"), 2u);
    EXPECT_EQ(md.index_of("d"), 4u);
    EXPECT_EQ(md.index_of("e"), 0u);
    EXPECT_EQ(md.find("c"), &md.variables[2]);
    EXPECT_EQ(md.aliases(4), (std::vector<std::size_t>{1, 2, 4})); // the Integer c is another value class
    EXPECT_EQ(md.aliases(3), (std::vector<std::size_t>{3}));
    EXPECT_TRUE(md.aliases(0).empty());
    EXPECT_TRUE(md.aliases(5).empty());
    EXPECT_EQ(md.variables[3].alias_of, 1u);
    // A description changed by hand is searched linearly until build_index() is called again.
    auto changed = md;
    changed.variables.push_back(changed.variables[0]);
    changed.variables.back().name = "e";
    EXPECT_EQ(changed.index_of("e"), 5u);
    EXPECT_EQ(changed.aliases(1), (std::vector<std::size_t>{1, 2, 4, 5}));
    changed.build_index();
    EXPECT_EQ(changed.index_of("e"), 5u);
    EXPECT_EQ(changed.aliases(5), (std::vector<std::size_t>{1, 2, 4, 5}));
}

TEST_F(md_test, derivatives_and_model_structure_lists_are_read) {
    const auto md = parse_model_description_text(document(R"(<ModelVariables>
<ScalarVariable name="x" valueReference="1" causality="output" initial="exact"><Real start="1"/></ScalarVariable>
<ScalarVariable name="der_x" valueReference="2"><Real derivative="1"/></ScalarVariable>
<ScalarVariable name="g" valueReference="3" causality="parameter" variability="fixed"><Real start="9.81"/></ScalarVariable>
</ModelVariables>
<ModelStructure><Outputs><Unknown index="1" dependencies="1"/></Outputs>
<Derivatives><Unknown index="2" dependencies="1 3"/></Derivatives>
<InitialUnknowns><Unknown index="2" dependencies="1 3"/></InitialUnknowns></ModelStructure>)"),
                                                 "m.xml");
    EXPECT_EQ(md.variables[1].derivative_of, 1u);
    EXPECT_FALSE(md.variables[0].derivative_of.has_value());
    ASSERT_EQ(md.derivatives.size(), 1u);
    EXPECT_EQ(md.derivatives[0].dependencies, (std::vector<std::size_t>{1, 3}));
    ASSERT_EQ(md.initial_unknowns.size(), 1u);
    EXPECT_EQ(md.initial_unknowns[0].index, 2u);
}

TEST_F(md_test, an_attribute_beyond_libxml2s_10_MB_limit_is_read) {
    // Without XML_PARSE_HUGE libxml2 refuses it ("AttValue length too long"); a description of
    // 10^6 dependencies has one legitimately.
    const std::string big(11'000'000, 'd');
    const auto md = parse_model_description_text(
        document("<ModelVariables><ScalarVariable name=\"y\" valueReference=\"1\" description=\"" + big +
                 "\"><Real/></ScalarVariable></ModelVariables><ModelStructure/>"),
        "m.xml");
    ASSERT_EQ(md.variables.size(), 1u);
    EXPECT_EQ(md.variables[0].description.size(), big.size());
}

TEST_F(md_test, our_own_bounds_replace_libxml2s) {
    reader_options o;
    o.limits.max_elements = 5;
    auto found = findings_of(document(simple_vars), o);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].rule, "MD-001");
    EXPECT_TRUE(found[0].fatal);
    EXPECT_EQ(found[0].message, "more than 5 elements (the reader's limit)");
    o = {};
    o.limits.max_dependencies = 2;
    found = findings_of(
        document(
            "<ModelVariables>\n"
            "<ScalarVariable name=\"u\" valueReference=\"1\" causality=\"input\"><Real "
            "start=\"0\"/></ScalarVariable>\n"
            "<ScalarVariable name=\"y\" valueReference=\"2\" causality=\"output\"><Real/></ScalarVariable>\n"
            "</ModelVariables><ModelStructure><Outputs>\n"
            "<Unknown index=\"2\" dependencies=\"1 1 1\"/></Outputs></ModelStructure>"),
        o);
    ASSERT_FALSE(found.empty());
    EXPECT_EQ(found[0], (collected{"MD-001", 8, true, ""}));
    EXPECT_EQ(found[0].message, "more than 2 dependency indices in <ModelStructure> (the reader's limit)");
    o = {};
    o.limits.max_bytes = 100;
    found = findings_of(document(simple_vars), o);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].rule, "MD-001");
}

TEST_F(md_test, a_doctype_in_utf16_is_refused_before_its_subset_is_read) {
    // The text search for "<!DOCTYPE" cannot see UTF-16; libxml2's DOCTYPE callback stops the
    // parser before the internal subset (and its entities) is read.
    auto utf16 = [](const std::string& ascii) {
        std::string out = "\xFF\xFE";
        for (char c : ascii) {
            out += c;
            out += '\0';
        }
        return out;
    };
    expect_error(utf16("<?xml version=\"1.0\" encoding=\"UTF-16\"?>\n<!DOCTYPE x [<!ENTITY a \"aaaa\">]>\n"
                       "<fmiModelDescription/>"),
                 2, "DOCTYPE declarations are not allowed");
    // Without one, UTF-16 is read like UTF-8.
    const auto md = parse_model_description_text(utf16(document(simple_vars)), "m.xml");
    EXPECT_EQ(md.variables.size(), 2u);
    EXPECT_EQ(md.variables[1].name, "y");
}
