// The binaries an FMU carries: the PE and ELF header readers of the master
// (flm/master/platform_binaries.hpp) on generated and real files, and `check`'s platform rules
// around them (a win64-only FMU is a NOTE, not an error).

#include <algorithm>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "binary_fixtures.hpp"
#include "flm/check/check.hpp"
#include "flm/master/platform_binaries.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace bin = flm::check::test;
using flm::master::binary_image;
using flm::master::read_binary_image;

TEST(pe_reader, reads_machine_kind_and_exports) {
    const auto img = read_binary_image(bin::pe_dll(true, 0x8664, {"fmi2DoStep", "fmi2GetReal"}));
    EXPECT_EQ(img.kind, binary_image::format::pe) << img.problem;
    EXPECT_TRUE(img.is_64bit);
    EXPECT_EQ(img.machine, 0x8664);
    EXPECT_TRUE(img.shared_library);
    EXPECT_EQ(img.exports, (std::vector<std::string>{"fmi2DoStep", "fmi2GetReal"}));
    EXPECT_EQ(flm::master::describe(img), "PE32+ AMD64 DLL");

    const auto i386 = read_binary_image(bin::pe_dll(false, 0x14c, {}, false));
    EXPECT_EQ(i386.kind, binary_image::format::pe) << i386.problem;
    EXPECT_FALSE(i386.is_64bit);
    EXPECT_FALSE(i386.shared_library);
    EXPECT_TRUE(i386.exports.empty());
    EXPECT_EQ(flm::master::describe(i386), "PE32 i386 executable");
}

TEST(elf_reader, reads_the_glibc_versions_each_symbol_needs) {
    const auto img = read_binary_image(bin::elf_shared_object({
        {"fmi2DoStep", "", "", true},
        {"calloc", "libc.so.6", "GLIBC_2.2.5"},
        {"arc4random", "libc.so.6", "GLIBC_2.36"},
        {"pthread_once", "libc.so.6", "GLIBC_2.34"},
        {"pow", "libm.so.6", "GLIBC_2.29"},
        {"__cxa_finalize", "", ""},
    }));
    ASSERT_EQ(img.kind, binary_image::format::elf) << img.problem;
    EXPECT_TRUE(img.is_64bit);
    EXPECT_TRUE(img.shared_library);
    EXPECT_EQ(img.machine, 62);
    EXPECT_TRUE(img.has_version_table);
    EXPECT_EQ(flm::master::describe(img), "ELF64 x86-64 shared object");
    EXPECT_EQ(img.exports, std::vector<std::string>{"fmi2DoStep"});
    std::set<std::string> needs;
    for (const auto& n : img.needs)
        for (const auto& s : n.symbols)
            needs.insert(n.library + ":" + s + "@" + n.version);
    EXPECT_EQ(needs,
              (std::set<std::string>{"libc.so.6:calloc@GLIBC_2.2.5", "libc.so.6:arc4random@GLIBC_2.36",
                                     "libc.so.6:pthread_once@GLIBC_2.34", "libm.so.6:pow@GLIBC_2.29"}));
    const auto* newest = flm::master::newest_glibc(img);
    ASSERT_NE(newest, nullptr);
    EXPECT_EQ(newest->version, "GLIBC_2.36");
    const auto above = flm::master::symbols_above_glibc(img, {2, 28});
    EXPECT_EQ(std::set<std::string>(above.begin(), above.end()),
              (std::set<std::string>{"arc4random@GLIBC_2.36", "pthread_once@GLIBC_2.34", "pow@GLIBC_2.29"}));
    EXPECT_TRUE(flm::master::symbols_above_glibc(img, {2, 36}).empty());
}

TEST(elf_reader, reads_a_real_shared_library_of_this_host) {
    const auto img = flm::master::read_binary_file(fs::path(FLM_CHECK_LIB_DIR) / "check_good.so");
    ASSERT_EQ(img.kind, binary_image::format::elf) << img.problem;
    EXPECT_TRUE(img.is_64bit);
    EXPECT_TRUE(img.shared_library);
    EXPECT_NE(std::find(img.exports.begin(), img.exports.end(), "fmi2DoStep"), img.exports.end());
    // calloc comes from libc with a GLIBC_2.x version (2.2.5 on x86-64). In a sanitizer tree the
    // library is linked against the sanitizer's runtime, which provides calloc without a version
    // (so no version need lists it): there only the version table itself is checked.
    EXPECT_TRUE(img.has_version_table);
    bool calloc_versioned = false;
    for (const auto& n : img.needs)
        for (const auto& s : n.symbols)
            calloc_versioned |=
                s == "calloc" && n.library == "libc.so.6" && n.version.rfind("GLIBC_2.", 0) == 0;
    if (FLM_CHECK_SANITIZED == 0) {
        EXPECT_TRUE(calloc_versioned);
    }
}

TEST(glibc_version, parses_versions_and_refuses_other_text) {
    using v = std::optional<std::pair<int, int>>;
    EXPECT_EQ(flm::master::glibc_version("GLIBC_2.34"), v(std::pair(2, 34)));
    EXPECT_EQ(flm::master::glibc_version("2.28"), v(std::pair(2, 28)));
    EXPECT_EQ(flm::master::glibc_version("GLIBC_2.2.5"), v(std::pair(2, 2)));
    EXPECT_EQ(flm::master::glibc_version("GLIBC_PRIVATE"), std::nullopt);
    EXPECT_EQ(flm::master::glibc_version("2"), std::nullopt);
    EXPECT_EQ(flm::master::glibc_version("2.x"), std::nullopt);
    EXPECT_EQ(flm::master::glibc_version(""), std::nullopt);
}

TEST(binary_readers, hostile_bytes_are_problems_not_crashes) {
    const std::string pe = bin::pe_dll(true, 0x8664, bin::fmi2_functions());
    const std::string elf =
        bin::elf_shared_object({{"calloc", "libc.so.6", "GLIBC_2.2.5"}, {"f", "", "", true}});
    for (const std::string* file : {&pe, &elf}) {
        // Every prefix, and every byte flipped to 0xFF: each read stays inside the bytes (ASan
        // in CI would see it otherwise), and a result is either readable or names its problem.
        for (std::size_t n = 0; n <= file->size(); n += 7) {
            const auto img = read_binary_image(std::string_view(*file).substr(0, n));
            EXPECT_TRUE(img.kind != binary_image::format::unknown || !img.problem.empty()) << n;
        }
        for (std::size_t i = 0; i < file->size(); ++i) {
            std::string bent = *file;
            bent[i] = static_cast<char>(0xFF);
            const auto img = read_binary_image(bent);
            EXPECT_TRUE(img.kind != binary_image::format::unknown || !img.problem.empty()) << i;
        }
    }
    EXPECT_EQ(read_binary_image("MZ").kind, binary_image::format::unknown);
    EXPECT_EQ(read_binary_image("not a binary").problem, "neither a PE nor an ELF file");
}

TEST(platform_listing, names_each_folder_and_the_models_binary) {
    flm::master::temp_dir dir("flm-platforms-");
    const fs::path root = dir.path();
    flm::master::test::write_file(root / "binaries/win64/m.dll", "x");
    flm::master::test::write_file(root / "binaries/win64/helper.dll", "x");
    flm::master::test::write_file(root / "binaries/linux64/other.so", "x");
    flm::master::test::write_file(root / "binaries/riscv64/m.so", "x");
    const auto list = flm::master::list_platform_binaries(root, "m");
    ASSERT_EQ(list.size(), 3u);
    EXPECT_EQ(list[0].platform, "linux64");
    EXPECT_TRUE(list[0].known_platform);
    EXPECT_TRUE(list[0].file.empty());
    EXPECT_EQ(list[0].other_files, 1u);
    EXPECT_EQ(list[1].platform, "riscv64");
    EXPECT_FALSE(list[1].known_platform);
    EXPECT_EQ(list[2].platform, "win64");
    EXPECT_EQ(list[2].file, root / "binaries/win64/m.dll");
    EXPECT_EQ(list[2].other_files, 1u);
    EXPECT_EQ(flm::master::binary_file_name("darwin64", "m"), "m.dylib");
    EXPECT_EQ(flm::master::binary_file_name("linux65", "m"), std::nullopt);
}

TEST(platform_listing, fmi3_folders_are_platform_tuples) {
    using flm::master::fmi3_binary_file_name;
    using flm::master::is_fmi3_platform_tuple;
    EXPECT_EQ(fmi3_binary_file_name("x86_64-linux", "m"), "m.so");
    EXPECT_EQ(fmi3_binary_file_name("x86_64-windows", "m"), "m.dll");
    EXPECT_EQ(fmi3_binary_file_name("aarch64-darwin", "m"), "m.dylib");
    EXPECT_EQ(fmi3_binary_file_name("riscv64-linux", "m"), "m.so");
    // An ABI part (static libraries, FMI 3.0's x86_64-windows-msvc140mt) is a tuple without a shared library.
    EXPECT_TRUE(is_fmi3_platform_tuple("x86_64-windows-msvc140mt"));
    EXPECT_EQ(fmi3_binary_file_name("x86_64-windows-msvc140mt", "m"), std::nullopt);
    for (const char* other : {"linux64", "win64", "x86_64", "x86_64-", "x86_64-linux-", "x86_64-freebsd",
                              "amd64-linux", "-linux", ""}) {
        EXPECT_FALSE(is_fmi3_platform_tuple(other)) << other;
        EXPECT_EQ(fmi3_binary_file_name(other, "m"), std::nullopt) << other;
    }
    flm::master::temp_dir dir("flm-platforms3-");
    const fs::path root = dir.path();
    flm::master::test::write_file(root / "binaries/x86_64-linux/m.so", "x");
    flm::master::test::write_file(root / "binaries/linux64/m.so", "x");
    const auto list = flm::master::list_platform_binaries(root, "m", true);
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0].platform, "linux64");
    EXPECT_FALSE(list[0].known_platform); // an FMI 2.0 name in an FMI 3.0 FMU
    EXPECT_TRUE(list[1].known_platform);
    EXPECT_EQ(list[1].file, root / "binaries/x86_64-linux/m.so");
}

// --- check on FMUs without a linux64 binary ---

const std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>
)";

std::string text_of(const flm::check::report& r) {
    std::ostringstream out;
    flm::check::write_text(out, r);
    return out.str();
}

class check_platforms : public ::testing::Test {
protected:
    flm::master::temp_dir dir_{"flm-check-platforms-"};
    fs::path fmu(std::vector<flm::master::test::zip_entry> entries) {
        entries.insert(entries.begin(), {"modelDescription.xml", xml});
        const fs::path f = dir_.path() / (std::to_string(++count_) + ".fmu");
        flm::master::test::write_zip(f, entries);
        return f;
    }
    int count_ = 0;
};

TEST_F(check_platforms, a_win64_only_fmu_is_a_note_not_an_error) {
    const auto r = flm::check::run_check(
        fmu({{"binaries/win64/m.dll", bin::pe_dll(true, 0x8664, bin::fmi2_functions())}}));
    EXPECT_TRUE(r.findings.empty()) << text_of(r);
    EXPECT_FALSE(r.run.has_value());
    EXPECT_NE(text_of(r).find("NOTE run stage skipped: no linux64 binary (the FMU carries win64)\n"),
              std::string::npos)
        << text_of(r);
}

TEST_F(check_platforms, no_binary_for_any_platform_is_bi001) {
    const auto r = flm::check::run_check(fmu({{"sources/m.c", "int x;"}}));
    ASSERT_EQ(r.findings.size(), 1u) << text_of(r);
    EXPECT_EQ(r.findings[0].rule_id, "BI-001");
}

TEST_F(check_platforms, glibc_floor_names_the_symbols_above_it) {
    // The ELF is read, not loaded: in linux32 (where it is also the wrong machine) it cannot be run.
    const std::string elf = bin::elf_shared_object({{"arc4random", "libc.so.6", "GLIBC_2.36"},
                                                    {"pow", "libm.so.6", "GLIBC_2.29"},
                                                    {"calloc", "libc.so.6", "GLIBC_2.2.5"}},
                                                   3);
    const fs::path f = fmu({{"binaries/linux32/m.so", elf}});
    flm::check::options o;
    auto r = flm::check::run_check(f, o);
    std::set<std::string> ids;
    for (const auto& x : r.findings)
        ids.insert(x.rule_id);
    // ELF64 in linux32: the wrong class (PL-002); without --glibc-floor the version is only noted.
    EXPECT_EQ(ids, std::set<std::string>{"PL-002"}) << text_of(r);
    EXPECT_NE(
        text_of(r).find("NOTE binaries/linux32/m.so needs GLIBC_2.36 (its newest glibc symbol version)"),
        std::string::npos)
        << text_of(r);
    o.glibc_floor = std::pair(2, 28);
    r = flm::check::run_check(f, o);
    EXPECT_NE(
        text_of(r).find("ERROR PL-004 binaries/linux32/m.so: needs GLIBC_2.36, newer than the floor 2.28: "
                        "arc4random@GLIBC_2.36, pow@GLIBC_2.29\n"),
        std::string::npos)
        << text_of(r);
    o.glibc_floor = std::pair(2, 36);
    r = flm::check::run_check(f, o);
    EXPECT_EQ(text_of(r).find("PL-004"), std::string::npos) << text_of(r);
}

TEST_F(check_platforms, a_linux32_elf32_i386_is_accepted_and_garbage_is_not) {
    auto r = flm::check::run_check(fmu({{"binaries/linux32/m.so", bin::elf32_header(3)}}));
    EXPECT_TRUE(r.findings.empty()) << text_of(r);
    r = flm::check::run_check(fmu({{"binaries/win64/m.dll", "MZ\x90" + std::string(500, '\0')}}));
    ASSERT_EQ(r.findings.size(), 1u) << text_of(r);
    EXPECT_EQ(r.findings[0].rule_id, "PL-002");
    EXPECT_NE(r.findings[0].message.find(
                  "is unreadable (an MZ file without a PE header); win64 needs a PE32+ AMD64 DLL"),
              std::string::npos)
        << text_of(r);
}

} // namespace
