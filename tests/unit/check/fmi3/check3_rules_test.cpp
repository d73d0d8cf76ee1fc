// flm_check, FMI 3.0: every rule of the FMI 3.0 family has a broken fixture, generated here from a
// good fmi3ModelDescription (or archive, or binary of fixtures/check3_fmu.c), that trips exactly that
// rule; the good fixture, our FMI 3.0 FMUs and the foreign-style FMI 3.0 fixtures report no error;
// an FMI 3.0 FMU is checked, no longer turned away with MD-002.

#include <functional>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "binary_fixtures.hpp"
#include "check_test_support.hpp"
#include "flm/check/check.hpp"
#include "flm/master/errors.hpp"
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

// Every section the FMI 3.0 rules look at: a unit with a display unit, a Float64 type, the
// independent variable, an input, a parameter, a state x with its derivative der_x, outputs of
// Float64 and Int32, a calculated parameter, Boolean and String parameters, and a complete
// ModelStructure. Value references: 0 time, 1 u, 2 k, 3 x, 4 der_x, 5 y, 6 count, 7 flag,
// 8 gain2, 9 label.
const std::string good_xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="check3" instantiationToken="{c0ffee00-0000-4000-8000-000000000003}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="check3_good" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" unit="rad" displayUnit="deg"/>
  </TypeDefinitions>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0" min="-10" max="10"/>
    <Float64 name="k" valueReference="2" causality="parameter" variability="fixed" start="1" min="0" max="5"/>
    <Float64 name="x" valueReference="3" causality="output" variability="continuous" initial="exact" declaredType="Angle" start="0"/>
    <Float64 name="der_x" valueReference="4" causality="local" variability="continuous" unit="rad/s" derivative="3"/>
    <Float64 name="y" valueReference="5" causality="output" variability="continuous"/>
    <Int32 name="count" valueReference="6" causality="output" variability="discrete"/>
    <Boolean name="flag" valueReference="7" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="gain2" valueReference="8" causality="calculatedParameter" variability="fixed"/>
    <String name="label" valueReference="9" causality="parameter" variability="fixed"><Start value="check"/></String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="5" dependencies="1 3" dependenciesKind="fixed dependent"/>
    <Output valueReference="6" dependencies=""/>
    <ContinuousStateDerivative valueReference="4" dependencies="1 3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="8" dependencies="2"/>
  </ModelStructure>
</fmiModelDescription>
)";

const std::string end_of_variables = "  </ModelVariables>";

std::string xml_for(const std::string& id) {
    return replace(good_xml, "modelIdentifier=\"check3_good\"", "modelIdentifier=\"" + id + "\"");
}

class check3_rules : public flm::check::test::scratch_test {
public:
    /// An FMI 3.0 FMU from a model description, an optional binary (`id`.so under
    /// binaries/x86_64-linux) and extra entries.
    fs::path fmu(const std::string& xml, const std::string& binary_id = "",
                 std::vector<zip_entry> extra = {}) {
        return zip(xml, binary_id.empty() ? "" : "binaries/x86_64-linux/" + binary_id + ".so",
                   binary_id.empty() ? "" : library(binary_id), std::move(extra));
    }
};

bool is_fmi3_rule(const flm::check::rule& r) {
    return std::string(r.standard).starts_with("FMI 3.0.2 §");
}

/// One mutation of the good description per reader rule of the FMI 3.0 family.
const std::vector<std::pair<std::string, std::function<std::string()>>> xml_mutations = {
    {"MD-303",
     [] {
         return replace(good_xml, "instantiationToken=\"{c0ffee00-0000-4000-8000-000000000003}\"",
                        "instantiationToken=\"\"");
     }},
    {"MD-304",
     [] {
         return replace(good_xml, " modelName=\"check3\"", "");
     }},
    {"MD-305",
     [] {
         return replace(good_xml, "variableNamingConvention=\"flat\"", "variableNamingConvention=\"flatt\"");
     }},
    {"MD-306",
     [] {
         return replace(
             good_xml,
             "<CoSimulation modelIdentifier=\"check3_good\" canHandleVariableCommunicationStepSize=\"true\" "
             "canGetAndSetFMUState=\"false\" canSerializeFMUState=\"false\"/>",
             "");
     }},
    {"MD-307",
     [] {
         return replace(good_xml, "</ModelStructure>", "<Foo/></ModelStructure>");
     }},
    {"MD-308",
     [] {
         return replace(good_xml, "modelIdentifier=\"check3_good\"", "modelIdentifier=\"1bad-id\"");
     }},
    {"MD-309",
     [] {
         return replace(good_xml, "name=\"gain2\"", "name=\"k\"");
     }},
    {"MD-310",
     [] {
         return replace(good_xml, "<Category name=\"logStatusError\"/>",
                        "<Category name=\"logStatusError\"/><Category name=\"logStatusError\"/>");
     }},
    {"MD-311",
     [] {
         return replace(good_xml, end_of_variables,
                        "    <Float64 name=\"twin\" valueReference=\"8\" causality=\"local\" "
                        "variability=\"continuous\"/>\n" +
                            end_of_variables);
     }},
    {"MD-314",
     [] {
         return replace(
             good_xml, "name=\"flag\" valueReference=\"7\" causality=\"parameter\" variability=\"fixed\"",
             "name=\"flag\" valueReference=\"7\" causality=\"parameter\" variability=\"continuous\"");
     }},
    {"MD-315",
     [] {
         return replace(good_xml, "causality=\"calculatedParameter\" variability=\"fixed\"",
                        "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"exact\"");
     }},
    {"MD-316",
     [] {
         return replace(good_xml, "variability=\"fixed\" start=\"1\" min=\"0\"",
                        "variability=\"fixed\" min=\"0\"");
     }},
    {"MD-317",
     [] {
         return replace(
             good_xml, "name=\"y\" valueReference=\"5\" causality=\"output\" variability=\"continuous\"",
             "name=\"y\" valueReference=\"5\" causality=\"output\" variability=\"continuous\" start=\"1\"");
     }},
    {"MD-318",
     [] {
         return replace(good_xml, "declaredType=\"Angle\"", "declaredType=\"Angel\"");
     }},
    {"MD-319",
     [] {
         return replace(good_xml, "unit=\"rad/s\" derivative", "unit=\"m/s\" derivative");
     }},
    {"MD-320",
     [] {
         return replace(good_xml, "</TypeDefinitions>",
                        "<Float64Type name=\"Bad\" min=\"1\" max=\"0\"/></TypeDefinitions>");
     }},
    {"MD-321",
     [] {
         return replace(good_xml, "start=\"0\" min=\"-10\"", "start=\"11\" min=\"-10\"");
     }},
    {"MD-323",
     [] {
         return replace(good_xml, "stopTime=\"1\"", "stopTime=\"0\"");
     }},
    {"MD-324",
     [] {
         return replace(good_xml, end_of_variables,
                        "    <Float64 name=\"bad_der\" valueReference=\"20\" causality=\"local\" "
                        "variability=\"continuous\" derivative=\"99\"/>\n" +
                            end_of_variables);
     }},
    {"MD-325", // a Clock: compliant, but the master, which runs without event mode, cannot run it
     [] {
         return replace(
             good_xml, end_of_variables,
             "    <Clock name=\"tick\" valueReference=\"20\" causality=\"local\" variability=\"discrete\" "
             "intervalVariability=\"constant\" intervalDecimal=\"0.1\"/>\n" +
                 end_of_variables);
     }},
    {"MS-301",
     [] {
         return replace(good_xml, "    <Output valueReference=\"6\" dependencies=\"\"/>\n", "");
     }},
    {"MS-302",
     [] {
         return replace(good_xml, "<Output valueReference=\"3\"",
                        "<Output valueReference=\"1\" dependencies=\"\"/><Output valueReference=\"3\"");
     }},
    {"MS-303",
     [] {
         return replace(good_xml, "<InitialUnknown valueReference=\"8\" dependencies=\"2\"/>",
                        "<InitialUnknown valueReference=\"8\" dependencies=\"42\"/>");
     }},
    {"MS-304", // der_x (4) is a local, neither a known nor a parameter
     [] {
         return replace(good_xml, "dependencies=\"1 3\" dependenciesKind",
                        "dependencies=\"1 4\" dependenciesKind");
     }},
    {"MS-305",
     [] {
         return replace(good_xml, "dependenciesKind=\"fixed dependent\"", "dependenciesKind=\"fixed\"");
     }},
    {"MS-306",
     [] {
         return replace(good_xml, "<ContinuousStateDerivative valueReference=\"4\" dependencies=\"1 3\"/>",
                        "<ContinuousStateDerivative valueReference=\"4\" dependencies=\"1 3\"/>"
                        "<ContinuousStateDerivative valueReference=\"5\"/>");
     }},
    {"MS-307",
     [] {
         return replace(good_xml, "    <InitialUnknown valueReference=\"6\"/>\n", "");
     }},
    {"MS-308",
     [] {
         return replace(good_xml,
                        "<InitialUnknown valueReference=\"5\"/>\n    <InitialUnknown valueReference=\"6\"/>",
                        "<InitialUnknown valueReference=\"6\"/>\n    <InitialUnknown valueReference=\"5\"/>");
     }},
    {"MS-309",
     [] {
         return replace(
             good_xml,
             "    <InitialUnknown valueReference=\"4\"/>\n    <InitialUnknown valueReference=\"5\"/>\n"
             "    <InitialUnknown valueReference=\"6\"/>\n"
             "    <InitialUnknown valueReference=\"8\" dependencies=\"2\"/>\n",
             "");
     }},
    {"MS-310", // der_x depends on the fixed parameter k (2)
     [] {
         return replace(good_xml, "<ContinuousStateDerivative valueReference=\"4\" dependencies=\"1 3\"/>",
                        "<ContinuousStateDerivative valueReference=\"4\" dependencies=\"1 2 3\"/>");
     }},
    {"CS-301",
     [] {
         return replace(good_xml, "canSerializeFMUState=\"false\"", "canSerializeFMUState=\"true\"");
     }},
};

struct broken {
    std::string rule;
    std::function<fs::path(check3_rules&)> build;
    flm::check::options opts = static_only();
};

flm::check::options with_binary() {
    return {};
}

std::vector<broken> broken_fixtures() {
    std::vector<broken> out;
    // Archive layout (after the version is known).
    out.push_back({"AR-307", [](check3_rules& t) {
                       return t.fmu(good_xml, "", {{"model.png", "png"}});
                   }});
    out.push_back({"AR-308", [](check3_rules& t) {
                       return t.fmu(xml_for("check3_good"), "check3_good",
                                    {{"binaries/linux64/check3_good.so", library("check3_good"), 0100755}});
                   }});
    out.push_back({"AR-309", [](check3_rules& t) {
                       return t.fmu(good_xml, "", {{"sources/model.c", "int x;"}});
                   }});
    {
        flm::check::options schema = static_only();
        schema.schema_dir = FLM_SCHEMA3_DIR;
        out.push_back({"XS-301",
                       [](check3_rules& t) {
                           // The reader ignores an unknown attribute; the schema does not allow it.
                           return t.fmu(replace(good_xml, "modelName=\"check3\"",
                                                "modelName=\"check3\" color=\"red\""));
                       },
                       schema});
    }
    for (const auto& [rule, mutate] : xml_mutations)
        out.push_back({rule, [mutate = mutate](check3_rules& t) {
                           return t.fmu(mutate());
                       }});
    // Binary (the library is loaded: default options).
    auto binary = [&](const char* rule, const char* id, std::function<std::string()> xml = {}) {
        out.push_back({rule,
                       [id = std::string(id), xml](check3_rules& t) {
                           return t.fmu(xml ? replace(xml(), "check3_good", id) : xml_for(id), id);
                       },
                       with_binary()});
    };
    binary("CS-302", "check3_no_state", [] {
        return replace(good_xml, "canGetAndSetFMUState=\"false\"", "canGetAndSetFMUState=\"true\"");
    });
    out.push_back({"BI-301", [](check3_rules& t) { return t.fmu(good_xml); }, with_binary()});
    out.push_back({"BI-302",
                   [](check3_rules& t) {
                       return t.fmu(
                           good_xml, "",
                           {{"binaries/x86_64-linux/check3_good.so", "not a shared object", 0100755}});
                   },
                   with_binary()});
    binary("BI-303", "check3_no_dostep");
    binary("BI-304", "check3_bad_version");
    binary("BI-305", "check3_minimal");
    out.push_back({"PL-301",
                   [](check3_rules& t) {
                       return t.fmu(xml_for("check3_good"), "check3_good",
                                    {{"binaries/x86_64-windows/other.dll", "MZ"}});
                   },
                   with_binary()});
    out.push_back({"PL-302",
                   [](check3_rules& t) {
                       // An i386 DLL with the whole interface, in the 64-bit Windows folder.
                       return t.fmu(xml_for("check3_good"), "check3_good",
                                    {{"binaries/x86_64-windows/check3_good.dll",
                                      bin::pe_dll(false, 0x14c, bin::fmi3_functions())}});
                   },
                   with_binary()});
    out.push_back({"PL-303",
                   [](check3_rules& t) {
                       auto exports = bin::fmi3_functions();
                       exports.erase(std::find(exports.begin(), exports.end(), "fmi3DoStep"));
                       return t.fmu(
                           xml_for("check3_good"), "check3_good",
                           {{"binaries/x86_64-windows/check3_good.dll", bin::pe_dll(true, 0x8664, exports)}});
                   },
                   with_binary()});
    {
        flm::check::options floor = static_only();
        floor.glibc_floor = std::pair(2, 0); // every x86-64 library needs at least GLIBC_2.2.5
        floor.load_binary = true;
        out.push_back(
            {"PL-304",
             [](check3_rules& t) {
                 return t.fmu(
                     xml_for("check3_good"), "",
                     {{"binaries/aarch64-linux/check3_good.so",
                       bin::elf_shared_object({{"memcpy", "libc.so.6", "GLIBC_2.17"}}, 183), 0100755}});
             },
             floor});
    }
    binary("RT-301", "check3_null_instance");
    binary("RT-302", "check3_fail_init");
    binary("RT-303", "check3_fail_step");
    binary("RT-304", "check3_nan_output");
    binary("RT-305", "check3_fail_terminate");
    return out;
}

TEST_F(check3_rules, the_fmi3_family_cites_fmi3_sections_with_stable_ids) {
    std::size_t n = 0;
    for (const auto& r : flm::check::catalogue()) {
        if (!is_fmi3_rule(r))
            continue;
        ++n;
        const std::string id = r.id;
        EXPECT_EQ(id[3], '3') << id << ": the FMI 2.0 rule's number plus 300";
    }
    EXPECT_GE(n, 40u);
}

TEST_F(check3_rules, every_fmi3_rule_has_a_broken_fixture) {
    std::set<std::string> covered;
    for (const auto& b : broken_fixtures())
        covered.insert(b.rule);
    for (const auto& r : flm::check::catalogue()) {
        if (!is_fmi3_rule(r))
            continue;
        EXPECT_EQ(covered.count(r.id), 1u) << r.id << " has no broken fixture";
    }
}

TEST_F(check3_rules, each_broken_fixture_trips_exactly_its_rule) {
    for (const auto& b : broken_fixtures())
        flm::check::test::expect_only_rule(b.rule, b.build(*this), b.opts);
}

TEST_F(check3_rules, good_fixture_is_clean_with_schema_and_runs_the_whole_experiment) {
    flm::check::options o;
    o.schema_dir = FLM_SCHEMA3_DIR;
    const auto r = flm::check::run_check(fmu(xml_for("check3_good"), "check3_good"), o);
    EXPECT_TRUE(r.findings.empty()) << dump(r);
    ASSERT_TRUE(r.run.has_value()) << dump(r);
    EXPECT_TRUE(r.run->completed);
    EXPECT_EQ(r.run->steps, 10u); // DefaultExperiment 0..1, step 0.1
    EXPECT_EQ(r.run->ended, "stop time");
}

// The old behaviour: an FMI 3.0 FMU got one MD-002 finding ("fmiVersion is '3.0', not '2.0'") and
// exit 5, nothing else checked.
TEST_F(check3_rules, an_fmi3_fmu_is_checked_not_refused_with_md002) {
    const auto r = flm::check::run_check(fmu(xml_for("check3_good"), "check3_good"));
    EXPECT_EQ(ids(r).count("MD-002"), 0u) << dump(r);
    EXPECT_TRUE(r.clean()) << dump(r);
    const std::string text = dump(r);
    EXPECT_EQ(text.find("rules for FMI 2.0 only"), std::string::npos) << text;
    EXPECT_EQ(text.find("FMI 3.0 FMU"), std::string::npos) << text;
    const auto all = flm::check::catalogue();
    const auto family = std::count_if(all.begin(), all.end(), is_fmi3_rule);
    EXPECT_NE(text.find(": 0 errors, 0 warnings (" + std::to_string(family) + " rules): clean"),
              std::string::npos)
        << text;
}

// The old AR-008 said "binaries/x86_64-linux is not an FMI 2.0 platform folder" of every FMI 3.0 FMU.
TEST_F(check3_rules, fmi3_platform_tuples_are_no_layout_warning) {
    const auto r = flm::check::run_check(
        fmu(xml_for("check3_good"), "check3_good",
            {{"binaries/x86_64-windows/check3_good.dll", bin::pe_dll(true, 0x8664, bin::fmi3_functions())},
             {"binaries/aarch64-darwin/check3_good.dylib", "macho"},
             {"binaries/x86_64-windows-msvc140mt/check3_good.lib", "lib"},
             {"terminalsAndIcons/terminalsAndIcons.xml", "<x/>"},
             {"sources/buildDescription.xml", "<x/>"},
             {"documentation/index.html", "doc"},
             {"extra/tool/data.txt", "extra"}}));
    EXPECT_TRUE(r.findings.empty()) << dump(r);
    EXPECT_EQ(dump(r).find("not an FMI 2.0 platform folder"), std::string::npos);
    ASSERT_TRUE(r.run.has_value());
    EXPECT_TRUE(r.run->completed) << dump(r);
}

TEST_F(check3_rules, fmi2_platform_names_in_an_fmi3_fmu_say_the_fmi3_name) {
    const auto r = flm::check::run_check(
        fmu(good_xml, "",
            {{"binaries/win64/check3_good.dll", bin::pe_dll(true, 0x8664, bin::fmi3_functions())}}),
        static_only());
    EXPECT_NE(
        dump(r).find("WARNING AR-308 binaries/win64/check3_good.dll: binaries/win64 is an FMI 2.0 platform "
                     "name; FMI 3.0 names it binaries/x86_64-windows"),
        std::string::npos)
        << dump(r);
}

TEST_F(check3_rules, a_model_asking_to_stop_ends_the_run_cleanly) {
    const auto r = flm::check::run_check(fmu(xml_for("check3_stop"), "check3_stop"));
    EXPECT_TRUE(r.findings.empty()) << dump(r);
    ASSERT_TRUE(r.run.has_value());
    EXPECT_TRUE(r.run->completed);
    EXPECT_EQ(r.run->ended, "the FMU asked to stop");
    EXPECT_DOUBLE_EQ(r.run->end_time, 0.5); // the start of the step that asked (5 steps of 0.1)
    EXPECT_EQ(r.run->steps, 5u);
}

TEST_F(check3_rules, refused_features_are_warnings_and_skip_the_run) {
    // A Clock variable: the reader skips it, so the ModelStructure entry naming it cannot resolve.
    const auto xml =
        replace(replace(xml_for("check3_good"), end_of_variables,
                        "    <Clock name=\"tick\" valueReference=\"20\" causality=\"output\" "
                        "variability=\"discrete\" intervalVariability=\"constant\" "
                        "intervalDecimal=\"0.1\"/>\n" +
                            end_of_variables),
                "<Output valueReference=\"6\" dependencies=\"\"/>",
                "<Output valueReference=\"6\" dependencies=\"\"/><Output valueReference=\"20\"/>");
    const auto r = flm::check::run_check(fmu(xml, "check3_good"));
    EXPECT_EQ(ids(r), std::set<std::string>{"MD-325"}) << dump(r);
    EXPECT_TRUE(r.clean()) << dump(r);
    EXPECT_FALSE(r.run.has_value()) << dump(r);
    const std::string text = dump(r);
    EXPECT_NE(text.find("NOTE run stage skipped: the master cannot run the FMI 3.0 features above (MD-325)"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("1 MS-303/MD-318 findings not shown"), std::string::npos) << text;
}

// FMI 3.0 asks for every function of the interface (BI-305, a warning here); flm-cosim's loader
// also asks for the get/set of Float64, Int32, Boolean and String of every FMU: a run it would
// refuse is skipped with a NOTE, not reported as a violation.
TEST_F(check3_rules, an_fmu_the_master_does_not_load_is_a_note) {
    std::string xml = xml_for("check3_float64_only");
    for (const char* gone :
         {"    <Int32 name=\"count\" valueReference=\"6\" causality=\"output\" variability=\"discrete\"/>\n",
          "    <Boolean name=\"flag\" valueReference=\"7\" causality=\"parameter\" variability=\"fixed\" "
          "start=\"false\"/>\n",
          "    <String name=\"label\" valueReference=\"9\" causality=\"parameter\" "
          "variability=\"fixed\"><Start value=\"check\"/></String>\n",
          "    <Output valueReference=\"6\" dependencies=\"\"/>\n",
          "    <InitialUnknown valueReference=\"6\"/>\n"})
        xml = replace(xml, gone, "");
    const auto r = flm::check::run_check(fmu(xml, "check3_float64_only"));
    EXPECT_EQ(ids(r), std::set<std::string>{"BI-305"}) << dump(r);
    EXPECT_TRUE(r.clean()) << dump(r);
    EXPECT_FALSE(r.run.has_value()) << dump(r);
    EXPECT_NE(dump(r).find("NOTE run stage skipped: flm-cosim does not load the FMU ("), std::string::npos)
        << dump(r);
}

TEST_F(check3_rules, a_schema_folder_without_the_fmi3_xsd_is_a_usage_error) {
    flm::check::options o = static_only();
    o.schema_dir = FLM_SCHEMA_DIR; // FMI 2.0's
    try {
        flm::check::run_check(fmu(good_xml), o);
        FAIL() << "no error";
    } catch (const flm::master::error& e) {
        EXPECT_EQ(e.code(), flm::master::errc::usage);
        EXPECT_NE(std::string(e.what()).find("has no fmi3ModelDescription.xsd (the FMU is FMI 3.0)"),
                  std::string::npos)
            << e.what();
    }
}

std::vector<std::string> split(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

TEST_F(check3_rules, our_fmi3_fmus_are_clean_and_complete_their_run) {
    std::size_t checked = 0;
    for (const auto& id : split(FLM_CHECK_FMUS3)) {
        const auto file = fs::path(FLM_FMU3_DIR) / (id + ".fmu");
        if (!fs::exists(file))
            continue;
        ++checked;
        flm::check::options o;
        o.schema_dir = FLM_SCHEMA3_DIR;
        const auto r = flm::check::run_check(file, o);
        EXPECT_TRUE(r.findings.empty()) << dump(r); // nor a warning
        ASSERT_TRUE(r.run.has_value()) << dump(r);
        EXPECT_TRUE(r.run->completed) << dump(r);
    }
    if (checked == 0)
        GTEST_SKIP() << "no FMI 3.0 FMUs in " << FLM_FMU3_DIR;
}

TEST_F(check3_rules, foreign_style_fmi3_fixtures_pass_clean) {
    // Our raw-C fixtures export only the functions they need (BI-305, a warning); clocked3 and
    // scheduled3 use what the master refuses (MD-325, warnings); none has an error.
    const auto fixtures = split(FLM_FMI3_FIXTURES);
    if (fixtures.empty())
        GTEST_SKIP()
            << "the FMI 3.0 fixtures are not built in this tree (unit/master is not among FLM_TEST_DIRS)";
    for (const auto& id : fixtures) {
        const auto file = fs::path(FLM_FMI3_FIXTURE_DIR) / (id + ".fmu");
        ASSERT_TRUE(fs::exists(file)) << file;
        flm::check::options o;
        o.schema_dir = FLM_SCHEMA3_DIR;
        const auto r = flm::check::run_check(file, o);
        EXPECT_TRUE(r.clean()) << dump(r);
        const bool refused = id == "clocked3" || id == "scheduled3";
        EXPECT_EQ(ids(r).count("MD-325"), refused ? 1u : 0u) << dump(r);
        if (!refused) {
            ASSERT_TRUE(r.run.has_value()) << dump(r);
            EXPECT_TRUE(r.run->completed) << dump(r);
        }
    }
}

} // namespace
