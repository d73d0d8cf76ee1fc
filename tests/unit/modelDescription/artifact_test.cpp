// The real artifacts build/fmus/flm_test_lag.fmu and build/fmus/fmi3/flm_test_lag.fmu (STYLE
// 6.2.6): each zip holds exactly the four expected entries, the same binary and licence; the FMI 2.0
// modelDescription.xml, parsed back with libxml2, equals the compiled table of the same model
// (linked here from flm_test_lag_model); both are valid against their XSD; and the describe tool
// gives byte-identical XML on every run, identical to the zipped ones.

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <zip.h>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/model.hpp"
#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "xml_helpers.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using flm::fmu::initial_kind;
using flm_test::attr;
using flm_test::child;
using flm_test::children;

const std::string fmu_path = FLM_TEST_LAG_FMU;
const std::string fmu3_path = FLM_TEST_LAG_FMU3;
const std::string schema3_path = FLM_FMI3_SCHEMA;
const std::string staged_so = FLM_TEST_LAG_SO;
const std::string describe_tool = FLM_TEST_LAG_DESCRIBE;
const std::string schema_path = FLM_FMI2_SCHEMA;
const std::string project_version = FLM_PROJECT_VERSION;

struct zip_closer {
    void operator()(zip_t* z) const { zip_discard(z); }
};
using zip_ptr = std::unique_ptr<zip_t, zip_closer>;

// ZIP_RDONLY as the master opens FMUs. Not ZIP_CHECKCONS: libzip then rejects the archive that
// `cmake -E tar --format=zip` writes (error 21, "inconsistent": its local "UT" extra fields carry
// more timestamps than the central ones, as Info-ZIP does), although `unzip -t` accepts it.
zip_ptr open_fmu(const std::string& path = fmu_path) {
    int err = 0;
    zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &err);
    return zip_ptr(z);
}

std::optional<std::string> read_entry(zip_t* z, const char* name) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat(z, name, 0, &st) != 0 || (st.valid & ZIP_STAT_SIZE) == 0)
        return std::nullopt;
    zip_file_t* f = zip_fopen(z, name, 0);
    if (f == nullptr)
        return std::nullopt;
    std::string data(static_cast<std::size_t>(st.size), '\0');
    const zip_int64_t n = zip_fread(f, data.data(), st.size);
    zip_fclose(f);
    if (n < 0 || static_cast<zip_uint64_t>(n) != st.size)
        return std::nullopt;
    return data;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The zipped modelDescription.xml, read once.
const std::string& zipped_xml() {
    static const std::string xml = [] {
        const auto z = open_fmu();
        if (!z)
            return std::string();
        return read_entry(z.get(), "modelDescription.xml").value_or(std::string());
    }();
    return xml;
}

/// A default-constructed instance of the compiled model, as the describe tool makes it.
struct compiled {
    flm::fmu::model_info info = flm::fmu::describe_model();
    std::unique_ptr<flm::fmu::model> model = flm::fmu::create_model({});
    const flm::fmu::variable_table& table() const { return model->variables(); }
};

std::string start_text(const flm::fmu::binding& b) {
    switch (b.index()) {
    case 0:
        return flm::fmu::format_double(*std::get<double*>(b));
    case 1:
        return std::to_string(*std::get<int*>(b));
    case 2:
        return *std::get<bool*>(b) ? "true" : "false";
    default:
        return *std::get<std::string*>(b);
    }
}

// flm_test_lag links no third-party code: its only notice is the project's own licence.
TEST(Artifact, ZipHoldsExactlyTheFourEntries) {
    ASSERT_TRUE(fs::exists(fmu_path)) << fmu_path << " not built";
    const auto z = open_fmu();
    ASSERT_TRUE(z) << "libzip cannot open " << fmu_path;
    std::set<std::string> names;
    const zip_int64_t n = zip_get_num_entries(z.get(), 0);
    for (zip_int64_t i = 0; i < n; ++i)
        names.insert(zip_get_name(z.get(), static_cast<zip_uint64_t>(i), 0));
    EXPECT_EQ(names,
              (std::set<std::string>{"modelDescription.xml", "binaries/linux64/flm_test_lag.so",
                                     "documentation/index.html", "documentation/licenses/LICENSE.txt"}));
    EXPECT_EQ(n, 4);
}

TEST(Artifact, ZippedBinaryIsTheStagedBinary) {
    const auto z = open_fmu();
    ASSERT_TRUE(z);
    const auto so = read_entry(z.get(), "binaries/linux64/flm_test_lag.so");
    ASSERT_TRUE(so);
    EXPECT_GT(so->size(), 0U);
    EXPECT_EQ(so->substr(0, 4), "\x7f"
                                "ELF");
    EXPECT_TRUE(*so == read_file(staged_so)) << "the zip holds a different binary than " << staged_so;
}

TEST(Artifact, DocumentationNamesTheGuid) {
    const auto z = open_fmu();
    ASSERT_TRUE(z);
    const auto html = read_entry(z.get(), "documentation/index.html");
    ASSERT_TRUE(html);
    compiled c;
    EXPECT_NE(html->find(flm::fmu::interface_guid(c.info, c.table())), std::string::npos);
}

TEST(Artifact, ZippedXmlEqualsTheCompiledTable) {
    ASSERT_FALSE(zipped_xml().empty()) << "no modelDescription.xml in " << fmu_path;
    const auto doc = flm_test::parse_xml(zipped_xml());
    ASSERT_TRUE(doc) << "modelDescription.xml is not well-formed";
    xmlNode* root = xmlDocGetRootElement(doc.get());
    ASSERT_TRUE(flm_test::is_element(root, "fmiModelDescription"));

    compiled c;
    EXPECT_EQ(attr(root, "fmiVersion"), "2.0");
    EXPECT_EQ(attr(root, "guid"), flm::fmu::interface_guid(c.info, c.table()));
    EXPECT_EQ(attr(root, "modelName"), c.info.model_name);
    EXPECT_EQ(attr(root, "description"), c.info.description);
    EXPECT_EQ(attr(root, "version"), project_version);
    EXPECT_FALSE(attr(root, "generationDateAndTime"));
    EXPECT_EQ(attr(child(root, "CoSimulation"), "modelIdentifier"), "flm_test_lag");
    EXPECT_EQ(c.info.model_identifier, "flm_test_lag");

    const auto vars = children(child(root, "ModelVariables"), "ScalarVariable");
    const auto& entries = c.table().entries();
    ASSERT_EQ(vars.size(), entries.size());
    for (std::size_t k = 0; k < entries.size(); ++k) {
        const auto& s = entries[k].spec;
        SCOPED_TRACE(testing::Message() << "ScalarVariable " << k + 1 << " '" << s.name << "'");
        xmlNode* sv = vars[k];
        EXPECT_EQ(attr(sv, "name"), s.name);
        EXPECT_EQ(attr(sv, "valueReference"), std::to_string(s.value_reference));
        EXPECT_EQ(attr(sv, "causality"), std::string(to_string(s.causality)));
        EXPECT_EQ(attr(sv, "variability"), std::string(to_string(s.variability)));
        if (s.initial == initial_kind::unspecified) {
            EXPECT_FALSE(attr(sv, "initial"));
        } else {
            EXPECT_EQ(attr(sv, "initial"), std::string(to_string(s.initial)));
        }
        if (s.description.empty()) {
            EXPECT_FALSE(attr(sv, "description"));
        } else {
            EXPECT_EQ(attr(sv, "description"), s.description);
        }
        const auto typed = children(sv);
        ASSERT_EQ(typed.size(), 1U);
        EXPECT_EQ(flm_test::element_name(typed[0]), std::string(to_string(s.type)));
        const auto unit = attr(typed[0], "unit");
        EXPECT_EQ(unit.value_or(""), s.unit);
        EXPECT_EQ(attr(typed[0], "displayUnit").value_or(""), s.display_unit);
        EXPECT_EQ(attr(typed[0], "min").has_value(), s.min.has_value());
        if (s.min) {
            EXPECT_EQ(std::strtod(attr(typed[0], "min").value_or("x").c_str(), nullptr), *s.min);
        }
        EXPECT_EQ(attr(typed[0], "max").has_value(), s.max.has_value());
        if (s.max) {
            EXPECT_EQ(std::strtod(attr(typed[0], "max").value_or("x").c_str(), nullptr), *s.max);
        }

        const auto start = attr(typed[0], "start");
        const bool required = flm::fmu::start_required(s.causality, s.variability, s.initial);
        ASSERT_EQ(start.has_value(), required);
        if (!start)
            continue;
        if (s.type == flm::fmu::var_type::real) {
            const double want = *std::get<double*>(entries[k].ref);
            EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(start->c_str(), nullptr)),
                      std::bit_cast<std::uint64_t>(want))
                << "start '" << *start << "' vs " << want;
        } else {
            EXPECT_EQ(*start, start_text(entries[k].ref));
        }
    }

    // Outputs, in table order, with the declared dependencies as 1-based indices.
    const auto outs = children(child(child(root, "ModelStructure"), "Outputs"), "Unknown");
    std::size_t o = 0;
    for (std::size_t k = 0; k < entries.size(); ++k) {
        if (entries[k].spec.causality != flm::fmu::causality::output)
            continue;
        ASSERT_LT(o, outs.size());
        EXPECT_EQ(attr(outs[o], "index"), std::to_string(k + 1));
        std::string deps;
        for (const auto& d : entries[k].spec.dependencies) {
            if (!deps.empty())
                deps += ' ';
            deps += std::to_string(c.table().find(d) + 1);
        }
        EXPECT_EQ(attr(outs[o], "dependencies"), deps);
        ++o;
    }
    EXPECT_EQ(o, outs.size());
}

TEST(Artifact, ZippedXmlIsValidAgainstTheFmi2Schema) {
    if (!fs::exists(schema_path)) {
        const char* ci = std::getenv("CI");
        if (ci != nullptr && std::string(ci) == "true") {
            FAIL() << "CI=true but the FMI 2.0 schema is missing: " << schema_path;
        }
        GTEST_SKIP() << "FMI 2.0 schema not found at " << schema_path
                     << " (the ../shared folder is absent); XSD validation skipped";
    }
    ASSERT_FALSE(zipped_xml().empty());
    const auto doc = flm_test::parse_xml(zipped_xml());
    ASSERT_TRUE(doc);
    EXPECT_EQ(flm_test::xsd_errors(schema_path, doc.get()), "");
}

/// Runs the describe tool, returns its exit status (or -1 if it could not be started).
int run_describe(const fs::path& xml_out, const char* option = "--xml") {
    std::vector<std::string> args = {describe_tool, option,          xml_out.string(),
                                     "--version",   project_version, "--model-identifier",
                                     "flm_test_lag"};
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, describe_tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        return -1;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Artifact, TwoBuildsGiveByteIdenticalXml) {
    const fs::path dir =
        fs::temp_directory_path() / std::string("flm_md_artifact_").append(std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path a = dir / "a.xml";
    const fs::path b = dir / "b.xml";
    ASSERT_EQ(run_describe(a), 0) << describe_tool;
    ASSERT_EQ(run_describe(b), 0) << describe_tool;
    const std::string xa = read_file(a);
    const std::string xb = read_file(b);
    fs::remove_all(dir);
    ASSERT_FALSE(xa.empty());
    EXPECT_TRUE(xa == xb) << "two runs of the describe tool differ";
    EXPECT_TRUE(xa == zipped_xml()) << "the describe tool's XML differs from the zipped modelDescription.xml";
}

// ---- the FMI 3.0 twin ----------------------------------------------------------------------

std::set<std::string> entry_names(zip_t* z) {
    std::set<std::string> names;
    const zip_int64_t n = zip_get_num_entries(z, 0);
    for (zip_int64_t i = 0; i < n; ++i)
        names.insert(zip_get_name(z, static_cast<zip_uint64_t>(i), 0));
    return names;
}

TEST(Artifact, Fmi3ZipHoldsExactlyTheFourEntriesTheSameBinaryAndLicence) {
    ASSERT_TRUE(fs::exists(fmu3_path)) << fmu3_path << " not built";
    const auto z = open_fmu(fmu3_path);
    ASSERT_TRUE(z) << "libzip cannot open " << fmu3_path;
    EXPECT_EQ(entry_names(z.get()),
              (std::set<std::string>{"modelDescription.xml", "binaries/x86_64-linux/flm_test_lag.so",
                                     "documentation/index.html", "documentation/licenses/LICENSE.txt"}));
    const auto so = read_entry(z.get(), "binaries/x86_64-linux/flm_test_lag.so");
    ASSERT_TRUE(so);
    EXPECT_TRUE(*so == read_file(staged_so)) << "the FMI 3.0 archive holds another binary than " << staged_so;
    const auto z2 = open_fmu();
    ASSERT_TRUE(z2);
    EXPECT_EQ(read_entry(z2.get(), "documentation/index.html"),
              read_entry(z.get(), "documentation/index.html"));
}

TEST(Artifact, Fmi3ZippedXmlIsTheDescribedOneValidAndCarriesTheToken) {
    const auto z = open_fmu(fmu3_path);
    ASSERT_TRUE(z);
    const auto xml = read_entry(z.get(), "modelDescription.xml");
    ASSERT_TRUE(xml);
    const auto doc = flm_test::parse_xml(*xml);
    ASSERT_TRUE(doc);
    xmlNode* root = xmlDocGetRootElement(doc.get());
    compiled c;
    EXPECT_EQ(attr(root, "fmiVersion"), "3.0");
    EXPECT_EQ(attr(root, "instantiationToken"),
              flm::fmu::interface_guid(c.info, c.table(), flm::fmu::fmi_standard::fmi3));
    EXPECT_EQ(attr(child(root, "CoSimulation"), "modelIdentifier"), "flm_test_lag");

    const fs::path dir =
        fs::temp_directory_path() / std::string("flm_md_artifact3_").append(std::to_string(::getpid()));
    fs::create_directories(dir);
    ASSERT_EQ(run_describe(dir / "a.xml", "--fmi3-xml"), 0) << describe_tool;
    const std::string described = read_file(dir / "a.xml");
    fs::remove_all(dir);
    EXPECT_TRUE(described == *xml) << "the describe tool's FMI 3.0 XML differs from the zipped one";

    if (!fs::exists(schema3_path)) {
        const char* ci = std::getenv("CI");
        if (ci != nullptr && std::string(ci) == "true")
            FAIL() << "CI=true but the FMI 3.0 schema is missing: " << schema3_path;
        GTEST_SKIP() << "FMI 3.0 schema not found at " << schema3_path << "; XSD validation skipped";
    }
    EXPECT_EQ(flm_test::xsd_errors(schema3_path, doc.get()), "");
}

TEST(Artifact, DocumentationNamesBothTokens) {
    const auto z = open_fmu();
    ASSERT_TRUE(z);
    const auto html = read_entry(z.get(), "documentation/index.html");
    ASSERT_TRUE(html);
    compiled c;
    EXPECT_NE(html->find(flm::fmu::interface_guid(c.info, c.table(), flm::fmu::fmi_standard::fmi3)),
              std::string::npos);
    EXPECT_NE(html->find("FMI 3.0"), std::string::npos);
}

} // namespace
