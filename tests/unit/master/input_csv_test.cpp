// Input files: linear interpolation of Reals (exact on a ramp), jumps at repeated times (a
// staircase), the zero-order hold, held non-Reals, a byte order mark, and the columns of a system.

#include <cmath>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/input_csv.hpp"
#include "mock_slave.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

/// Keeps the last value set to each variable, and counts the set calls.
class recording_slave final : public slave {
public:
    explicit recording_slave(std::shared_ptr<const model_description> md) : md_(std::move(md)) {}
    const std::string& name() const override { return name_; }
    const model_description& description() const override { return *md_; }
    void setup_experiment(double, std::optional<double>, std::optional<double>) override {}
    void enter_initialization_mode() override {}
    void exit_initialization_mode() override {}
    step_result do_step(double, double) override { return step_result::done; }
    void terminate() override {}
    void get(std::span<const std::size_t>, std::span<value>) override {}
    void set(std::span<const std::size_t> indices, std::span<const value> values) override {
        for (std::size_t k = 0; k < indices.size(); ++k)
            last[md_->variables.at(indices[k]).name] = values[k];
        ++calls;
    }
    std::map<std::string, value> last;
    int calls = 0;

private:
    std::string name_ = "rec";
    std::shared_ptr<const model_description> md_;
};

// Inputs u (Real), n (Integer), on (Boolean), s (String); an output y.
std::shared_ptr<model_description> inputs_model() {
    auto md = mock_description("m", {{"u", causality::input, {}},
                                     {"n", causality::input, {}},
                                     {"on", causality::input, {}},
                                     {"s", causality::input, {}},
                                     {"y", causality::output, {}}});
    md->variables[1].type = var_type::integer;
    md->variables[2].type = var_type::boolean;
    md->variables[3].type = var_type::string;
    return md;
}

class inputs : public ::testing::Test {
protected:
    temp_dir dir_{"flm-input-test-"};
    std::shared_ptr<model_description> md_ = inputs_model();
    fs::path write(const std::string& text) {
        const fs::path p = dir_.path() / "in.csv";
        write_file(p, text);
        return p;
    }
};

TEST_F(inputs, reals_follow_a_ramp_exactly_between_rows) {
    // u(t) = t on [0, 1], 2 - t on [1, 2]: linear interpolation reproduces it at every point; the
    // only error is the rounding of (t - t_r) / (t_r+1 - t_r) and the product: a few ulps.
    input_schedule sched(read_input_csv(write("time,u\n0,0\n1,1\n2,0\n")), *md_);
    recording_slave s(md_);
    for (int k = 0; k <= 200; ++k) {
        const double t = k / 100.0;
        sched.apply(s, t);
        const double expected = t <= 1.0 ? t : 2.0 - t;
        EXPECT_NEAR(std::get<double>(s.last.at("u")), expected, 4e-16) << "t=" << t;
    }
    // After the last row the last value stays.
    sched.apply(s, 3.0);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 0.0);
}

TEST_F(inputs, the_zero_order_hold_keeps_the_last_row) {
    input_schedule sched(read_input_csv(write("time,u\n0,0\n1,1\n2,0\n")), *md_, interpolation::hold);
    recording_slave s(md_);
    sched.apply(s, 0.5);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 0.0);
    sched.apply(s, 1.0);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 1.0);
    sched.apply(s, 1.999);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 1.0);
    EXPECT_EQ(s.calls, 2) << "an unchanged value is not set again";
}

TEST_F(inputs, a_repeated_time_is_a_jump_and_a_staircase_reads_the_same_both_ways) {
    // The cross-check files' staircase: at each change two rows with the same time, old then new.
    const auto table = read_input_csv(write("time,u\n0,1\n0.25,1\n0.25,2\n0.5,2\n0.5,-1\n1,-1\n"));
    input_schedule linear(table, *md_);
    input_schedule hold(table, *md_, interpolation::hold);
    recording_slave a(md_);
    recording_slave b(md_);
    for (int k = 0; k <= 100; ++k) {
        const double t = k / 100.0;
        linear.apply(a, t);
        hold.apply(b, t);
        const double expected = t < 0.25 ? 1.0 : (t < 0.5 ? 2.0 : -1.0);
        EXPECT_EQ(std::get<double>(a.last.at("u")), expected) << "t=" << t;
        EXPECT_EQ(std::get<double>(b.last.at("u")), expected) << "t=" << t;
    }
    // Between a jump and the next row, linear interpolation moves along the next segment.
    input_schedule jump(read_input_csv(write("time,u\n0,0\n1,0\n1,10\n2,20\n")), *md_);
    recording_slave c(md_);
    jump.apply(c, 0.999);
    EXPECT_EQ(std::get<double>(c.last.at("u")), 0.0);
    jump.apply(c, 1.0);
    EXPECT_EQ(std::get<double>(c.last.at("u")), 10.0);
    jump.apply(c, 1.5);
    EXPECT_EQ(std::get<double>(c.last.at("u")), 15.0);
}

TEST_F(inputs, integers_booleans_and_strings_are_held) {
    input_schedule sched(read_input_csv(write("time,u,n,on,s\n0,0,1,false,a\n1,10,5,true,\"b, c\"\n")), *md_);
    recording_slave s(md_);
    sched.apply(s, 0.5);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 5.0);
    EXPECT_EQ(std::get<int>(s.last.at("n")), 1);
    EXPECT_EQ(std::get<bool>(s.last.at("on")), false);
    EXPECT_EQ(std::get<std::string>(s.last.at("s")), "a");
    sched.apply(s, 1.0);
    EXPECT_EQ(std::get<int>(s.last.at("n")), 5);
    EXPECT_EQ(std::get<std::string>(s.last.at("s")), "b, c");
}

TEST_F(inputs, before_the_first_row_nothing_is_set) {
    input_schedule sched(read_input_csv(write("time,u\n0.5,1\n1,2\n")), *md_);
    recording_slave s(md_);
    sched.apply(s, 0.25);
    EXPECT_EQ(s.calls, 0);
    sched.apply(s, 0.5);
    EXPECT_EQ(std::get<double>(s.last.at("u")), 1.0);
}

TEST_F(inputs, a_utf8_byte_order_mark_is_skipped) {
    const auto table = read_input_csv(write("\xEF\xBB\xBFtime,u\r\n0,1\r\n"));
    EXPECT_EQ(table.names, std::vector<std::string>{"u"});
    EXPECT_EQ(table.times, std::vector<double>{0.0});
}

TEST_F(inputs, files_that_are_not_regular_files_get_their_own_message) {
    auto message = [](const fs::path& p) -> std::string {
        try {
            (void)read_input_csv(p);
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_input_file);
            return e.what();
        }
        return "accepted";
    };
    const fs::path folder = dir_.path() / "folder.csv";
    fs::create_directory(folder);
    EXPECT_EQ(message(folder), folder.string() + ": is a folder, not an input CSV file");
    const fs::path fifo = dir_.path() / "fifo.csv";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(message(fifo),
              fifo.string() + ": is a FIFO (named pipe), not an input CSV file; give a regular file");
    EXPECT_EQ(message(dir_.path() / "none.csv"), (dir_.path() / "none.csv").string() + ": no such file");
}

TEST_F(inputs, errors_name_file_line_and_column) {
    EXPECT_THROW(read_input_csv(write("time,u\n1,0\n0,1\n")), error); // backwards
    try {
        input_schedule(read_input_csv(write("time,u\n0,1\n\n0.5,x\n")), *md_);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("in.csv:4: column 'u'"), std::string::npos) << e.what();
    }
    try {
        input_schedule(read_input_csv(write("time,y\n0,1\n")), *md_);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("column 'y' is output, not an input"), std::string::npos)
            << e.what();
    }
}

TEST_F(inputs, system_columns_are_instance_variable_and_not_connected) {
    system_structure sys;
    sys.add_instance("a", md_);
    sys.add_instance("sub.b", md_); // a flattened sub-system's instance
    sys.connect({"a", "y"}, {"sub.b", "u"});
    input_schedule sched(read_input_csv(write("time,a.u,sub.b.n\n0,0,1\n1,1,2\n")), sys);
    recording_slave a(md_);
    recording_slave b(md_);
    std::vector<slave*> slaves = {&a, &b};
    sched.apply(slaves, 0.25);
    EXPECT_EQ(std::get<double>(a.last.at("u")), 0.25);
    EXPECT_EQ(std::get<int>(b.last.at("n")), 1);
    EXPECT_EQ(b.last.count("u"), 0u);
    try {
        input_schedule(read_input_csv(write("time,sub.b.u\n0,1\n")), sys);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "column 'sub.b.u' is an input that a connection of the system already sets"),
                  std::string::npos)
            << e.what();
    }
    try {
        input_schedule(read_input_csv(write("time,c.u\n0,1\n")), sys);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("column 'c.u': no instance named 'c'"), std::string::npos)
            << e.what();
    }
}

} // namespace
