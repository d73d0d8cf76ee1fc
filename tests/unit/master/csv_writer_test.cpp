#include <cmath>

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

TEST(csv_writer, unwritable_folder_is_an_io_error) {
    csv_writer csv("/nonexistent-folder-flm/out.csv");
    try {
        csv.started({"x"}, 0.0, 1.0);
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::io_error);
    }
}

} // namespace
