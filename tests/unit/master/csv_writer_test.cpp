#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <random>
#include <sys/stat.h>
#include <thread>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

TEST(number_format, shortest_round_trip) {
    EXPECT_EQ(format_real(0.1), "0.1");
    EXPECT_EQ(format_real(17.3205), "17.3205");
    EXPECT_EQ(format_real(1.0), "1");
    EXPECT_EQ(format_real(-0.0), "-0");
    EXPECT_EQ(format_real(1e-300), "1e-300");
    EXPECT_EQ(format_real(NAN), "nan");
    EXPECT_EQ(format_real(-INFINITY), "-inf");
    for (double x : {1.0 / 3.0, 2.0 / 3.0, 1e22, 5e-324, 0.30000000000000004, 123456.789e10})
        EXPECT_EQ(*parse_real(format_real(x)), x) << format_real(x);
}

TEST(csv_writer, writes_time_and_columns_only_after_success) {
    temp_dir dir("flm-csv-test-");
    const fs::path out = dir.path() / "out.csv";
    {
        csv_writer csv(out);
        csv.started({"a.x", "a.n", "a.b", "a.s"}, 0.0, 1.0);
        csv.sample(0.0, {0.1, 3, true, std::string("say \"hi\"")});
        csv.sample(0.5, {1.0 / 3.0, -1, false, std::string("x,y")});
        EXPECT_FALSE(fs::exists(out)); // not before success
        csv.finished();
    }
    EXPECT_EQ(read_file(out), "time,a.x,a.n,a.b,a.s\n0,0.1,3,1,\"say \"\"hi\"\"\"\n"
                              "0.5,0.3333333333333333,-1,0,\"x,y\"\n");
    EXPECT_FALSE(fs::exists(dir.path() / "out.csv.partial.csv"));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path()))
        ++files;
    EXPECT_EQ(files, 1u); // no temporary left behind
}

TEST(csv_writer, failure_after_start_goes_to_partial_file) {
    temp_dir dir("flm-csv-test-");
    const fs::path out = dir.path() / "out.csv";
    {
        csv_writer csv(out);
        csv.started({"x"}, 0.0, 1.0);
        csv.sample(0.0, {1.0});
        csv.sample(0.1, {2.0});
        csv.failed({"plant", "fmi2DoStep", 0.1, "returned fmi2Error: it broke\nbadly"});
    }
    EXPECT_FALSE(fs::exists(out));
    const std::string text = read_file(dir.path() / "out.csv.partial.csv");
    EXPECT_EQ(
        text,
        "time,x\n0,1\n0.1,2\n# INCOMPLETE: plant fmi2DoStep at t=0.1: returned fmi2Error: it broke badly\n");
}

TEST(csv_writer, failure_before_start_creates_nothing) {
    temp_dir dir("flm-csv-test-");
    const fs::path out = dir.path() / "out.csv";
    {
        csv_writer csv(out);
        csv.failed({"plant", "fmi2Instantiate", 0.0, "NULL"});
    }
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(csv_writer, destroyed_without_finish_leaves_nothing) {
    temp_dir dir("flm-csv-test-");
    {
        csv_writer csv(dir.path() / "out.csv");
        csv.started({"x"}, 0.0, 1.0);
        csv.sample(0.0, {1.0});
    }
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

// The folder is checked when the writer is made, before any work (a run loads its FMUs after that).
TEST(csv_writer, missing_folder_is_an_io_error_when_made) {
    try {
        csv_writer csv("/nonexistent-folder-flm/out.csv");
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::io_error);
        EXPECT_NE(std::string(e.what()).find("/nonexistent-folder-flm: no such folder"), std::string::npos)
            << e.what();
    }
}

// The formatter of the previous CSV writer (a std::string per value), kept here as the oracle: the
// buffer formatter must produce the same bytes for every value.
std::string old_format_real(double x) {
    if (std::isnan(x))
        return "nan";
    if (std::isinf(x))
        return x < 0 ? "-inf" : "inf";
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, end);
}

std::string old_csv_field(const value& v) {
    if (const auto* s = std::get_if<std::string>(&v)) {
        std::string out = "\"";
        for (char c : *s) {
            if (c == '"')
                out += '"';
            out += c;
        }
        out += '"';
        return out;
    }
    if (const auto* b = std::get_if<bool>(&v))
        return *b ? "1" : "0";
    if (const auto* i = std::get_if<int>(&v))
        return std::to_string(*i);
    return old_format_real(std::get<double>(v));
}

std::vector<double> awkward_doubles() {
    std::vector<double> xs = {0.0,
                              -0.0,
                              1.0,
                              -1.0,
                              0.1,
                              1.0 / 3.0,
                              1e22,
                              1e23,
                              5e-324,
                              -2.2250738585072014e-308,
                              std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::lowest(),
                              std::numeric_limits<double>::denorm_min(),
                              NAN,
                              -NAN,
                              INFINITY,
                              -INFINITY,
                              0.30000000000000004,
                              123456789012345680.0};
    std::mt19937_64 bits(20240501); // fixed seed: every bit pattern class, subnormals and huge exponents
    for (int i = 0; i < 20000; ++i)
        xs.push_back(std::bit_cast<double>(bits()));
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    for (int i = 0; i < 20000; ++i)
        xs.push_back(u(gen)); // ordinary magnitudes, as signals have
    return xs;
}

TEST(number_format, buffer_formatter_matches_the_old_format_real) {
    char buf[max_real_chars];
    for (double x : awkward_doubles()) {
        const std::string expected = old_format_real(x);
        EXPECT_EQ(std::string(buf, format_real_to(buf, x)), expected);
        EXPECT_EQ(format_real(x), expected);
    }
}

TEST(csv_writer, bytes_match_the_old_formatter_across_buffer_boundaries) {
    temp_dir dir("flm-csv-test-");
    const fs::path out = dir.path() / "out.csv";
    const auto xs = awkward_doubles();
    std::string expected = "time,r,i,b,s\n";
    {
        csv_writer csv(out);
        csv.started({"r", "i", "b", "s"}, 0.0, 1.0);
        std::mt19937 gen(3);
        for (std::size_t k = 0; k < xs.size(); ++k) {
            const int i = k % 3 == 0 ? INT_MIN : k % 3 == 1 ? INT_MAX : static_cast<int>(gen());
            std::string text = k % 1000 == 0 ? std::string(70000, '"') : std::string("a,\"b\"\n");
            text.append(std::to_string(k)); // appended: GCC 12 -Wrestrict on "..." + std::string
            const std::vector<value> row = {xs[k], i, k % 2 == 0, text};
            const double t = static_cast<double>(k) * 1e-3;
            csv.sample(t, row);
            expected += old_format_real(t);
            for (const auto& v : row)
                expected.append(",").append(old_csv_field(v));
            expected += "\n";
        }
        csv.finished();
    }
    const std::string got = read_file(out);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_TRUE(got == expected);
    for (const auto& v : std::vector<value>{0.1, -7, false, std::string("q\"q")})
        EXPECT_EQ(csv_field(v), old_csv_field(v));
}

TEST(csv_writer, stream_target_keeps_rows_and_the_incomplete_line) {
    temp_dir dir("flm-csv-test-");
    ASSERT_EQ(::mkfifo((dir.path() / "fifo").c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = read_file(dir.path() / "fifo"); });
    {
        csv_writer csv(dir.path() / "fifo");
        csv.started({"x"}, 0.0, 1.0);
        csv.sample(0.0, {1.0});
        failure_info why;
        why.time = 0.1;
        why.message = "interrupted by SIGINT at t=0";
        csv.failed(why);
        EXPECT_TRUE(csv.wrote_partial());
        EXPECT_EQ(csv.partial_path(), dir.path() / "fifo");
    }
    reader.join();
    EXPECT_EQ(received, "time,x\n0,1\n# INCOMPLETE: interrupted by SIGINT at t=0\n");
}

} // namespace
