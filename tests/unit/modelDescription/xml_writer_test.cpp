// modelDescription.xml writer (STYLE 6.2, 6.7): escaping, exact number round trip, ModelStructure,
// UnitDefinitions, no timestamp, byte-stable output, XSD validity. Every document is parsed back
// with libxml2, i.e. checked as an importer would read it, not by string matching.

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "model_description_writer.hpp"
#include "test_models.hpp"
#include "xml_helpers.hpp"

namespace {

using flm::fmu::initial_kind;
using flm::fmu::variability;
using flm_test::attr;
using flm_test::child;
using flm_test::children;
using flm_test::open_model;

const flm::fmu::generation_info gen{"0.1.0", "flm-fmu 0.1.0", "", ""}; // no copyright or licence attributes

std::string write(const open_model& m, const flm::fmu::model_info& info = flm_test::small_info()) {
    return flm::fmu::write_model_description(info, m.variables(), gen);
}

xmlNode* root_of(const flm_test::doc_ptr& d) {
    return d ? xmlDocGetRootElement(d.get()) : nullptr;
}

/// The ScalarVariable named `name`, or nullptr.
xmlNode* scalar(xmlNode* root, const std::string& name) {
    for (xmlNode* sv : children(child(root, "ModelVariables"), "ScalarVariable")) {
        if (attr(sv, "name") == name)
            return sv;
    }
    return nullptr;
}

/// The type element (Real/Integer/Boolean/String) inside a ScalarVariable.
xmlNode* type_element(xmlNode* sv) {
    const auto all = children(sv);
    return all.size() == 1 ? all.front() : nullptr;
}

std::vector<unsigned long> indices(const std::string& list) {
    std::vector<unsigned long> out;
    std::istringstream in(list);
    for (unsigned long i = 0; in >> i;)
        out.push_back(i);
    return out;
}

/// "p<k>" (built with append: GCC 12 -O3 gives a false -Wrestrict on "p" + std::string).
std::string pname(std::size_t k) {
    return std::string("p").append(std::to_string(k));
}

std::string schema_path() {
    return FLM_FMI2_SCHEMA;
}

// ----- escaping ------------------------------------------------------------------------------

TEST(XmlWriter, MarkupCharactersAndUtf8ComeBackIntact) {
    const std::string nasty = "a < b && c > d, \"quoted\" 'apostrophe' \xC3\xBC\xC3\x9F \xCE\xBC"
                              "s \xE2\x9C\x93 "
                              "\xE6\x97\xA5\xE6\x9C\xAC \xF0\x9F\x98\x80 %s %d &amp; ]]> <!-- -->";
    open_model m;
    m.s[0] = nasty;
    m.parameter("text", &m.s[0]).describe(nasty);
    m.parameter("gain", &m.r[0]).describe("K < 1 & K > 0");
    auto info = flm_test::small_info();
    info.description = nasty;
    info.model_name = "name <&> \"x\"";
    const std::string xml = write(m, info);

    // Escaped in the bytes: no raw '<' or '&' can survive inside an attribute.
    EXPECT_NE(xml.find("&lt;"), std::string::npos);
    EXPECT_NE(xml.find("&amp;amp;"), std::string::npos);

    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc) << "not well-formed:\n" << xml;
    xmlNode* root = root_of(doc);
    EXPECT_EQ(attr(root, "description"), nasty);
    EXPECT_EQ(attr(root, "modelName"), info.model_name);
    xmlNode* text = scalar(root, "text");
    ASSERT_NE(text, nullptr);
    EXPECT_EQ(attr(text, "description"), nasty);
    EXPECT_EQ(attr(type_element(text), "start"), nasty); // String start value
    EXPECT_EQ(attr(scalar(root, "gain"), "description"), "K < 1 & K > 0");
}

TEST(XmlWriter, WhitespaceInDescriptionsSurvivesAttributeNormalisation) {
    // XML parsers replace literal tab/newline in attribute values by spaces, so the writer must
    // emit them as character references (&#9; &#10; &#13;).
    const std::string multi = "first line\nsecond\tline\r\nend";
    open_model m;
    m.parameter("p", &m.r[0]).describe(multi);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    EXPECT_EQ(attr(scalar(root_of(doc), "p"), "description"), multi);
}

// ----- numbers -------------------------------------------------------------------------------

const std::vector<double>& round_trip_values() {
    static const std::vector<double> v = {0.1,
                                          1 / 3.,
                                          -1 / 3.,
                                          1e-300,
                                          5e-324,
                                          -0.0,
                                          0.0,
                                          123456789.123456789,
                                          0.00768, // the paper's values
                                          673.0769230769231,
                                          -35.1667,
                                          -1281.77,
                                          1e22,
                                          1e21,
                                          9007199254740993.0,
                                          DBL_MAX,
                                          -DBL_MAX,
                                          DBL_MIN,
                                          std::numeric_limits<double>::denorm_min(),
                                          std::nextafter(1.0, 2.0),
                                          std::nextafter(0.1, 0.0),
                                          2.5e-308};
    return v;
}

bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST(XmlWriter, StartValuesRoundTripExactly) {
    const auto& values = round_trip_values();
    std::vector<double> storage(values); // bound members, declared before the model that points at them
    open_model m;
    for (std::size_t k = 0; k < storage.size(); ++k) {
        m.parameter(pname(k), &storage[k]);
    }
    const std::string xml = write(m);
    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc);
    for (std::size_t k = 0; k < values.size(); ++k) {
        const auto start = attr(type_element(scalar(root_of(doc), pname(k))), "start");
        ASSERT_TRUE(start) << "p" << k;
        const double back = std::strtod(start->c_str(), nullptr);
        EXPECT_TRUE(same_bits(back, values[k])) << "value " << values[k] << " written as '" << *start << "'";
    }
}

TEST(XmlWriter, CopyrightAndLicenseAttributesOfEveryFlmFmu) {
    open_model m;
    const auto doc = flm_test::parse_xml(flm::fmu::write_model_description(
        flm_test::small_info(), m.variables(), flm::fmu::flm_generation_info("9.8.7")));
    ASSERT_TRUE(doc);
    const auto copyright = attr(root_of(doc), "copyright");
    const auto license = attr(root_of(doc), "license");
    ASSERT_TRUE(copyright && license);
    EXPECT_NE(copyright->find("the flm-fmu authors"), std::string::npos) << *copyright;
    EXPECT_EQ(license->rfind("BSD-2-Clause", 0), 0U) << *license;
    EXPECT_EQ(attr(root_of(doc), "version"), std::optional<std::string>("9.8.7"));
    EXPECT_EQ(attr(root_of(doc), "generationTool"), std::optional<std::string>("flm-fmu 9.8.7"));
    // Without them (a plain generation_info) the attributes are left out, not written empty.
    const auto bare = flm_test::parse_xml(write(m));
    EXPECT_FALSE(attr(root_of(bare), "copyright"));
}

TEST(XmlWriter, MinMaxAndExperimentRoundTripExactly) {
    open_model m;
    m.r[0] = 0.5;
    m.parameter("p", &m.r[0]).min(1 / 3.).max(673.0769230769231);
    auto info = flm_test::small_info();
    info.experiment = {0.1, 1 / 3., 1e-300, 0.00768};
    const auto doc = flm_test::parse_xml(write(m, info));
    ASSERT_TRUE(doc);
    xmlNode* real = type_element(scalar(root_of(doc), "p"));
    EXPECT_TRUE(same_bits(std::strtod(attr(real, "min").value_or("x").c_str(), nullptr), 1 / 3.));
    EXPECT_TRUE(same_bits(std::strtod(attr(real, "max").value_or("x").c_str(), nullptr), 673.0769230769231));
    xmlNode* exp = child(root_of(doc), "DefaultExperiment");
    EXPECT_TRUE(same_bits(std::strtod(attr(exp, "startTime").value_or("x").c_str(), nullptr), 0.1));
    EXPECT_TRUE(same_bits(std::strtod(attr(exp, "stopTime").value_or("x").c_str(), nullptr), 1 / 3.));
    EXPECT_TRUE(same_bits(std::strtod(attr(exp, "tolerance").value_or("x").c_str(), nullptr), 1e-300));
    EXPECT_TRUE(same_bits(std::strtod(attr(exp, "stepSize").value_or("x").c_str(), nullptr), 0.00768));
}

TEST(FormatDouble, KnownSpellings) {
    EXPECT_EQ(flm::fmu::format_double(0.1), "0.1");
    EXPECT_EQ(flm::fmu::format_double(1 / 3.), "0.3333333333333333");
    EXPECT_EQ(flm::fmu::format_double(1e-300), "1e-300");
    EXPECT_EQ(flm::fmu::format_double(5e-324), "5e-324");
    EXPECT_EQ(flm::fmu::format_double(-0.0), "-0");
    EXPECT_EQ(flm::fmu::format_double(0.0), "0");
    EXPECT_EQ(flm::fmu::format_double(1.0), "1");
    EXPECT_EQ(flm::fmu::format_double(123456789.123456789), "123456789.12345679");
    EXPECT_EQ(flm::fmu::format_double(0.00768), "0.00768");
    EXPECT_EQ(flm::fmu::format_double(673.0769230769231), "673.0769230769231");
    // xs:double spellings of the special values.
    EXPECT_EQ(flm::fmu::format_double(std::numeric_limits<double>::infinity()), "INF");
    EXPECT_EQ(flm::fmu::format_double(-std::numeric_limits<double>::infinity()), "-INF");
    EXPECT_EQ(flm::fmu::format_double(std::numeric_limits<double>::quiet_NaN()), "NaN");
}

/// Significant decimal digits in a to_chars/printf spelling ("1.25e-05" -> 3).
int significant_digits(const std::string& s) {
    std::string mant = s.substr(0, s.find_first_of("eE"));
    std::string digits;
    for (const char c : mant) {
        if (c >= '0' && c <= '9')
            digits += c;
    }
    const auto first = digits.find_first_not_of('0');
    if (first == std::string::npos)
        return 1;
    digits = digits.substr(first);
    const auto last = digits.find_last_not_of('0');
    return static_cast<int>(last + 1);
}

TEST(FormatDouble, ShortestRoundTripOnManyValues) {
    std::mt19937_64 rng(20240601); // fixed seed: the same values on every run
    std::vector<double> values = round_trip_values();
    for (int k = 0; k < 3000; ++k) {
        const double v = std::bit_cast<double>(rng());
        if (std::isfinite(v))
            values.push_back(v);
    }
    std::uniform_real_distribution<double> unit(-1000.0, 1000.0);
    for (int k = 0; k < 1000; ++k)
        values.push_back(unit(rng));
    for (const double v : values) {
        const std::string s = flm::fmu::format_double(v);
        ASSERT_TRUE(same_bits(std::strtod(s.c_str(), nullptr), v)) << s;
        // Shortest: p_min = fewest significant digits that read back to v. A spelling with a
        // point or an exponent has exactly p_min digits; a plain integer spelling ("964114389931801728")
        // may carry more digits as place holders, but is then no longer than the p_min-digit
        // scientific spelling (to_chars picks the fewest characters).
        int p_min = 1;
        char sci[64];
        for (; p_min <= 17; ++p_min) {
            std::snprintf(sci, sizeof sci, "%.*e", p_min - 1, v);
            if (same_bits(std::strtod(sci, nullptr), v))
                break;
        }
        if (s.find_first_of(".eE") != std::string::npos) {
            EXPECT_EQ(significant_digits(s), p_min) << s << " vs " << sci;
        } else {
            EXPECT_LE(s.size(), std::strlen(sci)) << s << " vs " << sci;
        }
    }
}

// ----- ModelStructure ------------------------------------------------------------------------

// Declaration order (1-based ModelVariables index in brackets):
//   p [1] parameter, u1 [2] input, y1 [3] output (no feedthrough), c [4] calculatedParameter,
//   u2 [5] input, y2 [6] output <- u2, u1, l [7] local, y3 [8] output initial=exact,
//   y4 [9] output initial=approx <- u1, yd [10] discrete output, c2 [11] calculatedParameter approx
void declare_structure_model(open_model& m) {
    m.r[7] = 1.5;
    m.r[8] = 2.5;
    m.r[10] = 3.5;
    m.parameter("p", &m.r[0]);
    m.input("u1", &m.r[1]);
    m.output("y1", &m.r[2]);
    m.calculated_parameter("c", &m.r[3]);
    m.input("u2", &m.r[4]);
    m.output("y2", &m.r[5]).depends_on({"u2", "u1"});
    m.local("l", &m.r[6]);
    m.output("y3", &m.r[7]).initial(initial_kind::exact);
    m.output("y4", &m.r[8]).initial(initial_kind::approx).depends_on({"u1"});
    m.output("yd", &m.r[9]).variability(variability::discrete);
    m.calculated_parameter("c2", &m.r[10]).initial(initial_kind::approx);
}

TEST(XmlWriter, OutputsListEveryOutputWithOneBasedIndicesAndDependencies) {
    open_model m;
    declare_structure_model(m);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    xmlNode* outputs = child(child(root_of(doc), "ModelStructure"), "Outputs");
    ASSERT_NE(outputs, nullptr);
    const auto unknowns = children(outputs, "Unknown");
    ASSERT_EQ(unknowns.size(), 5U);
    const unsigned long expected_index[] = {3, 6, 8, 9, 10};
    const std::vector<std::vector<unsigned long>> expected_deps = {{}, {2, 5}, {}, {2}, {}};
    for (std::size_t k = 0; k < unknowns.size(); ++k) {
        SCOPED_TRACE(k);
        EXPECT_EQ(attr(unknowns[k], "index"), std::to_string(expected_index[k]));
        const auto deps = attr(unknowns[k], "dependencies");
        ASSERT_TRUE(deps) << "dependencies attribute must be present (\"\" = no direct feedthrough)";
        auto got = indices(*deps);
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, expected_deps[k]);
        if (expected_deps[k].empty()) {
            EXPECT_EQ(*deps, "");
        }
    }
    // Each index points at a ScalarVariable with causality="output", and each dependency at an input.
    const auto vars = children(child(root_of(doc), "ModelVariables"), "ScalarVariable");
    for (xmlNode* u : unknowns) {
        const auto i = std::stoul(attr(u, "index").value());
        ASSERT_GE(i, 1U);
        ASSERT_LE(i, vars.size());
        EXPECT_EQ(attr(vars[i - 1], "causality"), "output");
        for (const auto d : indices(attr(u, "dependencies").value())) {
            ASSERT_GE(d, 1U);
            ASSERT_LE(d, vars.size());
            EXPECT_EQ(attr(vars[d - 1], "causality"), "input");
        }
    }
}

TEST(XmlWriter, InitialUnknownsAreCalculatedOutputsAndCalculatedParametersAscending) {
    open_model m;
    declare_structure_model(m);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    xmlNode* iu = child(child(root_of(doc), "ModelStructure"), "InitialUnknowns");
    ASSERT_NE(iu, nullptr);
    std::vector<unsigned long> got;
    for (xmlNode* u : children(iu, "Unknown")) {
        got.push_back(std::stoul(attr(u, "index").value()));
        EXPECT_FALSE(attr(u, "dependencies"))
            << "InitialUnknown " << got.back() << " has a dependencies attribute";
        EXPECT_FALSE(attr(u, "dependenciesKind"));
    }
    // y1 (3, calculated), c (4), y2 (6, calculated), y4 (9, approx), yd (10, calculated), c2 (11).
    // Not: y3 (exact), inputs, parameters, the local.
    EXPECT_EQ(got, (std::vector<unsigned long>{3, 4, 6, 9, 10, 11}));
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
}

TEST(XmlWriter, NoOutputsMeansNoOutputsElement) {
    open_model m;
    m.parameter("p", &m.r[0]);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    xmlNode* ms = child(root_of(doc), "ModelStructure");
    ASSERT_NE(ms, nullptr);
    EXPECT_EQ(child(ms, "Outputs"), nullptr);
    EXPECT_EQ(child(ms, "InitialUnknowns"), nullptr);
}

TEST(XmlWriter, StartAttributeExactlyWhereTheRulesRequireIt) {
    open_model m;
    declare_structure_model(m);
    m.parameter("n", &m.i[0]);
    m.parameter("flag", &m.b[0]);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    for (const auto& v : m.variables().entries()) {
        SCOPED_TRACE(v.spec.name);
        xmlNode* sv = scalar(root_of(doc), v.spec.name);
        ASSERT_NE(sv, nullptr);
        const bool required = flm::fmu::start_required(v.spec.causality, v.spec.variability, v.spec.initial);
        EXPECT_EQ(attr(type_element(sv), "start").has_value(), required);
        EXPECT_EQ(attr(sv, "initial").has_value(), v.spec.initial != initial_kind::unspecified);
    }
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "y3")), "start"), "1.5");
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "c2")), "start"), "3.5");
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "flag")), "start"), "false");
}

// ----- UnitDefinitions -----------------------------------------------------------------------

TEST(XmlWriter, UnitDefinitionsHoldEveryUsedUnitAndOnlyThose) {
    open_model m;
    m.parameter("a", &m.r[0]).unit("rad").display_unit("deg");
    m.parameter("b", &m.r[1]).unit("rad");
    m.parameter("t", &m.r[2]).unit("s");
    m.output("tau", &m.r[3]).unit("N.m");
    m.parameter("plain", &m.r[4]);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    std::vector<std::string> names;
    xmlNode* ud = child(root_of(doc), "UnitDefinitions");
    ASSERT_NE(ud, nullptr);
    for (xmlNode* u : children(ud, "Unit"))
        names.push_back(attr(u, "name").value_or("?"));
    std::vector<std::string> sorted = names;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<std::string>{"N.m", "rad", "s"}));
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size())
        << "a unit listed twice";

    // Every unit= / displayUnit= attribute resolves inside UnitDefinitions.
    for (xmlNode* sv : children(child(root_of(doc), "ModelVariables"), "ScalarVariable")) {
        xmlNode* t = type_element(sv);
        const auto unit = attr(t, "unit");
        if (!unit)
            continue;
        xmlNode* def = nullptr;
        for (xmlNode* u : children(ud, "Unit")) {
            if (attr(u, "name") == *unit)
                def = u;
        }
        ASSERT_NE(def, nullptr) << *unit;
        if (const auto du = attr(t, "displayUnit")) {
            bool found = false;
            for (xmlNode* d : children(def, "DisplayUnit"))
                found = found || attr(d, "name") == *du;
            EXPECT_TRUE(found) << *du;
        }
    }
    // Exponents of one unit: N.m = kg.m2.s-2.
    for (xmlNode* u : children(ud, "Unit")) {
        if (attr(u, "name") != "N.m")
            continue;
        xmlNode* base = child(u, "BaseUnit");
        EXPECT_EQ(attr(base, "kg"), "1");
        EXPECT_EQ(attr(base, "m"), "2");
        EXPECT_EQ(attr(base, "s"), "-2");
        EXPECT_FALSE(attr(base, "rad"));
    }
}

TEST(XmlWriter, NoUnitsMeansNoUnitDefinitions) {
    open_model m;
    m.parameter("p", &m.r[0]);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    EXPECT_EQ(child(root_of(doc), "UnitDefinitions"), nullptr);
}

// ----- reproducibility -----------------------------------------------------------------------

TEST(XmlWriter, NoTimestamp) {
    open_model m;
    declare_structure_model(m);
    const std::string xml = write(m);
    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc);
    EXPECT_FALSE(attr(root_of(doc), "generationDateAndTime"));
    EXPECT_EQ(xml.find("generationDateAndTime"), std::string::npos);
}

TEST(XmlWriter, WritingTwiceGivesIdenticalBytes) {
    open_model a;
    declare_structure_model(a);
    open_model b; // a separately constructed model with the same table
    declare_structure_model(b);
    const std::string first = write(a);
    EXPECT_EQ(write(a), first);
    EXPECT_EQ(write(b), first);
}

TEST(XmlWriter, InvalidTableIsRefused) {
    open_model m;
    m.parameter("p", &m.r[0]).unit("furlong");
    EXPECT_THROW((void)write(m), flm::fmu::declaration_error);
}

// ----- tables validate() accepts must give schema-valid XML ----------------------------------

// Regression (found by this suite): Integer min/max were written with the shortest double
// spelling, "1e+05", which is not an xs:int (FMI 2.0 XSD).
TEST(XmlWriter, IntegerMinMaxAreWrittenAsXsInt) {
    open_model m;
    m.parameter("n", &m.i[0]).min(-100000).max(100000);
    m.parameter("k", &m.i[1]).min(0).max(2147483647.0);
    const auto doc = flm_test::parse_xml(write(m));
    ASSERT_TRUE(doc);
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "n")), "min"), "-100000");
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "n")), "max"), "100000");
    EXPECT_EQ(attr(type_element(scalar(root_of(doc), "k")), "max"), "2147483647");
}

// Regression: an Integer bound that is not a whole number in int range (0.5, 1e10) must be a
// declaration_error, not min="0.5" / max="1e+10" that the FMI 2.0 XSD rejects.
TEST(XmlWriter, NonIntegralOrOutOfRangeIntegerBoundIsRejected) {
    {
        open_model m;
        m.parameter("n", &m.i[0]).min(0.5);
        EXPECT_THROW((void)write(m), flm::fmu::declaration_error);
    }
    {
        open_model m;
        m.parameter("n", &m.i[0]).max(1e10);
        EXPECT_THROW((void)write(m), flm::fmu::declaration_error);
    }
}

// Regression: min/max on a Boolean or String variable (attributes the FMI 2.0 XSD does not allow)
// must be refused; either a declaration_error or no min/max attribute in the XML passes.
TEST(XmlWriter, NoMinMaxOnBooleanOrString) {
    open_model m;
    m.parameter("flag", &m.b[0]).min(0);
    m.parameter("text", &m.s[0]).max(1);
    std::string xml;
    try {
        xml = write(m);
    } catch (const flm::fmu::declaration_error&) {
        return; // rejected at declaration: fine
    }
    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc);
    for (const char* name : {"flag", "text"}) {
        xmlNode* t = type_element(scalar(root_of(doc), name));
        EXPECT_FALSE(attr(t, "min")) << name;
        EXPECT_FALSE(attr(t, "max")) << name;
    }
}

// Regression: a C0 control character (here U+0001) in a String start value or a description
// would make modelDescription.xml ill-formed (XML 1.0 forbids it even as &#1;): it must be a
// declaration_error naming the variable, or a document that still parses.
TEST(XmlWriter, ControlCharacterNeverMakesTheXmlIllFormed) {
    open_model m;
    m.s[0] = "a\x01z";
    m.parameter("text", &m.s[0]).describe("bell \x07");
    std::string xml;
    try {
        xml = write(m);
    } catch (const flm::fmu::declaration_error& e) {
        EXPECT_NE(std::string(e.what()).find("'text'"), std::string::npos) << e.what();
        return;
    }
    EXPECT_TRUE(flm_test::parse_xml(xml)) << "ill-formed XML written for a table validate() accepted";
}

// ----- schema --------------------------------------------------------------------------------

TEST(XmlWriter, ValidAgainstTheFmi2Schema) {
    if (!std::filesystem::exists(schema_path())) {
        const char* ci = std::getenv("CI");
        if (ci != nullptr && std::string(ci) == "true")
            FAIL() << "CI=true but no FMI 2.0 schema at " << schema_path();
        GTEST_SKIP() << "FMI 2.0 schema not found at " << schema_path()
                     << " (../shared absent): XSD check skipped";
    }
    open_model m;
    declare_structure_model(m);
    m.parameter("n", &m.i[0]).min(-3).max(7);
    m.parameter("flag", &m.b[0]);
    m.s[0] = "a <&> b";
    m.parameter("label", &m.s[0]).describe("\"quoted\" \xC3\xBC");
    m.tunable_parameter("angle", &m.r[12]).unit("rad").display_unit("deg").min(-1).max(1);
    m.output("torque", &m.r[13]).unit("N.m").depends_on({"u1"});
    auto info = flm_test::small_info();
    info.experiment.tolerance = 1e-6;
    info.extra_log_categories = {{"logModel", "model <messages>"}};
    const std::string xml = write(m, info);
    const auto doc = flm_test::parse_xml(xml);
    ASSERT_TRUE(doc);
    EXPECT_EQ(flm_test::xsd_errors(schema_path(), doc.get()), "") << xml;
}

} // namespace
