// Replays every saved fuzz finding (tests/fuzz/regressions/<target>/*) and every committed seed
// (tests/fuzz/corpus/<target>/*) through the same entry the fuzz target runs, in the normal GCC
// trees (release and ASan/UBSan). Each input must end in a clean rejection or a success: an
// exception of any other type fails the test, a memory error or abort fails it under the sanitizers.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path fuzz_dir = FLM_FUZZ_DIR;

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> out;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file())
                out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

class replay : public ::testing::TestWithParam<const char*> {};

TEST_P(replay, every_saved_input_is_handled_cleanly) {
    const std::string target = GetParam();
    const auto entry = flm::fuzz::entry_named(target);
    ASSERT_NE(entry, nullptr) << target;
    auto inputs = files_in(fuzz_dir / "regressions" / target);
    const auto seeds = files_in(fuzz_dir / "corpus" / target);
    inputs.insert(inputs.end(), seeds.begin(), seeds.end());
    ASSERT_FALSE(seeds.empty()) << "no committed seeds in tests/fuzz/corpus/" << target;
    for (const auto& p : inputs) {
        SCOPED_TRACE(p.string());
        const auto data = read_bytes(p);
        try {
            entry(flm::fuzz::bytes(data.data(), data.size()));
        } catch (const std::exception& e) {
            ADD_FAILURE() << "escaped: " << e.what();
        } catch (...) {
            ADD_FAILURE() << "escaped: an exception of unknown type";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(fuzz, replay,
                         ::testing::Values("model_description", "archive", "ssp", "input_csv", "fmu_state"),
                         [](const auto& param_info) { return std::string(param_info.param); });

// The seam the fuzz target uses is the file reader's parser: same result from memory and file.
TEST(fuzz_seam, parsing_from_memory_gives_what_parsing_the_file_gives) {
    const fs::path file = fuzz_dir / "corpus" / "model_description" / "flm_step.xml";
    const auto bytes = read_bytes(file);
    const std::string text(bytes.begin(), bytes.end());
    const auto from_file = flm::master::parse_model_description(file, "flm_step.xml");
    const auto from_text = flm::master::parse_model_description_text(text, "flm_step.xml");
    EXPECT_EQ(from_text.guid, from_file.guid);
    EXPECT_EQ(from_text.co_simulation.model_identifier, "flm_step");
    ASSERT_EQ(from_text.variables.size(), from_file.variables.size());
    for (std::size_t i = 0; i < from_text.variables.size(); ++i)
        EXPECT_EQ(from_text.variables[i].name, from_file.variables[i].name);
    // And the same message, naming the display name and line, for the same error.
    const std::string broken = text.substr(0, text.size() / 2);
    try {
        (void)flm::master::parse_model_description_text(broken, "x.xml");
        FAIL() << "half a file was accepted";
    } catch (const flm::master::error& e) {
        EXPECT_EQ(e.code(), flm::master::errc::bad_model_description);
        EXPECT_EQ(std::string(e.what()).rfind("x.xml:", 0), 0u) << e.what();
    }
}

} // namespace
