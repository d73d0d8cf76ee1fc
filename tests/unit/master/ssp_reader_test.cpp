#include <sys/stat.h>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/ssp_reader.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

TEST(ssp_reader, reads_the_fixture_ssd) {
    const auto sf = read_system_file(fixture("feedback.ssd"));
    EXPECT_EQ(sf.name, "feedback");
    ASSERT_EQ(sf.components.size(), 2u);
    EXPECT_EQ(sf.components[0].path, fixture("foreign_integrator.fmu"));
    ASSERT_EQ(sf.components[1].bindings.size(), 1u);
    const auto& params = sf.components[1].bindings[0].parameters;
    ASSERT_EQ(params.size(), 2u);
    EXPECT_EQ(params[0].variable, "k");
    EXPECT_EQ(params[1].type, "Enumeration");
    ASSERT_EQ(sf.connections.size(), 2u);
    EXPECT_EQ(sf.connections[1].start.str(), "gain.y");
    EXPECT_EQ(sf.stop_time, 1.0);
    EXPECT_EQ(sf.step_size, 0.1);
    // One notice per ignored kind, even though ElementGeometry appears twice.
    std::size_t geometry = 0;
    for (const auto& n : sf.notices)
        geometry += n.find("ElementGeometry") != std::string::npos ? 1 : 0;
    EXPECT_EQ(geometry, 1u);
    bool other = false;
    for (const auto& n : sf.notices)
        other |= n.find("com.example.other") != std::string::npos;
    EXPECT_TRUE(other);
    // ssd:Units are read now (for unit conversions), not ignored.
    ASSERT_EQ(sf.units.size(), 1u);
    EXPECT_EQ(sf.units[0].name, "V");
    EXPECT_EQ(sf.units[0].exponents, (std::array<int, 8>{1, 2, -3, -1, 0, 0, 0, 0}));
}

TEST(ssp_reader, reads_the_fixture_ssp) {
    const auto sf = read_system_file(fixture("feedback.ssp"));
    ASSERT_EQ(sf.components.size(), 2u);
    EXPECT_TRUE(fs::exists(sf.components[0].path));
    EXPECT_EQ(sf.components[0].path.parent_path().filename(), "resources");
}

TEST(ssp_reader, reads_nested_systems_flattened) {
    const auto sf = read_system_file(fixture("nested.ssd"));
    ASSERT_EQ(sf.components.size(), 2u);
    EXPECT_EQ(sf.components[0].name, "integrator");
    EXPECT_EQ(sf.components[1].name, "loop.gain");
    EXPECT_EQ(sf.components[1].system, "loop");
    ASSERT_EQ(sf.systems.size(), 2u);
    EXPECT_EQ(sf.systems[0].name, "");
    EXPECT_EQ(sf.systems[1].name, "loop");
    EXPECT_EQ(sf.systems[1].depth, 1u);
    ASSERT_EQ(sf.systems[1].connectors.size(), 2u);
    EXPECT_EQ(sf.systems[1].connectors[0].kind, "input");
    ASSERT_EQ(sf.systems[1].bindings.size(), 1u);
    EXPECT_EQ(sf.systems[1].bindings[0].parameters[0].variable, "gain.k");
    // Inside "loop": its own connector "in" is the endpoint (loop, in), as it is from outside.
    ASSERT_EQ(sf.connections.size(), 4u);
    EXPECT_EQ(sf.connections[0].system, "loop");
    EXPECT_EQ(sf.connections[0].start.str(), "loop.in");
    EXPECT_EQ(sf.connections[0].end.str(), "loop.gain.u");
    EXPECT_EQ(sf.connections[2].start.str(), "integrator.x");
    EXPECT_EQ(sf.connections[2].end.str(), "loop.in");
    EXPECT_FALSE(sf.step_size);
    EXPECT_EQ(sf.osp_step_size, 0.1);
}

TEST(ssp_reader, reads_parameter_files_mappings_units_and_transformations) {
    const auto sf = read_system_file(fixture("units.ssd"));
    ASSERT_EQ(sf.components.size(), 2u);
    const auto& src = sf.components[0];
    ASSERT_EQ(src.bindings.size(), 2u);
    EXPECT_EQ(src.bindings[0].source, "src_inputs.ssv");
    ASSERT_EQ(src.bindings[0].parameters.size(), 5u);
    EXPECT_EQ(src.bindings[0].parameters[0].variable, "d_in");
    EXPECT_EQ(src.bindings[0].parameters[0].text, "30");
    EXPECT_NE(src.bindings[0].parameters[0].file.find("src_inputs.ssv"), std::string::npos);
    // The mapping renamed "angle" of src_override.ssv.
    ASSERT_EQ(src.bindings[1].parameters.size(), 1u);
    EXPECT_EQ(src.bindings[1].parameters[0].variable, "d_in");
    EXPECT_EQ(src.bindings[1].parameters[0].text, "90");
    EXPECT_EQ(src.connectors[0].unit, "deg");
    // The system's binding with prefix "dst.".
    ASSERT_EQ(sf.systems[0].bindings.size(), 1u);
    EXPECT_EQ(sf.systems[0].bindings[0].parameters[0].variable, "dst.p_int");
    EXPECT_EQ(sf.systems[0].bindings[0].parameters[2].unit, "rad");
    ASSERT_EQ(sf.connections.size(), 5u);
    EXPECT_TRUE(sf.connections[2].suppress_unit_conversion);
    EXPECT_EQ(sf.connections[2].transformation.type, ssp_transformation::kind::linear);
    EXPECT_EQ(sf.connections[2].transformation.factor, 2.0);
    EXPECT_EQ(sf.connections[2].transformation.offset, 1.0);
    EXPECT_EQ(sf.connections[3].transformation.booleans,
              (std::vector<std::pair<bool, bool>>{{false, true}, {true, false}}));
    EXPECT_EQ(sf.connections[4].transformation.integers, (std::vector<std::pair<int, int>>{{3, 7}}));
    ASSERT_EQ(sf.units.size(), 2u);
    EXPECT_EQ(sf.units[1].factor, 0.017453292519943295);
}

TEST(ssp_reader, inside_an_ssp_files_are_named_within_it) {
    const auto sf = read_system_file(fixture("units.ssp"));
    ASSERT_EQ(sf.components.size(), 2u);
    EXPECT_EQ(sf.components[0].display, fixture("units.ssp").string() + ":resources/passthrough.fmu");
    EXPECT_EQ(sf.components[0].bindings[0].parameters[0].file,
              fixture("units.ssp").string() + ":resources/src_inputs.ssv");
    // A message naming the extracted (temporary, soon deleted) path names the .ssp instead.
    const std::string msg = sf.with_display_names(sf.components[0].path.string() + ": bad zip");
    EXPECT_EQ(msg, fixture("units.ssp").string() + ":resources/passthrough.fmu: bad zip");
}

class ssd_errors : public ::testing::Test {
protected:
    temp_dir dir_{"flm-ssd-test-"};
    fs::path write_ssd(const std::string& system_body, const std::string& root_extra = "") {
        const std::string text = "<?xml version=\"1.0\"?>\n"
                                 "<ssd:SystemStructureDescription version=\"1.0\" name=\"s\" "
                                 "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "
                                 "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" "
                                 "xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" "
                                 "xmlns:ssm=\"http://ssp-standard.org/SSP1/SystemStructureParameterMapping\" "
                                 "xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n"
                                 "<ssd:System name=\"s\">\n" +
                                 system_body + "\n</ssd:System>\n" + root_extra +
                                 "</ssd:SystemStructureDescription>\n";
        const fs::path p = dir_.path() / "s.ssd";
        write_file(p, text);
        return p;
    }
    // The error names `file` (default: the .ssd) and `line`, and contains `fragment`.
    void expect_error(const std::string& system_body, long line, const std::string& fragment,
                      const std::string& root_extra = "", const std::string& file = "") {
        const fs::path p = write_ssd(system_body, root_extra);
        try {
            read_system_file(p);
            FAIL() << "accepted " << system_body;
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_system);
            const std::string msg = e.what();
            const std::string where = (file.empty() ? p.string() : (dir_.path() / file).string()) + ":" +
                                      std::to_string(line) + ":";
            EXPECT_NE(msg.find(where), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << "'" << fragment << "' not in " << msg;
        }
    }
    static std::string component_with_binding(const std::string& binding) {
        return "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"><ssd:ParameterBindings>\n" +
               binding + "</ssd:ParameterBindings></ssd:Component></ssd:Elements>";
    }
    static std::string connection_with(const std::string& inner) {
        return "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"/><ssd:Component name=\"b\" "
               "source=\"b.fmu\"/></ssd:Elements><ssd:Connections><ssd:Connection startElement=\"a\" "
               "startConnector=\"y\" endElement=\"b\" endConnector=\"u\">\n" +
               inner + "</ssd:Connection></ssd:Connections>";
    }
};

TEST_F(ssd_errors, signal_dictionaries) {
    expect_error("<ssd:SignalDictionaries/>", 4, "signal dictionaries");
}

TEST_F(ssd_errors, transformations_other_than_linear_boolean_and_integer_are_refused_by_name) {
    expect_error(connection_with("<ssc:EnumerationMappingTransformation><ssc:MapEntry source=\"a\" "
                                 "target=\"b\"/></ssc:EnumerationMappingTransformation>"),
                 5,
                 "<ssc:EnumerationMappingTransformation> (enumeration mapping transformations) is outside");
    expect_error(connection_with("<ssc:PolynomialTransformation/>"), 5,
                 "<ssc:PolynomialTransformation> (an unknown connection transformation) is outside");
    expect_error(connection_with("<ssc:LinearTransformation factor=\"2\"/>\n<ssc:LinearTransformation/>"), 6,
                 "at most one transformation");
    expect_error(connection_with("<ssc:IntegerMappingTransformation/>"), 5, "has no <ssc:MapEntry>");
    expect_error(connection_with("<ssc:BooleanMappingTransformation><ssc:MapEntry source=\"maybe\" "
                                 "target=\"true\"/></ssc:BooleanMappingTransformation>"),
                 5, "'source' is not a boolean");
    expect_error(connection_with("<ssc:LinearTransformation factor=\"x\"/>"), 5, "'factor' is not a finite");
}

TEST_F(ssd_errors, connections_name_elements_of_their_system) {
    expect_error(
        "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"/></ssd:Elements><ssd:Connections>\n"
        "<ssd:Connection startElement=\"a\" startConnector=\"y\" endElement=\"zz\" endConnector=\"u\"/>"
        "</ssd:Connections>",
        5, "endElement 'zz' is no element of system 's'");
}

TEST_F(ssd_errors, element_names_are_unique_and_undotted) {
    expect_error("<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"/>\n<ssd:System name=\"a\"/>"
                 "</ssd:Elements>",
                 5, "duplicate element name 'a'");
    expect_error("<ssd:Elements>\n<ssd:Component name=\"a.b\" source=\"a.fmu\"/></ssd:Elements>", 5,
                 "contains '.'");
}

TEST_F(ssd_errors, parameter_files_and_mappings) {
    // A missing .ssv, a folder and a FIFO in its place each get their own message.
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\"/>"), 5,
                 "parameter source 'p.ssv': " + (dir_.path() / "p.ssv").string() + ": no such file");
    fs::create_directory(dir_.path() / "p.ssv");
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\"/>"), 5,
                 "p.ssv: is a folder, not a parameter set file (.ssv)");
    fs::remove(dir_.path() / "p.ssv");
    ASSERT_EQ(::mkfifo((dir_.path() / "p.ssv").c_str(), 0600), 0);
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\"/>"), 5,
                 "p.ssv: is a FIFO (named pipe), not a parameter set file (.ssv)");
    fs::remove(dir_.path() / "p.ssv");
    // An .ssv's own errors name it and its line.
    write_file(dir_.path() / "p.ssv",
               "<ssv:ParameterSet version=\"1.0\" name=\"p\" "
               "xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\">\n"
               "<ssv:Parameters><ssv:Parameter name=\"x\">\n<ssv:Binary value=\"00\"/></ssv:Parameter>"
               "</ssv:Parameters></ssv:ParameterSet>");
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\"/>"), 3,
                 "binary parameter values", "", "p.ssv");
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\">\n<ssd:ParameterValues/>"
                                        "</ssd:ParameterBinding>"),
                 6, "may not also give <ssd:ParameterValues>");
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"p.ssv\" sourceBase=\"component\"/>"),
                 5, "sourceBase=\"component\"");
    expect_error(component_with_binding("<ssd:ParameterBinding source=\"http://x/p.ssv\"/>"), 5, "is a URI");
    // A mapping that transforms values is outside the subset; one that renames is read.
    expect_error(
        component_with_binding("<ssd:ParameterBinding><ssd:ParameterMapping><ssm:ParameterMapping "
                               "version=\"1.0\"><ssm:MappingEntry source=\"a\" target=\"b\">\n"
                               "<ssc:LinearTransformation factor=\"2\"/></ssm:MappingEntry>"
                               "</ssm:ParameterMapping></ssd:ParameterMapping></ssd:ParameterBinding>"),
        6, "only mappings that rename are supported");
}

TEST_F(ssd_errors, osp_annotations) {
    const std::string experiment = "<ssd:DefaultExperiment><ssd:Annotations><ssc:Annotation "
                                   "type=\"com.opensimulationplatform\"><osp:Algorithm>\n";
    expect_error("", 7, "<osp:VariableStepAlgorithm> (an OSP co-simulation algorithm other than",
                 experiment +
                     "<osp:VariableStepAlgorithm/></osp:Algorithm></ssc:Annotation></ssd:Annotations>"
                     "</ssd:DefaultExperiment>\n");
    expect_error("", 7, "baseStepSize must be positive",
                 experiment + "<osp:FixedStepAlgorithm baseStepSize=\"-1\"/></osp:Algorithm></ssc:Annotation>"
                              "</ssd:Annotations></ssd:DefaultExperiment>\n");
    // A component's step size hint is read (choose_step decides whether it can be honoured).
    const auto p =
        write_ssd("<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"><ssd:Annotations>"
                  "<ssc:Annotation type=\"com.opensimulationplatform\"><osp:StepSizeHint value=\"0.05\"/>"
                  "</ssc:Annotation></ssd:Annotations></ssd:Component></ssd:Elements>");
    EXPECT_EQ(read_system_file(p).components.at(0).osp_step_size_hint, 0.05);
}

TEST_F(ssd_errors, missing_required_attribute) {
    expect_error("<ssd:Elements>\n\n<ssd:Component name=\"a\"/></ssd:Elements>", 6, "'source'");
}

TEST_F(ssd_errors, absolute_source) {
    expect_error("<ssd:Elements>\n<ssd:Component name=\"a\" source=\"/etc/a.fmu\"/></ssd:Elements>", 5,
                 "absolute");
}

TEST_F(ssd_errors, nesting_is_bounded) {
    std::string body;
    for (int i = 0; i < 40; ++i)
        body += "<ssd:Elements><ssd:System name=\"s" + std::to_string(i) + "\">";
    for (int i = 0; i < 40; ++i)
        body += "</ssd:System></ssd:Elements>";
    expect_error(body, 4, "nested more than 32 levels");
}

TEST_F(ssd_errors, doctype) {
    const fs::path p = dir_.path() / "d.ssd";
    write_file(p, "<?xml version=\"1.0\"?>\n<!DOCTYPE s SYSTEM \"http://evil/x.dtd\">\n<s/>");
    EXPECT_THROW(read_system_file(p), error);
}

TEST_F(ssd_errors, system_files_that_are_not_regular_files) {
    const fs::path folder = dir_.path() / "f.ssd";
    fs::create_directory(folder);
    try {
        read_system_file(folder);
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_system);
        EXPECT_NE(std::string(e.what()).find("f.ssd: is a folder, not a system file"), std::string::npos)
            << e.what();
    }
    const fs::path fifo = dir_.path() / "q.ssp";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    try {
        read_system_file(fifo); // must not block waiting for a writer
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("q.ssp: is a FIFO (named pipe)"), std::string::npos) << e.what();
    }
    try {
        read_system_file(dir_.path() / "none.ssd");
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("none.ssd: no such file"), std::string::npos) << e.what();
    }
}

} // namespace
