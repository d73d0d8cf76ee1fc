// flm_check: every rule of the catalogue has a broken fixture, generated here from a good
// modelDescription.xml (or archive, or binary), that trips exactly that rule; the good fixture,
// fixtures with the traits of the standard's Reference FMUs, our FMUs and the master's
// foreign-style fixtures report no error and complete their run stage.

#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "binary_fixtures.hpp"
#include "check_test_support.hpp"
#include "flm/check/check.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/platform_binaries.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using flm::master::test::read_file;
using flm::master::test::write_file;
using flm::master::test::write_zip;
using flm::master::test::zip_entry;
namespace bin = flm::check::test;
using flm::check::test::dump;
using flm::check::test::ids;
using flm::check::test::library;
using flm::check::test::replace;
using flm::check::test::static_only;

// A good co-simulation model description that exercises every section the rules look at:
// units with a display unit, a Real and an Enumeration type, an independent variable, an input, a
// state x with its derivative der_x, an alias, a calculated parameter, a String parameter, and
// a complete ModelStructure. Indices: 1 time, 2 u, 3 k, 4 x, 5 der_x, 6 y, 7 y_alias, 8 mode,
// 9 count, 10 gain2, 11 label.
const std::string good_xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="check" guid="{c0ffee00-0000-4000-8000-000000000001}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="check_good" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real unit="rad" displayUnit="deg"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="off" value="1"/><Item name="on" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="0" min="-10" max="10"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Real start="1" min="0" max="5"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="3" causality="output" variability="continuous" initial="exact"><Real declaredType="Angle" start="0"/></ScalarVariable>
    <ScalarVariable name="der_x" valueReference="4" causality="local" variability="continuous"><Real unit="rad/s" derivative="4"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="y_alias" valueReference="5" causality="local" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="6" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="count" valueReference="7" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="gain2" valueReference="8" causality="calculatedParameter" variability="fixed"><Real/></ScalarVariable>
    <ScalarVariable name="label" valueReference="9" causality="parameter" variability="fixed"><String start="check"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies=""/><Unknown index="6" dependencies="2 4" dependenciesKind="fixed dependent"/><Unknown index="9" dependencies=""/></Outputs>
    <Derivatives><Unknown index="5" dependencies="2 4"/></Derivatives>
    <InitialUnknowns><Unknown index="5"/><Unknown index="6"/><Unknown index="9"/><Unknown index="10" dependencies="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
)";

const std::string end_of_variables = "  </ModelVariables>";

std::string xml_for(const std::string& id) {
    return replace(good_xml, "modelIdentifier=\"check_good\"", "modelIdentifier=\"" + id + "\"");
}

class check_rules : public flm::check::test::scratch_test {
public:
    /// An FMU from a model description, an optional binary (`id`.so) and extra entries.
    fs::path fmu(const std::string& xml, const std::string& binary_id = "", std::vector<zip_entry> extra = {},
                 const std::string& binary_data = "") {
        return zip(xml, binary_id.empty() ? "" : "binaries/linux64/" + binary_id + ".so",
                   binary_data.empty() && !binary_id.empty() ? library(binary_id) : binary_data,
                   std::move(extra));
    }
};

// --- One broken fixture per rule ---

struct broken {
    std::string rule;
    std::function<fs::path(check_rules&)> build;
    flm::check::options opts;
};

// Model-description mutations, checked without loading a binary (the XML must not reach code).
const std::vector<std::pair<std::string, std::function<std::string()>>> xml_mutations = {
    {"MD-001",
     [] {
         return replace(good_xml, "</fmiModelDescription>", "");
     }},
    {"MD-002",
     [] {
         return replace(good_xml, "fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
     }},
    {"MD-003",
     [] {
         return replace(good_xml, "guid=\"{c0ffee00-0000-4000-8000-000000000001}\"", "guid=\"\"");
     }},
    {"MD-004",
     [] {
         return replace(good_xml, " modelName=\"check\"", "");
     }},
    {"MD-005",
     [] {
         return replace(good_xml, "variableNamingConvention=\"flat\"", "variableNamingConvention=\"flatt\"");
     }},
    {"MD-006",
     [] {
         return replace(
             good_xml,
             "<CoSimulation modelIdentifier=\"check_good\" canHandleVariableCommunicationStepSize=\"true\" "
             "canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\"/>",
             "");
     }},
    {"MD-007",
     [] {
         return replace(good_xml, "</InitialUnknowns>", "</InitialUnknowns><Foo/>");
     }},
    {"MD-008",
     [] {
         return replace(good_xml, "modelIdentifier=\"check_good\"", "modelIdentifier=\"1bad-id\"");
     }},
    {"MD-009",
     [] {
         return replace(good_xml, "name=\"y_alias\"", "name=\"y\"");
     }},
    {"MD-010",
     [] {
         return replace(good_xml, "<Category name=\"logAll\"/>",
                        "<Category name=\"logAll\"/><Category name=\"logAll\"/>");
     }},
    {"MD-011",
     [] {
         return replace(good_xml, "name=\"count\" valueReference=\"7\"",
                        "name=\"count\" valueReference=\"6\"");
     }},
    {"MD-012",
     [] {
         return replace(good_xml, end_of_variables,
                        "    <ScalarVariable name=\"k2\" valueReference=\"2\" causality=\"parameter\" "
                        "variability=\"fixed\"><Real start=\"2\"/></ScalarVariable>\n" +
                            end_of_variables);
     }},
    {"MD-013",
     [] {
         return replace(good_xml, end_of_variables,
                        "    <ScalarVariable name=\"c\" valueReference=\"5\" causality=\"local\" "
                        "variability=\"constant\"><Real start=\"1\"/></ScalarVariable>\n" +
                            end_of_variables);
     }},
    {"MD-014",
     [] {
         return replace(
             good_xml, "name=\"label\" valueReference=\"9\" causality=\"parameter\" variability=\"fixed\"",
             "name=\"label\" valueReference=\"9\" causality=\"parameter\" variability=\"continuous\"");
     }},
    {"MD-015",
     [] {
         return replace(good_xml, "causality=\"calculatedParameter\" variability=\"fixed\"",
                        "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"exact\"");
     }},
    {"MD-016",
     [] {
         return replace(good_xml, "<Real start=\"1\" min=\"0\" max=\"5\"/>", "<Real min=\"0\" max=\"5\"/>");
     }},
    {"MD-017",
     [] {
         return replace(good_xml, "causality=\"output\" variability=\"continuous\"><Real/>",
                        "causality=\"output\" variability=\"continuous\"><Real start=\"1\"/>");
     }},
    {"MD-018",
     [] {
         return replace(good_xml, "declaredType=\"Angle\"", "declaredType=\"Angel\"");
     }},
    {"MD-019",
     [] {
         return replace(good_xml, "<Real unit=\"rad/s\"", "<Real unit=\"m/s\"");
     }},
    {"MD-020",
     [] {
         return replace(
             good_xml, "</TypeDefinitions>",
             "<SimpleType name=\"Bad\"><Real min=\"1\" max=\"0\"/></SimpleType></TypeDefinitions>");
     }},
    {"MD-021",
     [] {
         return replace(good_xml, "<Real start=\"0\" min=\"-10\"", "<Real start=\"11\" min=\"-10\"");
     }},
    {"MD-022",
     [] {
         return replace(good_xml, "declaredType=\"Mode\" start=\"1\"", "declaredType=\"Mode\" start=\"3\"");
     }},
    {"MD-023",
     [] {
         return replace(good_xml, "stopTime=\"1\"", "stopTime=\"0\"");
     }},
    {"MD-024",
     [] {
         return replace(good_xml, end_of_variables,
                        "    <ScalarVariable name=\"bad_der\" valueReference=\"20\" causality=\"local\" "
                        "variability=\"continuous\"><Real derivative=\"99\"/></ScalarVariable>\n" +
                            end_of_variables);
     }},
    {"MS-001",
     [] {
         return replace(good_xml, "<Unknown index=\"9\" dependencies=\"\"/>", "");
     }},
    {"MS-002",
     [] {
         return replace(good_xml, "<Outputs><Unknown index=\"4\"",
                        "<Outputs><Unknown index=\"2\" dependencies=\"\"/><Unknown index=\"4\"");
     }},
    {"MS-003",
     [] {
         return replace(good_xml, "<Unknown index=\"10\" dependencies=\"3\"/>",
                        "<Unknown index=\"10\" dependencies=\"0\"/>");
     }},
    {"MS-004",
     [] { // y_alias (7) is a local, neither a known nor a parameter
         return replace(good_xml, "dependencies=\"2 4\" dependenciesKind",
                        "dependencies=\"2 7\" dependenciesKind");
     }},
    {"MS-005",
     [] {
         return replace(good_xml, "dependenciesKind=\"fixed dependent\"", "dependenciesKind=\"fixed\"");
     }},
    {"MS-006",
     [] {
         return replace(good_xml, "<Unknown index=\"5\" dependencies=\"2 4\"/>",
                        "<Unknown index=\"5\" dependencies=\"2 4\"/><Unknown index=\"6\"/>");
     }},
    {"MS-007",
     [] {
         return replace(good_xml, "<Unknown index=\"5\"/><Unknown index=\"6\"/>", "<Unknown index=\"5\"/>");
     }},
    {"MS-008",
     [] {
         return replace(good_xml, "<Unknown index=\"5\"/><Unknown index=\"6\"/>",
                        "<Unknown index=\"6\"/><Unknown index=\"5\"/>");
     }},
    {"MS-009",
     [] {
         return replace(
             good_xml,
             "<InitialUnknowns><Unknown index=\"5\"/><Unknown index=\"6\"/><Unknown index=\"9\"/><Unknown "
             "index=\"10\" dependencies=\"3\"/></InitialUnknowns>",
             "");
     }},
    {"MS-010",
     [] { // der_x depends on the fixed parameter k (3), as BouncingBall's der(v) on g
         return replace(good_xml, "<Unknown index=\"5\" dependencies=\"2 4\"/>",
                        "<Unknown index=\"5\" dependencies=\"2 3 4\"/>");
     }},
    {"CS-001",
     [] {
         return replace(good_xml, "canSerializeFMUstate=\"false\"", "canSerializeFMUstate=\"true\"");
     }},
};

std::vector<broken> broken_fixtures() {
    std::vector<broken> out;
    // Archive.
    out.push_back({"AR-001",
                   [](check_rules& t) {
                       const auto f = t.dir_ / "garbage.fmu";
                       write_file(f, "this is not a zip archive");
                       return f;
                   },
                   static_only()});
    out.push_back({"AR-002",
                   [](check_rules& t) {
                       return t.fmu(good_xml, "", {{"../evil.txt", "x"}});
                   },
                   static_only()});
    out.push_back({"AR-003",
                   [](check_rules& t) {
                       return t.fmu(good_xml, "", {{"resources/link", "readme.txt", 0120777}});
                   },
                   static_only()});
    out.push_back({"AR-004",
                   [](check_rules& t) {
                       return t.fmu(good_xml, "", {{"resources/a.txt", "1"}, {"resources/a.txt", "2"}});
                   },
                   static_only()});
    out.push_back({"AR-005",
                   [](check_rules& t) {
                       const auto f = t.dir_ / "no_md.fmu";
                       write_zip(f, {{"resources/a.txt", "1"}});
                       return f;
                   },
                   static_only()});
    out.push_back({"AR-006",
                   [](check_rules& t) {
                       const auto f = t.dir_ / "crc.fmu";
                       zip_entry md{"modelDescription.xml", good_xml};
                       md.corrupt_crc = true;
                       write_zip(f, {md});
                       return f;
                   },
                   static_only()});
    out.push_back({"AR-007",
                   [](check_rules& t) {
                       return t.fmu(good_xml, "", {{"junk.txt", "x"}});
                   },
                   static_only()});
    out.push_back({"AR-008",
                   [](check_rules& t) {
                       return t.fmu(good_xml, "", {{"binaries/linux65/x.so", "x"}});
                   },
                   static_only()});
    // Schema.
    {
        auto o = static_only();
        o.schema_dir = FLM_SCHEMA_DIR;
        out.push_back({"XS-001",
                       [](check_rules& t) {
                           return t.fmu(
                               replace(good_xml, "modelName=\"check\"", "modelName=\"check\" vendor=\"x\""));
                       },
                       o});
    }
    // Model description and structure.
    for (const auto& [rule, mutate] : xml_mutations) {
        auto m = mutate;
        out.push_back({rule, [m](check_rules& t) { return t.fmu(m()); }, static_only()});
    }
    // Capabilities, binary and run: the C fixture library, loaded and run.
    const flm::check::options full;
    out.push_back({"CS-002",
                   [](check_rules& t) {
                       return t.fmu(replace(xml_for("check_good"), "canGetAndSetFMUstate=\"false\"",
                                            "canGetAndSetFMUstate=\"true\""),
                                    "check_good");
                   },
                   full});
    out.push_back({"BI-001", [](check_rules& t) { return t.fmu(xml_for("check_good")); }, full});
    out.push_back({"BI-002",
                   [](check_rules& t) {
                       return t.fmu(xml_for("check_good"), "check_good", {},
                                    "\x7f"
                                    "ELF but not really");
                   },
                   full});
    for (const auto& [rule, id] :
         std::vector<std::pair<std::string, std::string>>{{"BI-003", "check_no_dostep"},
                                                          {"BI-004", "check_bad_version"},
                                                          {"RT-001", "check_null_instance"},
                                                          {"RT-002", "check_fail_init"},
                                                          {"RT-003", "check_fail_step"},
                                                          {"RT-004", "check_nan_output"},
                                                          {"RT-005", "check_fail_terminate"}}) {
        const std::string lib = id;
        out.push_back({rule, [lib](check_rules& t) { return t.fmu(xml_for(lib), lib); }, full});
    }
    // Platforms: a good linux64 binary (so the run completes) beside the broken other one.
    out.push_back({"PL-001",
                   [](check_rules& t) {
                       return t.fmu(xml_for("check_good"), "check_good",
                                    {{"binaries/win64/other_name.dll",
                                      bin::pe_dll(true, 0x8664, bin::fmi2_functions())}});
                   },
                   full});
    out.push_back({"PL-002",
                   [](check_rules& t) { // a 32-bit DLL in win64
                       return t.fmu(xml_for("check_good"), "check_good",
                                    {{"binaries/win64/check_good.dll",
                                      bin::pe_dll(false, 0x14c, bin::fmi2_functions())}});
                   },
                   full});
    out.push_back({"PL-003",
                   [](check_rules& t) {
                       auto exports = bin::fmi2_functions();
                       exports.pop_back(); // fmi2GetStringStatus
                       return t.fmu(xml_for("check_good"), "check_good",
                                    {{"binaries/win64/check_good.dll", bin::pe_dll(true, 0x8664, exports)}});
                   },
                   full});
    {
        // Every library of this host needs at least GLIBC_2.2.5 (x86-64's first version).
        flm::check::options floor;
        floor.glibc_floor = std::pair(2, 0);
        out.push_back(
            {"PL-004", [](check_rules& t) { return t.fmu(xml_for("check_good"), "check_good"); }, floor});
    }
    return out;
}

TEST_F(check_rules, catalogue_has_stable_unique_ids_and_references) {
    const auto rules = flm::check::catalogue();
    EXPECT_GE(rules.size(), 25u);
    std::set<std::string> seen;
    for (const auto& r : rules) {
        const std::string id = r.id;
        EXPECT_EQ(id.size(), 6u) << id;
        EXPECT_EQ(id[2], '-') << id;
        EXPECT_TRUE(seen.insert(id).second) << "duplicate " << id;
        const std::string standard = r.standard;
        EXPECT_TRUE(standard.starts_with("FMI 2.0 §") || standard.starts_with("FMI 3.0.2 §")) << id;
        EXPECT_FALSE(std::string(r.title).empty()) << id;
        EXPECT_EQ(flm::check::find_rule(id), &r);
    }
    EXPECT_EQ(flm::check::find_rule("XX-999"), nullptr);
}

TEST_F(check_rules, readme_lists_the_catalogue) {
    const std::string readme = read_file(FLM_CHECK_README);
    std::ostringstream table;
    flm::check::write_catalogue_markdown(table);
    EXPECT_NE(readme.find("# flm-cosim check"), std::string::npos);
    EXPECT_NE(readme.find(table.str()), std::string::npos) << "regenerate with flm-cosim check --list-rules";
    // The master's README keeps a link to it.
    EXPECT_NE(read_file(FLM_MASTER_README).find("check/README.md"), std::string::npos);
}

TEST_F(check_rules, the_catalogue_holds_the_readers_rules_with_their_severity) {
    for (const auto& r : flm::master::model_description_rules()) {
        const auto* c = flm::check::find_rule(r.id);
        ASSERT_NE(c, nullptr) << r.id;
        EXPECT_EQ(c->level, r.level) << r.id;
    }
}

TEST_F(check_rules, every_rule_has_a_broken_fixture) {
    std::set<std::string> covered;
    for (const auto& b : broken_fixtures())
        covered.insert(b.rule);
    for (const auto& r : flm::check::catalogue()) {
        if (!std::string(r.standard).starts_with("FMI 2.0 §"))
            continue; // the FMI 3.0 family's fixtures: fmi3/check3_rules_test.cpp
        EXPECT_EQ(covered.count(r.id), 1u) << r.id << " has no broken fixture";
    }
}

TEST_F(check_rules, each_broken_fixture_trips_exactly_its_rule) {
    for (const auto& b : broken_fixtures())
        flm::check::test::expect_only_rule(b.rule, b.build(*this), b.opts);
}

bool completed(const flm::check::report& r) {
    return r.run && r.run->completed;
}

std::size_t notes_with(const flm::check::report& r, const std::string& text) {
    std::size_t n = 0;
    for (const auto& note : r.notes)
        n += note.find(text) != std::string::npos ? 1 : 0;
    return n;
}

TEST_F(check_rules, good_fixture_is_clean_statically_with_schema_and_when_run) {
    const auto file = fmu(xml_for("check_good"), "check_good");
    auto r = flm::check::run_check(file);
    EXPECT_TRUE(r.findings.empty()) << dump(r);
    ASSERT_TRUE(completed(r)) << dump(r);
    EXPECT_EQ(r.run->steps, 10u); // the whole DefaultExperiment: 0..1 s in steps of 0.1 s
    EXPECT_EQ(r.run->end_time, 1.0);
    EXPECT_EQ(r.run->ended, "stop time");
    // Without --schema a NOTE says so; the glibc the binary needs is noted.
    EXPECT_EQ(notes_with(r, "XSD validation (XS-001) skipped"), 1u) << dump(r);
    EXPECT_EQ(notes_with(r, "binaries/linux64/check_good.so needs GLIBC_"), 1u) << dump(r);
    EXPECT_EQ(r.notes.size(), 2u) << dump(r);
    flm::check::options o;
    o.schema_dir = FLM_SCHEMA_DIR;
    o.stop_time = 1.0;
    o.step_size = 0.01;
    r = flm::check::run_check(file, o);
    EXPECT_TRUE(r.findings.empty()) << dump(r);
    EXPECT_EQ(notes_with(r, "XSD"), 0u) << dump(r);
    ASSERT_TRUE(completed(r)) << dump(r);
    EXPECT_EQ(r.run->steps, 100u);
}

// --- The run stage: the whole experiment, its limits, and the FMU asking to stop ---

std::string ten_seconds(const std::string& id, const std::string& step = "0.5") {
    return replace(xml_for(id), "stopTime=\"1\" stepSize=\"0.1\"",
                   "stopTime=\"10\" stepSize=\"" + step + "\"");
}

TEST_F(check_rules, a_step_failing_late_in_the_experiment_is_an_error) {
    // fmi2DoStep fails from t = 5 of 0..10 s: beyond the first 10 steps, where the run stage used
    // to stop, so the FMU passed as clean.
    const auto r = flm::check::run_check(fmu(ten_seconds("check_fail_late"), "check_fail_late"));
    EXPECT_EQ(ids(r), std::set<std::string>{"RT-003"}) << dump(r);
    EXPECT_NE(dump(r).find("fmi2DoStep returned fmi2Error at t=5: step at t=5 fails"), std::string::npos)
        << dump(r);
    ASSERT_TRUE(r.run.has_value());
    EXPECT_FALSE(r.run->completed);
    EXPECT_EQ(r.run->steps, 10u);
    EXPECT_EQ(r.run->end_time, 5.0);
}

TEST_F(check_rules, max_steps_and_timeout_stop_the_run_and_say_so) {
    const auto file = fmu(xml_for("check_good"), "check_good");
    flm::check::options o;
    o.max_steps = 3;
    auto r = flm::check::run_check(file, o);
    EXPECT_TRUE(r.clean()) << dump(r);
    ASSERT_TRUE(r.run.has_value());
    EXPECT_FALSE(r.run->completed);
    EXPECT_EQ(r.run->ended, "--max-steps");
    EXPECT_EQ(r.run->steps, 3u);
    EXPECT_EQ(
        notes_with(r, "run stage stopped by --max-steps 3 at t=0.30000000000000004, before the stop time 1"),
        1u)
        << dump(r);
    o = {};
    o.timeout = 1e-9; // checked between steps: the run ends after at most one
    r = flm::check::run_check(file, o);
    ASSERT_TRUE(r.run.has_value());
    EXPECT_FALSE(r.run->completed);
    EXPECT_EQ(r.run->ended, "--timeout");
    EXPECT_LE(r.run->steps, 1u);
    EXPECT_EQ(notes_with(r, "run stage stopped by --timeout 1e-09 s"), 1u) << dump(r);
}

TEST_F(check_rules, a_stop_time_not_after_the_start_is_a_usage_error) {
    flm::check::options o;
    o.stop_time = -1.0;
    try {
        flm::check::run_check(fmu(xml_for("check_good"), "check_good"), o);
        FAIL() << "no error";
    } catch (const flm::master::error& e) {
        EXPECT_EQ(e.code(), flm::master::errc::usage);
        EXPECT_NE(std::string(e.what()).find("--stop-time -1 is not after the experiment's start time 0"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(check_rules, discard_without_terminated_is_an_error) {
    const auto r = flm::check::run_check(fmu(xml_for("check_discard"), "check_discard"));
    EXPECT_EQ(ids(r), std::set<std::string>{"RT-003"}) << dump(r);
    EXPECT_NE(dump(r).find("fmi2DoStep returned fmi2Discard at t=0.30000000000000004 without fmi2Terminated"),
              std::string::npos)
        << dump(r);
    EXPECT_FALSE(completed(r));
}

// --- Traits of the standard's Reference FMUs: 0 errors and a completed run stage each ---

const std::string types_xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="types" guid="{c0ffee00-0000-4000-8000-000000000002}">
  <CoSimulation modelIdentifier="check_good"/>
  <TypeDefinitions>
    <SimpleType name="Option"><Enumeration><Item name="first" value="1"/><Item name="second" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="int_in" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="int_out" valueReference="2" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="bool_in" valueReference="1" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="bool_out" valueReference="2" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="string_param" valueReference="1" causality="parameter" variability="fixed"><String start="text"/></ScalarVariable>
    <ScalarVariable name="string_out" valueReference="3" causality="output" variability="discrete"><String/></ScalarVariable>
    <ScalarVariable name="enum_in" valueReference="5" causality="input" variability="discrete"><Enumeration declaredType="Option" start="1"/></ScalarVariable>
    <ScalarVariable name="enum_out" valueReference="6" causality="output" variability="discrete"><Enumeration declaredType="Option"/></ScalarVariable>
    <ScalarVariable name="real_in" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="3" dependencies="2"/><Unknown index="5" dependencies="4"/><Unknown index="7" dependencies=""/><Unknown index="9" dependencies="8"/></Outputs>
    <InitialUnknowns><Unknown index="3" dependencies="2"/><Unknown index="5" dependencies="4"/><Unknown index="7" dependencies="6"/><Unknown index="9" dependencies="8"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
)";

// Stair's counter: an Integer output with initial="exact" that the model steps up once a second.
const std::string counter_xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="counter" guid="{c0ffee00-0000-4000-8000-000000000003}">
  <CoSimulation modelIdentifier="check_counter"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.2"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="counter" valueReference="7" causality="output" variability="discrete" initial="exact"><Integer start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure>
</fmiModelDescription>
)";

TEST_F(check_rules, reference_fmu_traits_pass_with_a_completed_run) {
    struct trait {
        const char* name;
        fs::path file;
        std::set<std::string> warnings;
    };
    const std::vector<trait> traits = {
        {"a <Derivatives> dependency on a fixed parameter (BouncingBall)",
         fmu(replace(xml_for("check_good"), "<Unknown index=\"5\" dependencies=\"2 4\"/>",
                     "<Unknown index=\"5\" dependencies=\"2 3 4\"/>"),
             "check_good"),
         {"MS-010"}},
        {"an extra/ folder (FMI 2.0.2)",
         fmu(xml_for("check_good"), "check_good", {{"extra/org.example/notes.txt", "x"}}),
         {}},
        {"String, Boolean, Integer and Enumeration variables (Feedthrough)",
         fmu(types_xml, "check_good"),
         {}},
        {"an event-like Integer counter (Stair)", fmu(counter_xml, "check_counter"), {}},
    };
    flm::check::options with_schema;
    with_schema.schema_dir = FLM_SCHEMA_DIR;
    for (const auto& t : traits) {
        SCOPED_TRACE(t.name);
        for (const auto& o : {flm::check::options{}, with_schema}) {
            const auto r = flm::check::run_check(t.file, o);
            EXPECT_EQ(r.errors(), 0u) << dump(r);
            EXPECT_EQ(ids(r), t.warnings) << dump(r);
            EXPECT_TRUE(completed(r)) << dump(r);
        }
    }
}

TEST_F(check_rules, collects_every_model_description_violation_not_the_first) {
    std::string xml = xml_for("check_good");
    xml = replace(xml, "fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
    xml = replace(xml, "declaredType=\"Angle\"", "declaredType=\"Angel\"");
    xml = replace(xml, "<Real unit=\"rad/s\"", "<Real unit=\"m/s\"");
    xml = replace(xml, "<Unknown index=\"9\" dependencies=\"\"/>", "");
    const auto r = flm::check::run_check(fmu(xml, "check_good"));
    EXPECT_EQ(ids(r), (std::set<std::string>{"MD-002", "MD-018", "MD-019", "MS-001"})) << dump(r);
    // The FMU's code is not run when its description is broken.
    EXPECT_FALSE(r.run.has_value());
    EXPECT_EQ(notes_with(r, "run stage skipped: the errors above"), 1u) << dump(r);
}

TEST_F(check_rules, findings_name_the_variable_and_the_line) {
    const auto r = flm::check::run_check(fmu(xml_mutations[20].second()), static_only()); // MD-021
    ASSERT_EQ(r.findings.size(), 1u) << dump(r);
    EXPECT_EQ(r.findings[0].rule_id, "MD-021");
    EXPECT_NE(r.findings[0].message.find("variable 'u'"), std::string::npos) << dump(r);
    EXPECT_EQ(r.findings[0].location, "modelDescription.xml:16");
}

TEST_F(check_rules, not_well_formed_xml_is_one_finding) {
    const auto r = flm::check::run_check(fmu("<fmiModelDescription><<<"), static_only());
    ASSERT_EQ(r.findings.size(), 1u) << dump(r);
    EXPECT_EQ(r.findings[0].rule_id, "MD-001");
}

TEST_F(check_rules, a_doctype_is_refused_without_expanding_entities) {
    const std::string bomb = "<?xml version=\"1.0\"?><!DOCTYPE x [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b "
                             "\"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">]><fmiModelDescription fmiVersion=\"&b;\"/>";
    const auto r = flm::check::run_check(fmu(bomb), static_only());
    ASSERT_EQ(r.findings.size(), 1u) << dump(r);
    EXPECT_EQ(r.findings[0].rule_id, "MD-001");
}

TEST_F(check_rules, hostile_names_are_escaped_in_findings) {
    // A newline arrives through a character reference (the XML stays well-formed); a byte that is
    // not UTF-8 arrives through a zip entry name.
    const auto r = flm::check::run_check(fmu(replace(good_xml, "modelIdentifier=\"check_good\"",
                                                     "modelIdentifier=\"a&#10;ERROR XX-000 forged\""),
                                             "", {{"junk\xff.txt", "x"}}),
                                         static_only());
    ASSERT_EQ(ids(r), (std::set<std::string>{"AR-007", "MD-008"})) << dump(r);
    for (const auto& f : r.findings) {
        EXPECT_EQ(f.message.find('\n'), std::string::npos) << f.message;
        EXPECT_EQ(f.location.find('\xff'), std::string::npos) << f.location;
    }
    EXPECT_NE(dump(r).find("a\\x0aERROR XX-000 forged"), std::string::npos) << dump(r);
    EXPECT_NE(dump(r).find("junk\\xff.txt"), std::string::npos) << dump(r);
}

TEST_F(check_rules, many_violations_are_capped_per_rule) {
    std::string vars;
    for (int i = 0; i < 300; ++i)
        vars += "<ScalarVariable name=\"p" + std::to_string(i) +
                "\" valueReference=\"1000\" causality=\"parameter\" "
                "variability=\"fixed\"><Real/></ScalarVariable>";
    const auto r = flm::check::run_check(fmu(replace(good_xml, end_of_variables, vars + end_of_variables)),
                                         static_only());
    std::size_t md016 = 0;
    for (const auto& f : r.findings)
        md016 += f.rule_id == "MD-016" ? 1 : 0;
    EXPECT_EQ(md016, 201u); // 200 and one "further findings" line
}

TEST_F(check_rules, a_large_hostile_description_stays_linear) {
    // 50000 outputs, none listed in <Outputs>, all aliases of one another with start values.
    std::string vars;
    vars.reserve(50000 * 140);
    for (int i = 0; i < 50000; ++i)
        vars += "<ScalarVariable name=\"o" + std::to_string(i) +
                "\" valueReference=\"777\" causality=\"output\" variability=\"discrete\" initial=\"exact\">"
                "<Integer start=\"1\"/></ScalarVariable>";
    const auto start = std::chrono::steady_clock::now();
    const auto r = flm::check::run_check(fmu(replace(good_xml, end_of_variables, vars + end_of_variables)),
                                         static_only());
    const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(ids(r), (std::set<std::string>{"MD-012", "MS-001"})) << dump(r).substr(0, 2000);
    EXPECT_LT(r.findings.size(), 500u);
    EXPECT_LT(seconds, 30.0);
}

TEST_F(check_rules, mangled_descriptions_and_archives_are_findings_not_exceptions) {
    // Every 7th byte of the good XML replaced by a character that breaks or bends it.
    const char replacements[] = {'<', '"', '0', ' ', '-'};
    std::size_t k = 0;
    for (std::size_t i = 0; i < good_xml.size(); i += 7, ++k) {
        std::string xml = good_xml;
        xml[i] = replacements[k % sizeof replacements];
        EXPECT_NO_THROW(flm::check::run_check(fmu(xml), static_only())) << "byte " << i;
    }
    // The good FMU cut short at many lengths.
    const auto good = fmu(xml_for("check_good"), "check_good");
    const std::string bytes = read_file(good);
    for (std::size_t n = 0; n < bytes.size(); n += bytes.size() / 97 + 1) {
        const auto cut = dir_ / "cut.fmu";
        write_file(cut, bytes.substr(0, n));
        flm::check::report r;
        EXPECT_NO_THROW(r = flm::check::run_check(cut)) << "length " << n;
        EXPECT_FALSE(r.clean()) << "length " << n;
    }
}

TEST_F(check_rules, json_report_is_one_object_with_the_findings) {
    const auto r = flm::check::run_check(fmu(xml_mutations[1].second()), static_only()); // MD-002
    std::ostringstream out;
    flm::check::write_json(out, r);
    const std::string json = out.str();
    EXPECT_EQ(json.front(), '{');
    EXPECT_NE(json.find("\"id\":\"MD-002\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"severity\":\"error\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"standard\":\"FMI 2.0 §2.2.1 (fmiVersion)\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"errors\":1"), std::string::npos) << json;
    EXPECT_NE(json.find("\"clean\":false"), std::string::npos) << json;
}

TEST_F(check_rules, text_report_has_one_line_per_finding_and_a_summary) {
    const auto r = flm::check::run_check(fmu(xml_mutations[1].second()), static_only());
    const std::string text = dump(r);
    EXPECT_EQ(text.rfind("ERROR MD-002 modelDescription.xml:2: fmiVersion is '1.0', not '2.0' or '3.0'\n", 0),
              0u)
        << text;
    EXPECT_NE(text.find(": 1 error, 0 warnings"), std::string::npos) << text;
}

TEST_F(check_rules, a_bad_schema_folder_is_a_usage_error) {
    flm::check::options o;
    o.schema_dir = dir_;
    try {
        flm::check::run_check(fmu(good_xml), o);
        FAIL() << "no error";
    } catch (const flm::master::error& e) {
        EXPECT_EQ(e.code(), flm::master::errc::usage);
    }
}

// --- Our FMUs and the master's foreign-style fixtures ---

std::vector<std::string> split(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ','))
        out.push_back(item);
    return out;
}

/// The FMUs checked: FLM_CHECK_FMU_DIR from the environment (e.g. build-dist/fmus, the
/// distribution FMUs with linux64 and win64 binaries), else this build's.
fs::path fmu_dir() {
    const char* dir = std::getenv("FLM_CHECK_FMU_DIR");
    return dir != nullptr && *dir != '\0' ? fs::path(dir) : fs::path(FLM_FMU_DIR);
}

/// FLM_CHECK_GLIBC_FLOOR from the environment (e.g. 2.28 for the distribution FMUs), or none.
flm::check::options fmu_options() {
    flm::check::options o;
    if (const char* floor = std::getenv("FLM_CHECK_GLIBC_FLOOR"); floor != nullptr && *floor != '\0') {
        o.glibc_floor = flm::master::glibc_version(floor);
        if (!o.glibc_floor)
            ADD_FAILURE() << "FLM_CHECK_GLIBC_FLOOR='" << floor << "' is not a version like 2.28";
    }
    return o;
}

TEST_F(check_rules, our_fmus_are_clean) {
    std::size_t checked = 0;
    for (const auto& id : split(FLM_CHECK_FMUS)) {
        const fs::path file = fmu_dir() / (id + ".fmu");
        if (!fs::exists(file))
            continue;
        SCOPED_TRACE(id);
        ++checked;
        const auto r = flm::check::run_check(file, fmu_options());
        EXPECT_TRUE(r.findings.empty()) << dump(r);
        EXPECT_TRUE(completed(r)) << dump(r);
    }
    if (checked == 0) {
        if (std::getenv("FLM_CHECK_FMU_DIR") != nullptr)
            FAIL() << "no FMUs in FLM_CHECK_FMU_DIR=" << fmu_dir();
        GTEST_SKIP() << "no FMUs in " << fmu_dir();
    }
}

#ifdef FLM_HAVE_MASTER_FIXTURES
// The Reference FMU Stair's trait: a model that asks to stop at t = 9 of 0..10 s with fmi2Discard
// and fmi2Terminated (tests/fixtures/stair_stop, the run loop's fixture). Before, check reported
// it as an RT-003 error.
TEST_F(check_rules, a_model_asking_to_stop_ends_the_run_cleanly) {
    const auto file = flm::master::test::fixture("stair_stop.fmu");
    flm::check::options with_schema;
    with_schema.schema_dir = FLM_SCHEMA_DIR;
    for (const auto& o : {flm::check::options{}, with_schema}) {
        const auto r = flm::check::run_check(file, o);
        EXPECT_TRUE(r.findings.empty()) << dump(r);
        ASSERT_TRUE(completed(r)) << dump(r);
        EXPECT_EQ(r.run->ended, "the FMU asked to stop");
        EXPECT_EQ(r.run->end_time, 9.0); // its fmi2LastSuccessfulTime
        EXPECT_EQ(r.run->steps, 45u);    // 0..9 in steps of 0.2; the step from t = 9 is discarded
        EXPECT_EQ(notes_with(r, "run stage ended at t=9 of 0..10: the FMU asked to stop"), 1u) << dump(r);
    }
}

TEST_F(check_rules, foreign_style_fixtures_pass_clean) {
    for (const char* id : {"foreign_gain", "foreign_integrator"}) {
        SCOPED_TRACE(id);
        const auto r = flm::check::run_check(flm::master::test::fixture(std::string(id) + ".fmu"));
        EXPECT_TRUE(r.findings.empty()) << dump(r);
        EXPECT_TRUE(completed(r)) << dump(r);
    }
}

TEST_F(check_rules, missing_dostep_fixture_reports_bi003) {
    const auto r = flm::check::run_check(flm::master::test::fixture("missing_dostep.fmu"));
    EXPECT_EQ(ids(r), std::set<std::string>{"BI-003"}) << dump(r);
}
#endif

} // namespace
