#pragma once
// What the check tests of both FMI versions share: a scratch folder per test for the FMUs they
// zip, the fixture libraries, mutations of a good description, and views of a report.

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "flm/check/check.hpp"
#include "test_support.hpp"

namespace flm::check::test {

/// `text` with the one occurrence of `from` replaced by `to`; throws when `from` is missing or ambiguous.
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    if (pos == std::string::npos)
        throw std::logic_error("fixture mutation: '" + from + "' is not in the good XML");
    if (text.find(from, pos + 1) != std::string::npos)
        throw std::logic_error("fixture mutation: '" + from + "' is ambiguous");
    return text.replace(pos, from.size(), to);
}

/// The bytes of the fixture library `id`.so of this test program (FLM_CHECK_LIB_DIR).
inline std::string library(const std::string& id) {
    const auto so = std::filesystem::path(FLM_CHECK_LIB_DIR) / (id + ".so");
    if (!std::filesystem::exists(so))
        throw std::logic_error("fixture library missing: " + so.string());
    return flm::master::test::read_file(so);
}

/// A scratch folder per test (removed after it), where zip() writes numbered FMUs.
class scratch_test : public ::testing::Test {
public:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() / ("flm-" + std::string(info->test_suite_name()) + "-" +
                                                         info->name() + "-" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    /// The next <n>.fmu in the scratch folder: `xml` as modelDescription.xml, `binary_data` at
    /// `binary` (an executable file) unless `binary` is empty, a resources/readme.txt, and `extra`.
    std::filesystem::path zip(const std::string& xml, const std::string& binary,
                              const std::string& binary_data,
                              std::vector<flm::master::test::zip_entry> extra) {
        std::vector<flm::master::test::zip_entry> entries{{"modelDescription.xml", xml}};
        if (!binary.empty())
            entries.push_back({binary, binary_data, 0100755});
        entries.push_back({"resources/readme.txt", "fixture"});
        for (auto& e : extra)
            entries.push_back(std::move(e));
        const auto file = dir_ / (std::to_string(counter_++) + ".fmu");
        flm::master::test::write_zip(file, entries);
        return file;
    }

    std::filesystem::path dir_;
    int counter_ = 0;
};

inline std::set<std::string> ids(const report& r) {
    std::set<std::string> out;
    for (const auto& f : r.findings)
        out.insert(f.rule_id);
    return out;
}

/// The text report.
inline std::string dump(const report& r) {
    std::ostringstream out;
    write_text(out, r);
    return out.str();
}

/// The archive and XML rules only: no code of the FMU is loaded.
inline options static_only() {
    options o;
    o.load_binary = false;
    return o;
}

/// The report of `file` under `opts` has findings of `rule` and of no other rule, and is clean
/// exactly when the rule is a warning.
inline void expect_only_rule(const std::string& rule, const std::filesystem::path& file,
                             const options& opts) {
    SCOPED_TRACE(rule);
    const auto r = run_check(file, opts);
    EXPECT_EQ(ids(r), std::set<std::string>{rule}) << dump(r);
    const auto* found = find_rule(rule);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(r.clean(), found->level == severity::warning) << dump(r);
}

} // namespace flm::check::test
