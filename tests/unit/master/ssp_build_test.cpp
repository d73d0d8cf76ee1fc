// build_system: nested systems flattened, connections through system connectors, unit conversions
// and transformations composed, parameter precedence. FMUs are mock model descriptions; the .ssd
// files are written here.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/ssp_reader.hpp"
#include "mock_slave.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

unit_definition fmi_unit(const std::string& name, const std::map<std::string, double>& base) {
    return {name, base};
}

// "sensor": outputs angle (deg), temp (degC), len (m), n (Integer), flag (Boolean); "actuator":
// inputs angle (rad), temp (K), n (Integer), flag (Boolean), raw (no unit), and parameters p (rad),
// q (Integer), all feedthrough-free.
std::shared_ptr<model_description> sensor() {
    auto md = mock_description("sensor", {{"angle", causality::output, std::vector<std::size_t>{}},
                                          {"temp", causality::output, std::vector<std::size_t>{}},
                                          {"len", causality::output, std::vector<std::size_t>{}},
                                          {"n", causality::output, std::vector<std::size_t>{}},
                                          {"flag", causality::output, std::vector<std::size_t>{}},
                                          {"plain", causality::output, std::vector<std::size_t>{}}});
    md->variables[0].unit = "deg";
    md->variables[1].unit = "degC";
    md->variables[2].unit = "m";
    md->variables[3].type = var_type::integer;
    md->variables[4].type = var_type::boolean;
    md->units = {fmi_unit("deg", {{"rad", 1}, {"factor", std::numbers::pi / 180}}),
                 fmi_unit("degC", {{"K", 1}, {"offset", 273.15}}), fmi_unit("m", {{"m", 1}})};
    return md;
}

std::shared_ptr<model_description> actuator() {
    auto md = mock_description("actuator", {{"angle", causality::input, {}},
                                            {"temp", causality::input, {}},
                                            {"n", causality::input, {}},
                                            {"flag", causality::input, {}},
                                            {"raw", causality::input, {}},
                                            {"p", causality::parameter, {}},
                                            {"q", causality::parameter, {}},
                                            {"speed", causality::input, {}}});
    md->variables[0].unit = "rad";
    md->variables[1].unit = "K";
    md->variables[2].type = var_type::integer;
    md->variables[2].start = 0;
    md->variables[3].type = var_type::boolean;
    md->variables[3].start = false;
    md->variables[5].unit = "rad";
    md->variables[6].type = var_type::integer;
    md->variables[6].start = 0;
    md->variables[7].unit = "m/s";
    md->units = {fmi_unit("rad", {{"rad", 1}}), fmi_unit("K", {{"K", 1}}),
                 fmi_unit("m/s", {{"m", 1}, {"s", -1}})};
    return md;
}

class build : public ::testing::Test {
protected:
    temp_dir dir_{"flm-build-test-"};
    std::vector<std::string> notices_;

    static std::string component(const std::string& name, const std::string& fmu,
                                 const std::string& inner = "") {
        return "<ssd:Component name=\"" + name + "\" source=\"" + fmu + ".fmu\">" + inner +
               "</ssd:Component>\n";
    }
    static std::string connection(const std::string& a, const std::string& ac, const std::string& b,
                                  const std::string& bc, const std::string& inner = "",
                                  const std::string& attrs = "") {
        std::string s = "<ssd:Connection";
        if (!a.empty())
            s += " startElement=\"" + a + "\"";
        s += " startConnector=\"" + ac + "\"";
        if (!b.empty())
            s += " endElement=\"" + b + "\"";
        s += " endConnector=\"" + bc + "\"" + attrs + ">" + inner + "</ssd:Connection>\n";
        return s;
    }
    static std::string parameters(const std::string& params, const std::string& attrs = "") {
        return "<ssd:ParameterBindings><ssd:ParameterBinding" + attrs +
               "><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters>" +
               params +
               "</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"
               "</ssd:ParameterBindings>";
    }
    static std::string real(const std::string& name, const std::string& v, const std::string& unit = "") {
        return "<ssv:Parameter name=\"" + name + "\"><ssv:Real value=\"" + v + "\"" +
               (unit.empty() ? "" : " unit=\"" + unit + "\"") + "/></ssv:Parameter>";
    }

    /// Writes s.ssd (system body and extra root content), reads and builds it.
    system_structure make(const std::string& body, const std::string& root_extra = "") {
        const std::string text =
            "<?xml version=\"1.0\"?>\n"
            "<ssd:SystemStructureDescription version=\"1.0\" name=\"s\" "
            "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "
            "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" "
            "xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\">\n"
            "<ssd:System name=\"s\">\n" +
            body + "</ssd:System>\n" + root_extra + "</ssd:SystemStructureDescription>\n";
        write_file(dir_.path() / "s.ssd", text);
        const auto sf = read_system_file(dir_.path() / "s.ssd");
        const auto s = sensor();
        const auto a = actuator();
        return build_system(
            sf,
            [&](const fs::path& p) -> std::shared_ptr<const model_description> {
                return p.filename() == "sensor.fmu" ? s : a;
            },
            &notices_);
    }
    /// The build fails with error(invalid_connection) naming s.ssd:line and `fragment`.
    void expect_refused(const std::string& body, long line, const std::string& fragment,
                        const std::string& root_extra = "") {
        try {
            make(body, root_extra);
            FAIL() << "accepted";
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::invalid_connection) << e.what();
            const std::string msg = e.what();
            EXPECT_NE(msg.find("s.ssd:" + std::to_string(line) + ":"), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << "'" << fragment << "' not in " << msg;
        }
    }
    static const connection_entry& find(const system_structure& sys, const std::string& target) {
        for (const auto& c : sys.connections())
            if (sys.name_of(c.target) == target)
                return c;
        throw std::runtime_error("no connection to " + target);
    }
};

const std::string two = "<ssd:Component name=\"s\" source=\"sensor.fmu\"/>\n"
                        "<ssd:Component name=\"a\" source=\"actuator.fmu\"/>\n";

TEST_F(build, converts_deg_to_rad_by_factor_and_degC_to_K_by_offset) {
    const auto sys = make("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>" +
                          connection("s", "angle", "a", "angle") + connection("s", "temp", "a", "temp") +
                          "</ssd:Connections>\n");
    const auto& angle = find(sys, "a.angle").transform;
    ASSERT_EQ(angle.type(), value_transform::kind::affine);
    // 90 deg = pi/2 rad; the factor is the FMU's own, pi/180, so the product is exact to one rounding.
    EXPECT_NEAR(std::get<double>(angle.apply(value{90.0})), std::numbers::pi / 2, 1e-15);
    EXPECT_NEAR(std::get<double>(angle.apply(value{-180.0})), -std::numbers::pi, 1e-15);
    const auto& temp = find(sys, "a.temp").transform;
    EXPECT_DOUBLE_EQ(std::get<double>(temp.apply(value{25.0})), 298.15);
    EXPECT_DOUBLE_EQ(std::get<double>(temp.apply(value{-273.15})), 0.0);
}

TEST_F(build, refuses_units_whose_base_units_differ_and_undefined_units) {
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("s", "len", "a", "angle") + "</ssd:Connections>\n",
                   7, "cannot convert from unit 'm' (m) to 'rad' (rad): their base units differ");
    // A unit named only on a connector must be defined somewhere to be converted.
    expect_refused("<ssd:Elements>" + component("s", "sensor") +
                       component("a", "actuator",
                                 "<ssd:Connectors><ssd:Connector name=\"raw\" kind=\"input\"><ssc:Real "
                                 "unit=\"furlong\"/></ssd:Connector></ssd:Connectors>") +
                       "</ssd:Elements><ssd:Connections>\n" + connection("s", "len", "a", "raw") +
                       "</ssd:Connections>\n",
                   7, "unit 'furlong' is defined neither in ssd:Units nor in the FMU's UnitDefinitions");
    // ... for instance in ssd:Units; then m -> furlong converts.
    const auto sys = make(
        "<ssd:Elements>" + component("s", "sensor") +
            component("a", "actuator",
                      "<ssd:Connectors><ssd:Connector name=\"raw\" kind=\"input\"><ssc:Real "
                      "unit=\"furlong\"/></ssd:Connector></ssd:Connectors>") +
            "</ssd:Elements><ssd:Connections>" + connection("s", "len", "a", "raw") + "</ssd:Connections>\n",
        "<ssd:Units><ssc:Unit name=\"furlong\"><ssc:BaseUnit m=\"1\" factor=\"201.168\"/>"
        "</ssc:Unit></ssd:Units>\n");
    EXPECT_DOUBLE_EQ(std::get<double>(find(sys, "a.raw").transform.apply(value{201.168})), 1.0);
}

TEST_F(build, suppress_unit_conversion_and_linear_transformation_after_the_conversion) {
    auto sys =
        make("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>" +
             connection("s", "angle", "a", "angle", "", " suppressUnitConversion=\"true\"") +
             connection("s", "temp", "a", "temp", "<ssc:LinearTransformation factor=\"2\" offset=\"1\"/>") +
             connection("s", "plain", "a", "raw", "<ssc:LinearTransformation offset=\"-3\"/>") +
             "</ssd:Connections>\n");
    EXPECT_TRUE(find(sys, "a.angle").transform.is_identity());
    // SSP 1.0: the conversion first (25 degC = 298.15 K), then target = 2 source + 1.
    EXPECT_DOUBLE_EQ(std::get<double>(find(sys, "a.temp").transform.apply(value{25.0})), 2 * 298.15 + 1);
    EXPECT_DOUBLE_EQ(std::get<double>(find(sys, "a.raw").transform.apply(value{5.0})), 2.0);
    // With suppressUnitConversion the linear transformation replaces the conversion.
    sys = make("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>" +
               connection("s", "temp", "a", "temp", "<ssc:LinearTransformation factor=\"2\" offset=\"1\"/>",
                          " suppressUnitConversion=\"true\"") +
               "</ssd:Connections>\n");
    EXPECT_DOUBLE_EQ(std::get<double>(find(sys, "a.temp").transform.apply(value{25.0})), 51.0);
}

TEST_F(build, boolean_and_integer_mappings_and_their_types) {
    const auto sys =
        make("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>" +
             connection("s", "flag", "a", "flag",
                        "<ssc:BooleanMappingTransformation><ssc:MapEntry source=\"true\" target=\"false\"/>"
                        "</ssc:BooleanMappingTransformation>") +
             connection(
                 "s", "n", "a", "n",
                 "<ssc:IntegerMappingTransformation><ssc:MapEntry source=\"1\" target=\"10\"/><ssc:MapEntry "
                 "source=\"2\" target=\"20\"/></ssc:IntegerMappingTransformation>") +
             "</ssd:Connections>\n");
    const auto& flag = find(sys, "a.flag").transform;
    EXPECT_EQ(std::get<bool>(flag.apply(value{true})), false);
    EXPECT_EQ(std::get<bool>(flag.apply(value{false})), false); // no entry: unchanged
    const auto& n = find(sys, "a.n").transform;
    EXPECT_EQ(std::get<int>(n.apply(value{1})), 10);
    EXPECT_EQ(std::get<int>(n.apply(value{2})), 20);
    EXPECT_EQ(std::get<int>(n.apply(value{3})), 3);
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("s", "n", "a", "n", "<ssc:LinearTransformation factor=\"2\"/>") +
                       "</ssd:Connections>\n",
                   7, "ssc:LinearTransformation applies to Real connectors; s.n is Integer");
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("s", "angle", "a", "angle",
                                  "<ssc:BooleanMappingTransformation><ssc:MapEntry source=\"true\" "
                                  "target=\"false\"/></ssc:BooleanMappingTransformation>") +
                       "</ssd:Connections>\n",
                   7, "ssc:BooleanMappingTransformation applies to Boolean connectors");
}

TEST_F(build, nested_systems_flatten_through_their_connectors) {
    // outer { inner { s } } feeds a at the top level through outer.o and inner.o; the top level feeds
    // nothing into outer.i (a notice). Connections are written end first where the kinds allow.
    const std::string inner = "<ssd:System name=\"inner\"><ssd:Connectors><ssd:Connector name=\"o\" "
                              "kind=\"output\"><ssc:Real unit=\"deg\"/></ssd:Connector></ssd:Connectors>"
                              "<ssd:Elements>" +
                              component("s", "sensor") + "</ssd:Elements><ssd:Connections>" +
                              connection("", "o", "s", "angle") + "</ssd:Connections></ssd:System>";
    const std::string outer =
        "<ssd:System name=\"outer\"><ssd:Connectors><ssd:Connector name=\"o\" "
        "kind=\"output\"><ssc:Real/></ssd:Connector><ssd:Connector name=\"o2\" kind=\"output\">"
        "<ssc:Real/></ssd:Connector><ssd:Connector name=\"i\" kind=\"input\"><ssc:Real/>"
        "</ssd:Connector></ssd:Connectors><ssd:Elements>" +
        inner + component("b", "actuator") + "</ssd:Elements><ssd:Connections>" +
        connection("inner", "o", "", "o") + connection("", "o", "", "o2") + connection("", "i", "b", "raw") +
        "</ssd:Connections></ssd:System>";
    const auto sys =
        make("<ssd:Elements>" + outer + component("a", "actuator") + "</ssd:Elements><ssd:Connections>" +
             connection("outer", "o", "a", "angle") + connection("outer", "o2", "a", "raw") +
             connection("outer", "i", "a", "temp") + "</ssd:Connections>\n");
    ASSERT_EQ(sys.instances().size(), 3u);
    EXPECT_EQ(sys.instances()[0].name, "outer.inner.s");
    EXPECT_EQ(sys.instances()[1].name, "outer.b");
    // One output, two inputs: outer.o fans out (inside outer to its own o2).
    ASSERT_EQ(sys.connections().size(), 2u);
    EXPECT_EQ(sys.name_of(sys.connections()[0].source), "outer.inner.s.angle");
    EXPECT_EQ(sys.name_of(find(sys, "a.raw").source), "outer.inner.s.angle");
    // deg (the sensor) -> deg (inner.o, declared) -> outer.o (no unit) -> rad (a.angle).
    EXPECT_NEAR(std::get<double>(find(sys, "a.angle").transform.apply(value{180.0})), std::numbers::pi,
                1e-15);
    EXPECT_TRUE(find(sys, "a.raw").transform.is_identity()) << "a.raw has no unit: nothing to convert to";
    bool dangling = false;
    for (const auto& n : notices_)
        dangling |= n.find("outer.i -> outer.b.raw is reached from no FMU output") != std::string::npos;
    EXPECT_TRUE(dangling);
    // Names with the sub-system path resolve through the first-'.' split too (--set, --output-variables).
    EXPECT_EQ(sys.name_of(sys.resolve(variable_id::parse("outer.inner.s.temp"))), "outer.inner.s.temp");
}

TEST_F(build, a_connection_to_a_parameter_is_refused_with_the_connection_line) {
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("s", "angle", "a", "p") + "</ssd:Connections>\n",
                   7, "the target is parameter, not an input");
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("a", "angle", "a", "temp") + "</ssd:Connections>\n",
                   7, "the source is input, not an output");
    expect_refused("<ssd:Elements>" + two + "</ssd:Elements><ssd:Connections>\n" +
                       connection("", "nowhere", "a", "temp") + "</ssd:Connections>\n",
                   7, "the top-level system has no connector 'nowhere'");
}

TEST_F(build, parameter_precedence_prefix_units_and_ignored_names) {
    // Component level first, later bindings over earlier ones; a system's bindings over its elements'.
    const std::string sub = "<ssd:System name=\"sub\"><ssd:Elements>" +
                            component("a", "actuator", parameters(real("p", "1") + real("speed", "4"))) +
                            "</ssd:Elements>" + parameters(real("a.p", "2") + real("a.raw", "5")) +
                            "</ssd:System>";
    const auto sys = make(
        "<ssd:Elements>" + sub + "</ssd:Elements>" +
            "<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet "
            "version=\"1.0\" "
            "name=\"x\"><ssv:Parameters>" +
            real("sub.a.p", "3") + real("nothing.here", "0") + real("sub.a.nope", "0") +
            "</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"
            "<ssd:ParameterBinding prefix=\"sub.a.\"><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" "
            "name=\"y\"><ssv:Parameters>" +
            real("raw", "6") + real("temp", "180", "degC") +
            "</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"
            "</ssd:ParameterBindings>\n",
        "<ssd:Units><ssc:Unit name=\"degC\"><ssc:BaseUnit K=\"1\" "
        "offset=\"273.15\"/></ssc:Unit></ssd:Units>\n");
    std::map<std::string, double> values;
    for (const auto& p : sys.parameters())
        values[sys.name_of(p.target)] = std::get<double>(p.v);
    EXPECT_EQ(values.at("sub.a.p"), 3.0); // top level over sub over component
    EXPECT_EQ(values.at("sub.a.speed"), 4.0);
    EXPECT_EQ(values.at("sub.a.raw"), 6.0);            // the later binding at the top level
    EXPECT_DOUBLE_EQ(values.at("sub.a.temp"), 453.15); // 180 degC in the FMU's K
    std::size_t ignored = 0;
    for (const auto& n : notices_)
        if (n.find("2 parameters of this binding match no variable of the system and are ignored, as SSP 1.0 "
                   "says: "
                   "nothing.here, sub.a.nope") != std::string::npos)
            ++ignored;
    EXPECT_EQ(ignored, 1u);
    // Values that do not fit are errors naming the parameter's line.
    expect_refused("<ssd:Elements>" + component("a", "actuator", parameters("\n" + real("p", "fast"))) +
                       "</ssd:Elements>\n",
                   5, "a.p: 'fast' is not a real number");
    expect_refused(
        "<ssd:Elements>" + component("a", "actuator", parameters("\n" + real("p", "1", "m"))) +
            "</ssd:Elements>\n",
        5, "unit 'm' is defined neither in the parameter set, ssd:Units nor in the FMU's UnitDefinitions");
}

TEST_F(build, connector_types_must_match_the_fmu) {
    expect_refused("<ssd:Elements>\n" +
                       component("s", "sensor",
                                 "<ssd:Connectors><ssd:Connector name=\"n\" kind=\"output\"><ssc:Real/>"
                                 "</ssd:Connector></ssd:Connectors>") +
                       "</ssd:Elements>\n",
                   5, "connector 's.n' is declared ssc:Real, but the FMU's variable is Integer");
}

} // namespace
