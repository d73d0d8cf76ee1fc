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
    ASSERT_EQ(sf.components[1].parameters.size(), 2u);
    EXPECT_EQ(sf.components[1].parameters[0].variable, "k");
    EXPECT_EQ(sf.components[1].parameters[1].type, "Enumeration");
    ASSERT_EQ(sf.connections.size(), 2u);
    EXPECT_EQ(sf.connections[1].start.str(), "gain.y");
    EXPECT_EQ(sf.stop_time, 1.0);
    EXPECT_EQ(sf.step_size, 0.1);
    // One notice per ignored kind, even though ElementGeometry appears twice.
    std::size_t geometry = 0;
    for (const auto& n : sf.notices)
        geometry += n.find("ElementGeometry") != std::string::npos ? 1 : 0;
    EXPECT_EQ(geometry, 1u);
    bool units = false, other = false;
    for (const auto& n : sf.notices) {
        units |= n.find("ssd:Units") != std::string::npos;
        other |= n.find("com.example.other") != std::string::npos;
    }
    EXPECT_TRUE(units);
    EXPECT_TRUE(other);
}

TEST(ssp_reader, reads_the_fixture_ssp) {
    const auto sf = read_system_file(fixture("feedback.ssp"));
    ASSERT_EQ(sf.components.size(), 2u);
    EXPECT_TRUE(fs::exists(sf.components[0].path));
    EXPECT_EQ(sf.components[0].path.parent_path().filename(), "resources");
}

class ssd_errors : public ::testing::Test {
protected:
    temp_dir dir_{"flm-ssd-test-"};
    void expect_error(const std::string& system_body, long line, const std::string& fragment,
                      const std::string& root_extra = "") {
        const std::string text = "<?xml version=\"1.0\"?>\n"
                                 "<ssd:SystemStructureDescription version=\"1.0\" name=\"s\" "
                                 "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "
                                 "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\">\n"
                                 "<ssd:System name=\"s\">\n" +
                                 system_body + "\n</ssd:System>\n" + root_extra +
                                 "</ssd:SystemStructureDescription>\n";
        const fs::path p = dir_.path() / "s.ssd";
        write_file(p, text);
        try {
            read_system_file(p);
            FAIL() << "accepted " << system_body;
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_system);
            const std::string msg = e.what();
            EXPECT_NE(msg.find(p.string() + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << "'" << fragment << "' not in " << msg;
        }
    }
};

TEST_F(ssd_errors, nested_system) {
    expect_error("<ssd:Elements>\n<ssd:System name=\"inner\"/></ssd:Elements>", 5,
                 "<ssd:System> (nested systems)");
}

TEST_F(ssd_errors, signal_dictionaries) {
    expect_error("<ssd:SignalDictionaries/>", 4, "signal dictionaries");
}

TEST_F(ssd_errors, binding_with_source) {
    expect_error(
        "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"><ssd:ParameterBindings>\n"
        "<ssd:ParameterBinding source=\"p.ssv\"/></ssd:ParameterBindings></ssd:Component></ssd:Elements>",
        5, "'source'");
}

TEST_F(ssd_errors, parameter_mapping) {
    expect_error(
        "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"><ssd:ParameterBindings>"
        "<ssd:ParameterBinding>\n<ssd:ParameterMapping/></ssd:ParameterBinding></ssd:ParameterBindings>"
        "</ssd:Component></ssd:Elements>",
        5, "parameter mapping");
}

TEST_F(ssd_errors, connection_transformation) {
    expect_error(
        "<ssd:Connections><ssd:Connection startElement=\"a\" startConnector=\"y\" endElement=\"b\" "
        "endConnector=\"u\">\n<ssc:LinearTransformation factor=\"2\"/></ssd:Connection></ssd:Connections>",
        5, "connection transformations");
}

TEST_F(ssd_errors, missing_required_attribute) {
    expect_error("<ssd:Elements>\n\n<ssd:Component name=\"a\"/></ssd:Elements>", 6, "'source'");
}

TEST_F(ssd_errors, absolute_source) {
    expect_error("<ssd:Elements>\n<ssd:Component name=\"a\" source=\"/etc/a.fmu\"/></ssd:Elements>", 5,
                 "absolute");
}

TEST_F(ssd_errors, doctype) {
    const fs::path p = dir_.path() / "d.ssd";
    write_file(p, "<?xml version=\"1.0\"?>\n<!DOCTYPE s SYSTEM \"http://evil/x.dtd\">\n<s/>");
    EXPECT_THROW(read_system_file(p), error);
}

} // namespace
