// 200,000 variables through `flm-cosim info`, `simulate` and `check` (label e2e): the generated
// description (flm/bench/model_load.hpp) is valid FMI 2.0, so each command must succeed and
// account for every variable. A quadratic load (the alias search did it: 189 s in `simulate`)
// runs past the test's TIMEOUT. Wall times are recorded as test properties, not asserted.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/bench/model_load.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

struct result {
    int code = -1;
    std::string out;
    double seconds = 0.0;
};

result cosim(const std::string& args) {
    const auto start = std::chrono::steady_clock::now();
    FILE* p = ::popen((std::string(FLM_COSIM) + " " + args + " 2>&1").c_str(), "r");
    result r;
    if (p == nullptr)
        return r;
    std::array<char, 65536> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0)
        r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

class large_model : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new flm::master::temp_dir("flm-large-model-");
        fmu_ = dir_->path() / "large.fmu";
        flm::master::test::write_zip(
            fmu_, {{"modelDescription.xml", flm::bench::large_model_description(variables, "any_vr")},
                   {"binaries/linux64/any_vr.so", flm::master::test::read_file(FLM_ANY_VR_SO), 0100755}});
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static constexpr std::size_t variables = 200'000;
    // The generator's groups (model_load.cpp): N/5 states x<i> (outputs), N/10 aliases of them.
    static constexpr std::size_t states = variables / 5;
    static inline flm::master::temp_dir* dir_ = nullptr;
    static inline fs::path fmu_;
};

TEST_F(large_model, info_lists_every_variable) {
    const auto r = cosim("info " + fmu_.string());
    RecordProperty("seconds", std::to_string(r.seconds));
    ASSERT_EQ(r.code, 0) << r.out.substr(0, 2000);
    EXPECT_NE(r.out.find("variables (200000)\n"), std::string::npos);
    EXPECT_NE(r.out.find("alias of x1"), std::string::npos); // x_alias1
    EXPECT_NE(r.out.find("\n  sum "), std::string::npos);
}

TEST_F(large_model, simulate_records_every_output) {
    const fs::path csv = dir_->path() / "out.csv";
    const auto r = cosim("simulate " + fmu_.string() + " --output-file " + csv.string());
    RecordProperty("seconds", std::to_string(r.seconds));
    ASSERT_EQ(r.code, 0) << r.out.substr(0, 2000);
    const std::string text = flm::master::test::read_file(csv);
    const std::string header = text.substr(0, text.find('\n'));
    // time, the states x1..x40000 (outputs) and sum: aliases are recorded once, under x<i>.
    EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')), states + 1);
    EXPECT_EQ(header.substr(0, 8), "time,x1,");
    EXPECT_EQ(header.substr(header.size() - 4), ",sum");
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 12); // header and t = 0, 0.1, ..., 1
}

TEST_F(large_model, check_finds_nothing_and_runs_the_experiment) {
    const auto r = cosim("check " + fmu_.string() + " --format json");
    RecordProperty("seconds", std::to_string(r.seconds));
    EXPECT_EQ(r.code, 0) << r.out.substr(0, 2000);
    EXPECT_NE(r.out.find("\"findings\":[]"), std::string::npos) << r.out.substr(0, 2000);
    EXPECT_NE(r.out.find("\"run\":{\"completed\":true,\"ended\":\"stop time\",\"steps\":10,"),
              std::string::npos)
        << r.out.substr(0, 2000);
}

} // namespace
