// Malformed and hostile FMU files against the flm-cosim command line.
//
// Every case builds its .fmu at run time around one good raw-C binary (tests/fixtures/guid_checker,
// which checks its GUID like a real FMU) and runs `simulate`, `run` (through a one-component .ssd),
// `info` and `check` as subprocesses, each in a fresh working folder with TMPDIR pointing at a
// fresh, empty folder. For each it asserts: the documented exit code, a message on stderr naming
// the .fmu file and a phrase distinctive of the problem, no result file, TMPDIR empty again, and
// nothing new anywhere else in the case folder (which is where a `..` or absolute entry would land).

#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "../unit/master/test_support.hpp"
#include "zip_building.hpp"

namespace flm::hardening {
namespace {

namespace fs = std::filesystem;
using master::test::zip_entry;

constexpr int exit_bad_input = 3; // archive and XML problems (master/app/main.cpp)
constexpr int exit_fmu_error = 4; // the binary cannot be loaded or the FMU refuses (load or fmi2 status)
constexpr int exit_violations = 5;
constexpr std::uint64_t max_entry_size = std::uint64_t{1} << 30; // fmu_archive.hpp archive_limits

const std::string good_xml = read_bytes(FLM_GUID_CHECKER_XML);
const std::string good_so = read_bytes(FLM_GUID_CHECKER_SO);
const std::string so_entry = "binaries/linux64/guid_checker.so";

/// The folders of one case: the .fmu (and the .ssd) in fmu/, the commands run in cwd/ with TMPDIR=tmp/.
struct case_dirs {
    fs::path root, fmu_dir, cwd, tmp, log;
    fs::path fmu() const { return fmu_dir / "hostile.fmu"; }
    fs::path ssd() const { return fmu_dir / "system.ssd"; }
};

zip_entry raw(std::string name, std::string data) {
    zip_entry e;
    e.name = std::move(name);
    e.data = std::move(data);
    return e;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    if (pos == std::string::npos)
        throw std::runtime_error("test bug: '" + from + "' is not in the text");
    return text.replace(pos, from.size(), to);
}

void good_archive_with(const fs::path& file, const std::string& xml, std::vector<libzip_entry> extra = {}) {
    std::vector<libzip_entry> e = {entry("modelDescription.xml", xml), entry(so_entry, good_so)};
    e.insert(e.end(), extra.begin(), extra.end());
    write_libzip(file, e);
}

void raw_archive_with(const fs::path& file, std::vector<zip_entry> extra) {
    std::vector<zip_entry> e = {raw("modelDescription.xml", good_xml), raw(so_entry, good_so)};
    e.insert(e.end(), extra.begin(), extra.end());
    master::test::write_zip(file, e);
}

/// What a command must do with the case's file.
struct expectation {
    int code;
    std::string phrase; ///< distinctive of the problem, on stderr (or stdout for check)
};

struct hostile_case {
    std::string name;
    std::function<void(const case_dirs&)> build;
    expectation load; ///< simulate and run: the file cannot be used
    bool info_reads;  ///< info runs no FMU code: problems of the binary pass it (exit 0)
    std::string check_rule;
};
// GoogleTest prints a parameter into the CTest name: the case's name, not its bytes (which hold
// addresses and change with every build).
void PrintTo(const hostile_case& c, std::ostream* os) {
    *os << c.name;
}

expectation archive_error(const std::string& phrase) {
    return {exit_bad_input, phrase};
}
expectation xml_error(const std::string& phrase) {
    return {exit_bad_input, phrase};
}
expectation fmu_error(const std::string& phrase) {
    return {exit_fmu_error, phrase};
}

std::string xml_with_doctype(const std::string& doctype) {
    return replaced(good_xml, "<fmiModelDescription", doctype + "\n<fmiModelDescription");
}

std::vector<hostile_case> cases() {
    std::vector<hostile_case> c;
    // ---- the archive ----
    c.push_back({"truncated_zip",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(), good_xml);
                     const std::string bytes = read_bytes(d.fmu());
                     write_bytes(d.fmu(), bytes.substr(0, bytes.size() * 6 / 10));
                 },
                 archive_error("not a readable zip archive"), false, "AR-001"});
    c.push_back({"not_a_zip", [](const case_dirs& d) { write_bytes(d.fmu(), good_xml); },
                 archive_error("not a readable zip archive"), false, "AR-001"});
    c.push_back({"empty_file", [](const case_dirs& d) { write_bytes(d.fmu(), ""); },
                 archive_error("not a readable zip archive"), false, "AR-001"});
    c.push_back({"bad_crc",
                 [](const case_dirs& d) {
                     zip_entry broken = raw("resources/data.bin", std::string(4096, 'x'));
                     broken.corrupt_crc = true;
                     raw_archive_with(d.fmu(), {broken});
                 },
                 archive_error("CRC"), false, "AR-006"});
    c.push_back({"zip_bomb_lying_header",
                 [](const case_dirs& d) {
                     // 64 MiB of zeros that claim to be 1 KiB.
                     libzip_entry bomb = entry("resources/bomb.bin", "");
                     bomb.generated_zeros = std::uint64_t{64} << 20;
                     bomb.lie_size = 1024;
                     good_archive_with(d.fmu(), good_xml, {bomb});
                 },
                 archive_error("more data than the declared size"), false, "AR-006"});
    c.push_back({"zip_bomb_declared_over_cap",
                 [](const case_dirs& d) {
                     libzip_entry bomb = entry("resources/bomb.bin", std::string(1000, 'z'));
                     bomb.lie_size = 0x80000000u; // 2 GiB declared
                     good_archive_with(d.fmu(), good_xml, {bomb});
                 },
                 archive_error("exceeds the limit of 1073741824"), false, "AR-006"});
    c.push_back({"zip_bomb_total_over_cap",
                 [](const case_dirs& d) {
                     std::vector<libzip_entry> bombs;
                     for (int k = 0; k < 5; ++k) { // 5 x 896 MiB declared: over the 4 GiB total
                         libzip_entry b =
                             entry("resources/bomb" + std::to_string(k) + ".bin", std::string(100, 'z'));
                         b.lie_size = 0x38000000u;
                         bombs.push_back(b);
                     }
                     good_archive_with(d.fmu(), good_xml, bombs);
                 },
                 archive_error("total declared size exceeds the limit"), false, "AR-006"});
    c.push_back({"zip_bomb_real_1GiB_of_zeros",
                 [](const case_dirs& d) {
                     // Honest headers, really 1 GiB + 1 byte of zeros (about 1 MB compressed).
                     libzip_entry bomb = entry("resources/bomb.bin", "");
                     bomb.generated_zeros = max_entry_size + 1;
                     good_archive_with(d.fmu(), good_xml, {bomb});
                 },
                 archive_error("declared size 1073741825 bytes exceeds the limit"), false, "AR-006"});
    c.push_back(
        {"dotdot_entry",
         [](const case_dirs& d) {
             // From TMPDIR/flm-cosim-XXXXXX/ this lands in the case folder, and one level
             // less in TMPDIR itself: both are checked to stay untouched.
             raw_archive_with(d.fmu(), {raw("../../escaped.txt", "pwned"), raw("../escaped.txt", "pwned")});
         },
         archive_error("path traversal"), false, "AR-002"});
    c.push_back({"absolute_entry",
                 [](const case_dirs& d) {
                     raw_archive_with(d.fmu(), {raw((d.root / "absolute_escaped.txt").string(), "pwned")});
                 },
                 archive_error("absolute path"), false, "AR-002"});
    c.push_back({"symlink_entry",
                 [](const case_dirs& d) {
                     zip_entry link = raw("resources/link", (d.root / "escaped.txt").string());
                     link.unix_mode = 0120777;
                     raw_archive_with(d.fmu(), {link, raw("resources/link/through.txt", "pwned")});
                 },
                 archive_error("symbolic link"), false, "AR-003"});
    c.push_back({"duplicate_entry",
                 [](const case_dirs& d) {
                     raw_archive_with(
                         d.fmu(), {raw("modelDescription.xml", replaced(good_xml, "GuidChecker", "Other"))});
                 },
                 archive_error("duplicate entry"), false, "AR-004"});
    c.push_back({"encrypted_flag",
                 [](const case_dirs& d) {
                     zip_entry secret = raw("resources/secret.bin", "ciphertext");
                     secret.flags = 1;
                     raw_archive_with(d.fmu(), {secret});
                 },
                 archive_error("encrypted entry"), false, "AR-003"});
    c.push_back({"encrypted_aes",
                 [](const case_dirs& d) {
                     libzip_entry so = entry(so_entry, good_so);
                     so.aes = true;
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml), so});
                 },
                 archive_error("encrypted entry"), false, "AR-003"});
    c.push_back({"missing_model_description",
                 [](const case_dirs& d) { write_libzip(d.fmu(), {entry(so_entry, good_so)}); },
                 archive_error("missing modelDescription.xml"), false, "AR-005"});
    // ---- the binary ----
    c.push_back({"missing_binary",
                 [](const case_dirs& d) {
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml),
                                            entry("resources/readme.txt", "x")});
                 },
                 fmu_error("binaries/linux64/guid_checker.so: no such shared library"), true, "BI-001"});
    c.push_back({"binary_for_win64_only",
                 [](const case_dirs& d) {
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml),
                                            entry("binaries/win64/guid_checker.dll",
                                                  "MZ\x90" + std::string(500, '\0'))});
                 },
                 fmu_error("binaries/linux64/guid_checker.so: no such shared library"), true, "PL-002"});
    c.push_back({"garbage_so",
                 [](const case_dirs& d) {
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml),
                                            entry(so_entry, "not an ELF file\n")});
                 },
                 fmu_error("cannot load"), true, "BI-002"});
    c.push_back({"elf_for_aarch64",
                 [](const case_dirs& d) {
                     std::string elf = good_so;
                     elf[18] = static_cast<char>(183); // e_machine = EM_AARCH64
                     elf[19] = 0;
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml), entry(so_entry, elf)});
                 },
                 fmu_error("cannot load: built for another machine (ELF e_machine 183)"), true, "BI-002"});
    c.push_back({"elf_32bit",
                 [](const case_dirs& d) {
                     std::string elf = good_so;
                     elf[4] = 1; // EI_CLASS = ELFCLASS32
                     write_libzip(d.fmu(), {entry("modelDescription.xml", good_xml), entry(so_entry, elf)});
                 },
                 fmu_error("cannot load: a 32-bit ELF file"), true, "BI-002"});
    c.push_back({"guid_mismatch",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(), replaced(good_xml, "{5d0c7a3e-9a61-4c1b-8f36-0e4c9b2a7d15}",
                                                         "{00000000-0000-0000-0000-000000000000}"));
                 },
                 fmu_error("GUID mismatch"), true, "RT-001"});
    // ---- modelDescription.xml ----
    c.push_back(
        {"xml_not_well_formed",
         [](const case_dirs& d) { good_archive_with(d.fmu(), good_xml.substr(0, good_xml.size() / 2)); },
         xml_error("modelDescription.xml:"), false, "MD-001"});
    c.push_back({"doctype_plain",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(), xml_with_doctype("<!DOCTYPE fmiModelDescription>"));
                 },
                 xml_error("DOCTYPE declarations are not allowed"), false, "MD-001"});
    c.push_back(
        {"doctype_external_entity",
         [](const case_dirs& d) {
             const fs::path secret = d.root / "secret.txt";
             write_bytes(secret, "top secret");
             good_archive_with(
                 d.fmu(),
                 replaced(xml_with_doctype("<!DOCTYPE fmiModelDescription [<!ENTITY xxe SYSTEM \"file://" +
                                           secret.string() + "\">]>"),
                          "description=\"y = k*u", "description=\"&xxe; y = k*u"));
         },
         xml_error("DOCTYPE declarations are not allowed"), false, "MD-001"});
    c.push_back({"doctype_billion_laughs",
                 [](const case_dirs& d) {
                     std::string dtd = "<!DOCTYPE fmiModelDescription [<!ENTITY lol0 \"lol\">";
                     for (int k = 1; k <= 9; ++k)
                         dtd += "<!ENTITY lol" + std::to_string(k) + " \"" + [&] {
                             std::string s;
                             for (int r = 0; r < 10; ++r)
                                 s += "&lol" + std::to_string(k - 1) + ";";
                             return s;
                         }() + "\">";
                     dtd += "]>";
                     good_archive_with(d.fmu(), replaced(xml_with_doctype(dtd), "description=\"y = k*u",
                                                         "description=\"&lol9;"));
                 },
                 xml_error("DOCTYPE declarations are not allowed"), false, "MD-001"});
    c.push_back({"duplicate_variable_names",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(), replaced(good_xml, "name=\"y\"", "name=\"u\""));
                 },
                 xml_error("duplicate variable name 'u'"), false, "MD-009"});
    c.push_back({"fmi_version_1_0",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(),
                                       replaced(good_xml, "fmiVersion=\"2.0\"", "fmiVersion=\"1.0\""));
                 },
                 xml_error("fmiVersion is '1.0'"), false, "MD-002"});
    c.push_back({"fmi_version_3_0",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(),
                                       replaced(good_xml, "fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""));
                 },
                 // read as FMI 3.0, whose root needs an instantiationToken (check: the FMI 3.0 rule)
                 xml_error("lacks the required attribute 'instantiationToken'"), false, "MD-303"});
    c.push_back({"model_exchange_only",
                 [](const case_dirs& d) {
                     good_archive_with(d.fmu(), replaced(good_xml, "<CoSimulation", "<ModelExchange"));
                 },
                 xml_error("no <CoSimulation> element"), false, "MD-006"});
    return c;
}

// ---- running flm-cosim ------------------------------------------------------------------------

struct outcome {
    int code = -1;
    std::string out, err;
};

outcome run_cli(const case_dirs& d, const std::vector<std::string>& args) {
    const fs::path out = d.log / "stdout.txt", err = d.log / "stderr.txt";
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (::chdir(d.cwd.c_str()) != 0)
            ::_exit(127);
        ::setenv("TMPDIR", d.tmp.c_str(), 1);
        const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (o < 0 || e < 0)
            ::_exit(127);
        ::dup2(o, 1);
        ::dup2(e, 2);
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(FLM_COSIM));
        for (const auto& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(FLM_COSIM, argv.data());
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    outcome r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    r.out = read_bytes(out);
    r.err = read_bytes(err);
    return r;
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.insert(e.path().filename().string());
    return names;
}

const char* system_ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="hostile"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:flm="https://flm-fmu.example/ssp">
  <ssd:System name="hostile">
    <ssd:Elements>
      <ssd:Component name="m" source="hostile.fmu" type="application/x-fmu-sharedlibrary"/>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.5">
    <ssd:Annotations>
      <ssc:Annotation type="org.flm-fmu"><flm:Experiment stepSize="0.1"/></ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
)";

class case_folder : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/flm-hostile-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        d_.root = tmpl;
        d_.fmu_dir = d_.root / "fmu";
        d_.cwd = d_.root / "cwd";
        d_.tmp = d_.root / "tmp";
        d_.log = d_.root / "log";
        for (const auto& p : {d_.fmu_dir, d_.cwd, d_.tmp, d_.log})
            fs::create_directories(p);
        write_bytes(d_.ssd(), system_ssd);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(d_.root, ec);
    }

    /// Nothing but what the test itself made may exist after a refused run.
    void expect_nothing_written(const std::string& command, const std::set<std::string>& root_before) {
        EXPECT_TRUE(listing(d_.tmp).empty())
            << command << ": TMPDIR not cleaned: " << *listing(d_.tmp).begin();
        EXPECT_TRUE(listing(d_.cwd).empty()) << command << ": wrote into the working folder: "
                                             << (listing(d_.cwd).empty() ? "" : *listing(d_.cwd).begin());
        EXPECT_EQ(listing(d_.fmu_dir), (std::set<std::string>{"hostile.fmu", "system.ssd"}))
            << command << ": wrote beside the FMU";
        EXPECT_EQ(listing(d_.root), root_before) << command << ": wrote into the case folder";
    }

    case_dirs d_;
};

class hostile_files : public case_folder, public ::testing::WithParamInterface<hostile_case> {};

TEST_P(hostile_files, is_refused_cleanly_by_every_command) {
    const hostile_case& hc = GetParam();
    hc.build(d_);
    const auto root_before = listing(d_.root);
    const std::string fmu = d_.fmu().string();

    for (const auto& [command, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"simulate", {"simulate", fmu, "--stop-time", "0.5"}}, {"run", {"run", d_.ssd().string()}}}) {
        SCOPED_TRACE(command);
        const outcome r = run_cli(d_, args);
        RecordProperty(command + "_exit", r.code); // the report: --gtest_output=xml lists them
        RecordProperty(command + "_stderr", r.err);
        EXPECT_EQ(r.code, hc.load.code) << r.err;
        EXPECT_NE(r.err.find(hc.load.phrase), std::string::npos) << "stderr: " << r.err;
        EXPECT_NE(r.err.find(fmu), std::string::npos) << "stderr does not name the file: " << r.err;
        EXPECT_EQ(r.err.find("INCOMPLETE"), std::string::npos) << r.err;
        expect_nothing_written(command, root_before);
    }
    {
        const outcome r = run_cli(d_, {"info", fmu});
        if (hc.info_reads) {
            EXPECT_EQ(r.code, 0) << "info runs no FMU code, so a problem of the binary passes it: " << r.err;
        } else {
            EXPECT_EQ(r.code, hc.load.code) << r.err;
            EXPECT_NE(r.err.find(hc.load.phrase), std::string::npos) << "info stderr: " << r.err;
            EXPECT_NE(r.err.find(fmu), std::string::npos) << "info stderr does not name the file: " << r.err;
        }
        expect_nothing_written("info", root_before);
    }
    {
        const outcome r = run_cli(d_, {"check", fmu});
        EXPECT_EQ(r.code, exit_violations) << r.out << r.err;
        EXPECT_NE(r.out.find("ERROR " + hc.check_rule), std::string::npos) << "check stdout: " << r.out;
        // check names the file by its name in its findings and summary ("hostile.fmu: 1 error").
        EXPECT_NE(r.out.find(d_.fmu().filename().string() + ":"), std::string::npos)
            << "check does not name the file: " << r.out;
        expect_nothing_written("check", root_before);
    }
}

std::string case_name(const ::testing::TestParamInfo<hostile_case>& info) {
    return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(cases, hostile_files, ::testing::ValuesIn(cases()), case_name);

// The control: the same machinery on the good archive succeeds, so every refusal above is the
// file's doing and the checks of "nothing written" can see a file that is written.
using hostile_files_control = case_folder;

TEST_F(hostile_files_control, the_good_archive_runs_everywhere) {
    good_archive_with(d_.fmu(), good_xml);
    const std::string fmu = d_.fmu().string();
    auto r = run_cli(d_, {"simulate", fmu, "--stop-time", "0.5"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(listing(d_.cwd), (std::set<std::string>{"hostile_out.csv"}));
    r = run_cli(d_, {"run", d_.ssd().string()});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(listing(d_.cwd), (std::set<std::string>{"hostile_out.csv", "system_out.csv"}));
    EXPECT_EQ(run_cli(d_, {"info", fmu}).code, 0);
    r = run_cli(d_, {"check", fmu});
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(listing(d_.tmp).empty());
}

} // namespace
} // namespace flm::hardening
