// The model-description reader on FMI 3.0 text: the co-simulation subset the master imports, and
// every FMI 3.0 feature it refuses, each with the file, the line and the feature named.

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"

using namespace flm::master;

namespace {

const std::string display = "m.fmu/modelDescription.xml";

// Line 1: XML declaration; line 2: root; line 3: CoSimulation (or `section`); then `body` from line 4.
std::string
document(const std::string& body, const std::string& section = R"(<CoSimulation modelIdentifier="m"/>)",
         const std::string& root_attrs = R"(fmiVersion="3.0" modelName="m" instantiationToken="{t}")") {
    return "<?xml version=\"1.0\"?>\n<fmiModelDescription " + root_attrs + ">\n" + section + "\n" + body +
           "\n</fmiModelDescription>\n";
}

// Variables from line 5 on (line 4: <ModelVariables>).
std::string variables(const std::string& vars, const std::string& structure = "<ModelStructure/>") {
    return "<ModelVariables>\n" + vars + "\n</ModelVariables>\n" + structure;
}

const std::string time_var =
    R"(<Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>)";

const std::string good = document(
    R"(<UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/></Unit></UnitDefinitions>
<TypeDefinitions><Float64Type name="Angle" unit="rad" min="-4" max="4"/></TypeDefinitions>
<DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
<ModelVariables>
<Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
<Float64 name="u" valueReference="1" causality="input" start="0.5" unit="rad" min="-1" max="1"/>
<Int32 name="n" valueReference="2" causality="parameter" variability="fixed" start="3" min="0" max="10"/>
<Boolean name="b" valueReference="3" causality="input" start="true"/>
<String name="s" valueReference="4" causality="parameter" variability="fixed"><Start value="hello"/></String>
<Float64 name="y" valueReference="10" causality="output" declaredType="Angle"/>
<Float64 name="x" valueReference="11" causality="local"/>
<Float64 name="der_x" valueReference="12" causality="local" derivative="11"/>
</ModelVariables>
<ModelStructure>
<Output valueReference="10" dependencies="1 3"/>
<ContinuousStateDerivative valueReference="12"/>
<InitialUnknown valueReference="10"/>
<InitialUnknown valueReference="11"/>
<InitialUnknown valueReference="12"/>
</ModelStructure>)",
    R"(<CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" hasEventMode="true" providesIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>)");

struct collecting_sink : diagnostics_sink {
    std::vector<diagnostic> all;
    void report(const diagnostic& d) override { all.push_back(d); }
};

// Expects the master to refuse `text` with "display:line: ..." containing `fragment`.
void expect_refused(const std::string& text, long line, const std::string& fragment) {
    try {
        parse_model_description_text(text, display);
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_model_description);
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(display + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << msg;
    }
}

TEST(fmi3_model_description, reads_the_co_simulation_subset) {
    collecting_sink sink;
    const auto md = read_model_description_text(good, display, sink);
    for (const auto& d : sink.all)
        EXPECT_FALSE(d.fatal) << d.line << ": " << d.message;
    EXPECT_TRUE(md.is_fmi3());
    EXPECT_EQ(md.fmi_version, "3.0");
    EXPECT_EQ(md.guid, "{t}"); // the instantiationToken
    EXPECT_EQ(md.co_simulation.model_identifier, "m");
    EXPECT_TRUE(md.co_simulation.can_handle_variable_communication_step_size);
    EXPECT_TRUE(md.co_simulation.can_get_and_set_fmu_state);
    EXPECT_TRUE(md.co_simulation.can_serialize_fmu_state);
    EXPECT_EQ(md.experiment.step_size, 0.01);
    EXPECT_EQ(md.experiment.stop_time, 2.0);
    ASSERT_EQ(md.variables.size(), 8u);
    const auto& t = md.variables[0];
    EXPECT_EQ(t.causality_, causality::independent);
    EXPECT_EQ(t.type, var_type::real);
    const auto* u = md.find("u");
    ASSERT_NE(u, nullptr);
    EXPECT_EQ(u->type, var_type::real); // Float64 travels as the master's Real
    EXPECT_EQ(u->start, value(0.5));
    EXPECT_EQ(u->min, -1.0);
    EXPECT_EQ(u->max, 1.0);
    EXPECT_EQ(u->unit, "rad");
    EXPECT_EQ(u->line, 9);
    const auto* n = md.find("n");
    ASSERT_NE(n, nullptr);
    EXPECT_EQ(n->type, var_type::integer); // Int32 as Integer
    EXPECT_EQ(n->start, value(3));
    EXPECT_EQ(n->max, 10.0);
    EXPECT_EQ(n->initial, initial_kind::exact);
    EXPECT_EQ(md.find("b")->type, var_type::boolean);
    EXPECT_EQ(md.find("b")->start, value(true));
    EXPECT_EQ(md.find("b")->variability_, variability::discrete); // FMI 3.0's default for non-Float
    EXPECT_EQ(md.find("s")->type, var_type::string);
    EXPECT_EQ(md.find("s")->start, value(std::string("hello"))); // from <Start value=...>
    const auto* y = md.find("y");
    ASSERT_NE(y, nullptr);
    EXPECT_EQ(y->unit, "rad"); // from the Float64Type
    EXPECT_EQ(y->min, -4.0);
    EXPECT_EQ(y->initial, initial_kind::calculated);
    EXPECT_EQ(md.find("der_x")->derivative_of, md.index_of("x")); // derivative= a value reference
    // <ModelStructure>: value references become the master's 1-based indices.
    ASSERT_EQ(md.outputs.size(), 1u);
    EXPECT_EQ(md.outputs[0].index, md.index_of("y"));
    ASSERT_TRUE(md.outputs[0].dependencies.has_value());
    EXPECT_EQ(*md.outputs[0].dependencies, (std::vector<std::size_t>{md.index_of("u"), md.index_of("b")}));
    EXPECT_TRUE(md.output_depends_on(md.index_of("y"), md.index_of("u")));
    EXPECT_FALSE(md.output_depends_on(md.index_of("y"), md.index_of("n")));
    ASSERT_EQ(md.derivatives.size(), 1u);
    EXPECT_EQ(md.derivatives[0].index, md.index_of("der_x"));
    ASSERT_EQ(md.initial_unknowns.size(), 3u);
    EXPECT_EQ(md.initial_unknowns[2].index, md.index_of("der_x"));
    // The master's reader accepts it too.
    EXPECT_NO_THROW(parse_model_description_text(good, display));
}

TEST(fmi3_model_description, an_output_without_dependencies_attribute_depends_on_everything) {
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
                R"(<Float64 name="u" valueReference="1" causality="input" start="0"/>
<Float64 name="y" valueReference="2" causality="output"/>)",
            R"(<ModelStructure><Output valueReference="2"/><Output valueReference="2" dependencies=""/></ModelStructure>)")),
        display);
    ASSERT_EQ(md.outputs.size(), 2u); // listed twice: a finding for check, not fatal
    EXPECT_FALSE(md.outputs[0].dependencies.has_value());
    EXPECT_TRUE(md.outputs[1].dependencies->empty());
}

class fmi3_refused_types : public ::testing::TestWithParam<std::string> {};

TEST_P(fmi3_refused_types, are_refused_naming_the_type_and_line) {
    const std::string element = GetParam();
    expect_refused(document(variables(time_var + "\n<" + element +
                                      R"( name="v" valueReference="1" causality="local"/>)")),
                   6,
                   "FMI 3.0 " + element + (element == "Clock" ? " variables (event mode)" : " variables") +
                       " are not supported by flm-cosim yet");
}

INSTANTIATE_TEST_SUITE_P(clock_and_enumeration, fmi3_refused_types, ::testing::Values("Clock", "Enumeration"),
                         [](const auto& p) { return p.param; });

TEST(fmi3_model_description, reads_binary_starts_as_hexadecimal) {
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
            R"(<Binary name="b" valueReference="1" causality="input"><Start value="00FF1a"/></Binary>
<Binary name="e" valueReference="2" causality="parameter" variability="fixed"><Start value=""/></Binary>)")),
        display);
    ASSERT_EQ(md.variables.size(), 3u);
    EXPECT_EQ(md.variables[1].type, var_type::binary);
    ASSERT_TRUE(md.variables[1].start.has_value());
    EXPECT_EQ(*md.variables[1].start, value(binary_value{0x00, 0xff, 0x1a}));
    EXPECT_EQ(to_string(*md.variables[1].start), "00ff1a");
    EXPECT_EQ(*md.variables[2].start, value(binary_value{}));
    for (const std::string bad : {"abc", "0x00", "zz", "00 ff"}) {
        SCOPED_TRACE(bad);
        expect_refused(
            document(variables(time_var + "\n" +
                               R"(<Binary name="b" valueReference="1" causality="input"><Start value=")" +
                               bad + R"("/></Binary>)")),
            6, "variable 'b': start='" + bad + "' is not hexadecimal bytes");
    }
}

TEST(fmi3_model_description, reads_float32_and_every_integer_width_exactly) {
    const auto md = parse_model_description_text(
        document(
            variables(
                time_var + "\n" +
                R"(<Float32 name="f" valueReference="1" causality="input" start="0.1" min="-1" max="3.4028235e38"/>
<Int8 name="i8" valueReference="2" causality="input" start="-128" max="127"/>
<UInt8 name="u8" valueReference="3" causality="input" start="255"/>
<Int16 name="i16" valueReference="4" causality="input" start="-32768"/>
<UInt16 name="u16" valueReference="5" causality="input" start="65535"/>
<UInt32 name="u32" valueReference="6" causality="input" start="4294967295"/>
<Int64 name="i64" valueReference="7" causality="input" start="-9223372036854775808"/>
<UInt64 name="u64" valueReference="8" causality="input" start="18446744073709551615" declaredType="Big"/>)"),
            R"(<CoSimulation modelIdentifier="m"/>
<TypeDefinitions><UInt64Type name="Big" min="9007199254740993"/></TypeDefinitions>)"),
        display);
    ASSERT_EQ(md.variables.size(), 9u);
    const auto& f = md.variables[1];
    EXPECT_EQ(f.type, var_type::real);
    EXPECT_EQ(f.number, number_type::float32);
    ASSERT_TRUE(f.start && std::holds_alternative<float>(*f.start));
    EXPECT_EQ(std::get<float>(*f.start), 0.1f); // the nearest float, not the double 0.1
    EXPECT_EQ(to_string(*f.start), "0.1");
    const std::vector<std::pair<number_type, value>> expected = {
        {number_type::int8, -128},
        {number_type::uint8, 255},
        {number_type::int16, -32768},
        {number_type::uint16, 65535},
        {number_type::uint32, std::int64_t{4294967295}},
        {number_type::int64, std::int64_t{INT64_MIN}},
        {number_type::uint64, std::uint64_t{UINT64_MAX}}};
    for (std::size_t k = 0; k < expected.size(); ++k) {
        const auto& v = md.variables[k + 2];
        SCOPED_TRACE(v.name);
        EXPECT_EQ(v.type, var_type::integer);
        EXPECT_EQ(v.number, expected[k].first);
        ASSERT_TRUE(v.start.has_value());
        EXPECT_EQ(*v.start, expected[k].second); // same alternative, same value: exact
    }
    EXPECT_EQ(to_string(*md.variables[8].start), "18446744073709551615");
    EXPECT_EQ(md.types.at(0).number, number_type::uint64);
}

TEST(fmi3_model_description, refuses_a_start_min_or_max_outside_the_types_range) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"(<Int8 name="v" valueReference="1" causality="input" start="128"/>)",
         "variable 'v': start='128' is outside the range of Int8 [-128, 127]"},
        {R"(<UInt8 name="v" valueReference="1" causality="input" start="-1"/>)",
         "variable 'v': start='-1' is outside the range of UInt8 [0, 255]"},
        {R"(<UInt16 name="v" valueReference="1" causality="input" start="0" max="65536"/>)",
         "variable 'v': max='65536' is outside the range of UInt16 [0, 65535]"},
        {R"(<UInt32 name="v" valueReference="1" causality="input" start="0" min="-1"/>)",
         "variable 'v': min='-1' is outside the range of UInt32 [0, 4294967295]"},
        {R"(<Int64 name="v" valueReference="1" causality="input" start="9223372036854775808"/>)",
         "variable 'v': start='9223372036854775808' is outside the range of Int64"},
        {R"(<UInt64 name="v" valueReference="1" causality="input" start="18446744073709551616"/>)",
         "variable 'v': start='18446744073709551616' is not an integer"},
        {R"(<Int16 name="v" valueReference="1" causality="input" start="1.5"/>)",
         "variable 'v': start='1.5' is not an integer"},
        {R"(<Float32 name="v" valueReference="1" causality="input" start="1e39"/>)",
         "variable 'v': start='1e39' is outside the range of Float32"},
    };
    for (const auto& [var, message] : cases) {
        SCOPED_TRACE(var);
        expect_refused(document(variables(time_var + "\n" + var)), 6, message);
    }
}

TEST(fmi3_model_description, declared_type_must_have_the_variables_width) {
    expect_refused(
        document(variables(time_var + "\n" +
                           R"(<Int16 name="v" valueReference="1" causality="local" declaredType="T"/>)"),
                 R"(<CoSimulation modelIdentifier="m"/>
<TypeDefinitions><Int8Type name="T"/></TypeDefinitions>)"),
        7, "variable 'v': declaredType 'T' is Int8, the variable is Int16");
}

TEST(fmi3_model_description, refuses_aliases) {
    expect_refused(document(variables(time_var + "\n" +
                                      R"(<Float64 name="a" valueReference="1" causality="local">
<Alias name="b"/>
</Float64>)")),
                   7, "<Alias> elements are not supported by flm-cosim yet");
}

TEST(fmi3_model_description, refuses_clocked_variables_and_states) {
    expect_refused(
        document(variables(time_var + "\n" +
                           R"(<Float64 name="a" valueReference="1" causality="local" clocks="7"/>)")),
        6, "variable 'a': clocked variables (event mode) are not supported by flm-cosim yet");
    expect_refused(
        document(variables(time_var + "\n" + R"(<Float64 name="a" valueReference="1" causality="local"/>)",
                           "<ModelStructure>\n<ClockedState valueReference=\"1\"/>\n</ModelStructure>")),
        9, "FMI 3.0 clocked states (<ClockedState>) are not supported by flm-cosim yet");
}

TEST(fmi3_model_description, refuses_type_definitions_of_refused_types) {
    expect_refused(document("<TypeDefinitions>\n<EnumerationType name=\"F\"/>\n</TypeDefinitions>\n" +
                            variables(time_var)),
                   5, "FMI 3.0 <EnumerationType> type definitions are not supported by flm-cosim yet");
}

TEST(fmi3_model_description, refuses_model_exchange_and_scheduled_execution_only) {
    // Pointed at the interface element (line 3), not at the root.
    expect_refused(document(variables(time_var), R"(<ModelExchange modelIdentifier="m"/>)"), 3,
                   "an FMI 3.0 Model Exchange FMU; flm-cosim imports FMI 3.0 Co-Simulation only");
    expect_refused(document(variables(time_var), R"(<ScheduledExecution modelIdentifier="m"/>)"), 3,
                   "an FMI 3.0 Scheduled Execution FMU (model partitions activated by clocks); flm-cosim "
                   "imports FMI 3.0 Co-Simulation only");
}

// The reader marks what is valid FMI 3.0 but not imported, so `check` tells it from a violation
// without matching message text (it once did: a reworded message would have become a violation).
TEST(fmi3_model_description, marks_features_it_does_not_import_apart_from_violations) {
    const auto marked = [](const std::string& text) {
        collecting_sink sink;
        read_model_description_text(text, display, sink);
        std::vector<std::string> ids;
        for (const auto& d : sink.all)
            if (d.not_imported)
                ids.emplace_back(d.rule_id());
        return ids;
    };
    EXPECT_EQ(marked(document(
                  variables(time_var + "\n<Clock name=\"v\" valueReference=\"1\" causality=\"local\"/>"))),
              std::vector<std::string>{"MD-002"});
    EXPECT_EQ(marked(document(variables(time_var), R"(<ModelExchange modelIdentifier="m"/>)")),
              std::vector<std::string>{"MD-006"});
    // Violations are not marked: no CoSimulation at all, an unknown value reference.
    EXPECT_TRUE(marked(document(variables(time_var), "")).empty());
    EXPECT_TRUE(marked(document(variables(
                           time_var, "<ModelStructure><Output valueReference=\"99\"/></ModelStructure>")))
                    .empty());
}

TEST(fmi3_model_description, requires_the_instantiation_token) {
    expect_refused(document(variables(time_var), R"(<CoSimulation modelIdentifier="m"/>)",
                            R"(fmiVersion="3.0" modelName="m" guid="{g}")"),
                   2, "lacks the required attribute 'instantiationToken'");
}

TEST(fmi3_model_description, refuses_shared_value_references) {
    expect_refused(
        document(variables(time_var + "\n" + R"(<Float64 name="a" valueReference="1" causality="local"/>
<Int32 name="b" valueReference="1" causality="local"/>)")),
        7, "variable 'b' has the valueReference 1 of 'a' (FMI 3.0 value references are unique)");
}

TEST(fmi3_model_description, refuses_unknown_value_references_in_model_structure) {
    expect_refused(
        document(variables(time_var + "\n" + R"(<Float64 name="y" valueReference="1" causality="output"/>)",
                           "<ModelStructure>\n<Output valueReference=\"9\"/>\n</ModelStructure>")),
        9, "valueReference 9 is not a variable's");
    expect_refused(
        document(variables(
            time_var + "\n" + R"(<Float64 name="y" valueReference="1" causality="output"/>)",
            "<ModelStructure>\n<Output valueReference=\"1\" dependencies=\"0 5\"/>\n</ModelStructure>")),
        9, "dependency: valueReference 5 is not a variable's");
}

TEST(fmi3_model_description, fmi2_elements_are_not_fmi3_ones) {
    expect_refused(
        document("<ModelVariables>\n<ScalarVariable name=\"x\" "
                 "valueReference=\"1\"><Real/></ScalarVariable>\n</ModelVariables>\n<ModelStructure/>"),
        5, "unexpected <ScalarVariable> in <ModelVariables>");
}

TEST(fmi3_model_description, check_reads_fmi3_as_one_version_finding) {
    // `check` has FMI 2.0 rules only: one MD-002 finding and nothing else read.
    collecting_sink sink;
    reader_options fmi2_only;
    fmi2_only.fmi3 = false;
    const auto md = read_model_description_text(good, display, sink, fmi2_only);
    ASSERT_EQ(sink.all.size(), 1u);
    EXPECT_EQ(std::string(sink.all[0].violated->id), "MD-002");
    EXPECT_EQ(sink.all[0].message, "fmiVersion is '3.0', not '2.0'");
    EXPECT_TRUE(md.is_fmi3());
    EXPECT_TRUE(md.variables.empty());
}

TEST(fmi3_model_description, other_versions_are_still_refused) {
    expect_refused(document(variables(time_var), R"(<CoSimulation modelIdentifier="m"/>)",
                            R"(fmiVersion="4.0" modelName="m" instantiationToken="{t}")"),
                   2, "fmiVersion is '4.0', not '2.0' or '3.0'");
}

// Arrays: one entry per element, named a[i] / a[i,j] (1-based, row-major), sharing the array's
// value reference; `element` is the 0-based row-major index.
std::vector<std::string> names_of(const model_description& md) {
    std::vector<std::string> out;
    for (const auto& v : md.variables)
        out.push_back(v.name);
    return out;
}

TEST(fmi3_arrays, an_array_is_one_entry_per_element_row_major) {
    const auto md = parse_model_description_text(
        document(variables(time_var + "\n" +
                           R"(<Float64 name="u" valueReference="1" causality="input" start="1 2.5 -3">
<Dimension start="3"/>
</Float64>
<Int32 name="m" valueReference="2" causality="parameter" variability="fixed" start="11 12 13 21 22 23">
<Dimension start="2"/><Dimension start="3"/>
</Int32>
<Float64 name="x" valueReference="3" causality="local"/>)")),
        display);
    EXPECT_EQ(names_of(md), (std::vector<std::string>{"time", "u[1]", "u[2]", "u[3]", "m[1,1]", "m[1,2]",
                                                      "m[1,3]", "m[2,1]", "m[2,2]", "m[2,3]", "x"}));
    for (std::size_t k = 0; k < 3; ++k) {
        const auto& e = md.variables[1 + k];
        EXPECT_EQ(e.vr, 1u);
        EXPECT_EQ(e.element, k);
        EXPECT_EQ(e.dimensions, (std::vector<std::uint64_t>{3}));
        EXPECT_EQ(e.causality_, causality::input);
        EXPECT_EQ(e.alias_of, 2 + k); // each element is its own variable, no alias of another
        EXPECT_EQ(md.aliases(2 + k), (std::vector<std::size_t>{2 + k}));
    }
    EXPECT_EQ(std::get<double>(*md.find("u[2]")->start), 2.5);
    EXPECT_EQ(std::get<double>(*md.find("u[3]")->start), -3.0);
    const auto* m23 = md.find("m[2,3]");
    ASSERT_NE(m23, nullptr);
    EXPECT_EQ(m23->element, 5u);
    EXPECT_EQ(m23->dimensions, (std::vector<std::uint64_t>{2, 3}));
    EXPECT_EQ(m23->array_size(), 6u);
    EXPECT_EQ(std::get<int>(*m23->start), 23);
    EXPECT_EQ(std::get<int>(*md.find("m[1,2]")->start), 12);
    EXPECT_TRUE(md.find("x")->dimensions.empty());
    EXPECT_EQ(md.find("u"), nullptr); // the array itself is no variable of the master
}

TEST(fmi3_arrays, every_type_reads_its_start_values) {
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
            R"(<Float32 name="f" valueReference="1" causality="parameter" variability="fixed" start="0.1 1e-45"><Dimension start="2"/></Float32>
<Int8 name="i8" valueReference="2" causality="parameter" variability="fixed" start="-128 127"><Dimension start="2"/></Int8>
<UInt64 name="u64" valueReference="3" causality="parameter" variability="fixed" start="18446744073709551615 0"><Dimension start="2"/></UInt64>
<Boolean name="b" valueReference="4" causality="parameter" variability="fixed" start="true false"><Dimension start="2"/></Boolean>
<String name="s" valueReference="5" causality="parameter" variability="fixed"><Dimension start="2"/><Start value="a b"/><Start value=""/></String>
<Binary name="h" valueReference="6" causality="parameter" variability="fixed"><Dimension start="2"/><Start value="00FF"/><Start value=""/></Binary>
<Int16 name="one" valueReference="7" causality="parameter" variability="fixed" start="-7"><Dimension start="3"/></Int16>)")),
        display);
    EXPECT_EQ(std::get<float>(*md.find("f[1]")->start), 0.1f);
    EXPECT_EQ(std::get<float>(*md.find("f[2]")->start), 1e-45f);
    EXPECT_EQ(std::get<int>(*md.find("i8[1]")->start), -128);
    EXPECT_EQ(md.find("i8[2]")->number, number_type::int8);
    EXPECT_EQ(std::get<std::uint64_t>(*md.find("u64[1]")->start), UINT64_MAX);
    EXPECT_EQ(std::get<bool>(*md.find("b[1]")->start), true);
    EXPECT_EQ(std::get<bool>(*md.find("b[2]")->start), false);
    EXPECT_EQ(std::get<std::string>(*md.find("s[1]")->start), "a b"); // one <Start> per element
    EXPECT_EQ(std::get<std::string>(*md.find("s[2]")->start), "");
    EXPECT_EQ(std::get<binary_value>(*md.find("h[1]")->start), (binary_value{0x00, 0xff}));
    EXPECT_TRUE(std::get<binary_value>(*md.find("h[2]")->start).empty());
    for (const char* name : {"one[1]", "one[2]", "one[3]"}) // one start value for every element
        EXPECT_EQ(std::get<int>(*md.find(name)->start), -7) << name;
}

TEST(fmi3_arrays, a_start_value_count_other_than_one_or_the_size_is_refused) {
    expect_refused(document(variables(time_var + "\n" +
                                      R"(<Float64 name="u" valueReference="1" causality="input" start="1 2">
<Dimension start="3"/>
</Float64>)")),
                   6, "variable 'u': 2 start values for 3 array elements");
    expect_refused(
        document(variables(time_var + "\n" +
                           R"(<String name="s" valueReference="1" causality="parameter" variability="fixed">
<Dimension start="3"/><Start value="a"/><Start value="b"/>
</String>)")),
        6, "variable 's': 2 start values for 3 array elements");
    expect_refused(document(variables(time_var + "\n" +
                                      R"(<Int8 name="i" valueReference="1" causality="input" start="1 200">
<Dimension start="2"/>
</Int8>)")),
                   6, "variable 'i': start value 2 '200' is outside the range of Int8 [-128, 127]");
}

TEST(fmi3_arrays, a_dimension_is_a_size_or_a_uint64_structural_parameter) {
    const std::string n_param =
        R"(<UInt64 name="n" valueReference="9" causality="structuralParameter" variability="tunable" start="4"/>)";
    // The parameter may follow the array it sizes.
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
            R"(<Float64 name="v" valueReference="1" causality="output"><Dimension valueReference="9"/></Float64>)" +
            "\n" + n_param)),
        display);
    EXPECT_EQ(names_of(md), (std::vector<std::string>{"time", "v[1]", "v[2]", "v[3]", "v[4]", "n"}));
    const auto* n = md.find("n");
    ASSERT_NE(n, nullptr);
    EXPECT_TRUE(n->structural);
    EXPECT_EQ(n->causality_, causality::parameter);
    EXPECT_EQ(std::get<std::uint64_t>(*n->start), 4u);

    const std::string array = R"(<Float64 name="v" valueReference="1" causality="output">
<Dimension valueReference="%"/>
</Float64>)";
    auto with = [&](const std::string& vr, const std::string& other) {
        std::string a = array;
        a.replace(a.find('%'), 1, vr);
        return document(variables(time_var + "\n" + a + "\n" + other));
    };
    expect_refused(
        with("8",
             R"(<UInt64 name="p" valueReference="8" causality="parameter" variability="fixed" start="2"/>)"),
        7,
        "variable 'v': <Dimension valueReference='8'> names 'p', a UInt64 variable that is not a structural "
        "parameter; a dimension is the value of a UInt64 structural parameter");
    expect_refused(
        with(
            "8",
            R"(<Int32 name="p" valueReference="8" causality="structuralParameter" variability="fixed" start="2"/>)"),
        7, "names 'p', a Int32 structural parameter");
    expect_refused(with("7", n_param), 7,
                   "variable 'v': <Dimension valueReference='7'> is no variable's value reference");
    expect_refused(document(variables(time_var + "\n" +
                                      R"(<Float64 name="v" valueReference="1" causality="local">
<Dimension start="2" valueReference="9"/>
</Float64>)" + "\n" + n_param)),
                   7, "variable 'v': a <Dimension> needs either start or valueReference");
    expect_refused(document(variables(time_var + "\n" +
                                      R"(<Float64 name="v" valueReference="1" causality="local">
<Dimension start="0"/>
</Float64>)")),
                   7,
                   "FMI 3.0 variable 'v': arrays without elements (a dimension of size 0) are not supported");
}

TEST(fmi3_arrays, an_array_output_is_an_output_per_element_with_the_arrays_dependencies) {
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
                R"(<Float64 name="u" valueReference="1" causality="input" start="0"><Dimension start="2"/></Float64>
<Float64 name="w" valueReference="2" causality="input" start="0"/>
<Float64 name="y" valueReference="3" causality="output"><Dimension start="3"/></Float64>
<Float64 name="z" valueReference="4" causality="output"/>)",
            R"(<ModelStructure>
<Output valueReference="3" dependencies="1"/>
<Output valueReference="4" dependencies="2"/>
</ModelStructure>)")),
        display);
    // time u[1] u[2] w y[1] y[2] y[3] z: 1-based indices 1..8.
    ASSERT_EQ(md.outputs.size(), 4u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(md.outputs[k].index, 5 + k);
        EXPECT_EQ(md.outputs[k].dependencies, (std::vector<std::size_t>{2, 3}));
        EXPECT_TRUE(md.output_depends_on(5 + k, 3));
        EXPECT_FALSE(md.output_depends_on(5 + k, 4));
    }
    EXPECT_EQ(md.outputs[3].index, 8u);
    EXPECT_FALSE(md.output_depends_on(8, 2));
}

TEST(fmi3_arrays, an_array_of_derivatives_pairs_element_with_element) {
    const auto md = parse_model_description_text(
        document(variables(
            time_var + "\n" +
            R"(<Float64 name="x" valueReference="1" causality="local"><Dimension start="2"/></Float64>
<Float64 name="dx" valueReference="2" causality="local" derivative="1"><Dimension start="2"/></Float64>)")),
        display);
    // time x[1] x[2] dx[1] dx[2]: 1-based indices 1..5.
    EXPECT_EQ(md.find("dx[1]")->derivative_of, std::optional<std::size_t>(2));
    EXPECT_EQ(md.find("dx[2]")->derivative_of, std::optional<std::size_t>(3));
}

TEST(fmi3_arrays, the_element_count_is_bounded) {
    collecting_sink sink;
    reader_options small;
    small.limits.max_array_elements = 100;
    (void)read_model_description_text(
        document(variables(
            time_var + "\n" +
            R"(<Float64 name="big" valueReference="1" causality="local"><Dimension start="4294967296"/><Dimension start="4294967296"/></Float64>)")),
        display, sink, small);
    bool limit = false;
    for (const auto& d : sink.all)
        limit = limit || (std::string(d.violated->id) == "MD-001" && d.fatal &&
                          d.message.find("array elements in all (the reader's limit)") != std::string::npos);
    EXPECT_TRUE(limit);
}

} // namespace
