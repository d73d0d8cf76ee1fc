// isolated_slave, the parent side of --isolate: against the real child (`flm-cosim slave`) it behaves
// like the in-process fmu_slave; against fake children (/bin/sh scripts on fd 3) that cannot start,
// exit, babble or hang it throws a clean fmu_error, kills and reaps them, and leaves no process.

#include <chrono>
#include <csignal>

#include <gtest/gtest.h>

#include "../master/test_support.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/isolated_slave.hpp"
#include "process_support.hpp"

using namespace flm::master;
using namespace flm::master::test;
using namespace std::chrono_literals;

namespace {

isolation_options real_child(std::optional<std::chrono::duration<double>> timeout = std::nullopt) {
    isolation_options o;
    o.command = {FLM_COSIM, "slave"};
    o.call_timeout = timeout;
    return o;
}

isolation_options fake_child(const std::string& script, double timeout_s = 0) {
    isolation_options o;
    o.command = {"/bin/sh", "-c", script, "fake-child"};
    if (timeout_s > 0)
        o.call_timeout = std::chrono::duration<double>(timeout_s);
    return o;
}

struct captured {
    std::vector<std::string> logs;
    std::vector<std::string> traces;
    slave_options options(log_level level = log_level::info, bool trace = false) {
        slave_options o;
        o.level = level;
        o.trace_fmi = trace;
        o.log_sink = [this](log_level, const std::string& line) {
            logs.push_back(line);
        };
        o.trace_sink = [this](const std::string& line) {
            traces.push_back(line);
        };
        return o;
    }
};

// The same sequence of calls on any slave of foreign_gain; returns every value read.
std::vector<value> drive_gain(slave& s) {
    const auto& vars = s.description().variables;
    auto idx = [&](const std::string& name) {
        for (std::size_t i = 0; i < vars.size(); ++i)
            if (vars[i].name == name)
                return i;
        throw std::runtime_error("no variable " + name);
    };
    const std::vector<std::size_t> params{idx("k"), idx("mode"), idx("label")};
    const std::vector<value> values{value{-1.5}, value{2}, value{std::string("neg")}};
    s.set(params, values);
    s.setup_experiment(0.0, 1.0, std::nullopt);
    s.enter_initialization_mode();
    s.exit_initialization_mode();
    const std::vector<std::size_t> reads{idx("u"),     idx("y"),     idx("active"),
                                         idx("label"), idx("count"), idx("mode")};
    std::vector<value> all;
    for (int k = 0; k < 5; ++k) {
        const std::size_t u = idx("u");
        const value in{0.1 * k + 1e-17};
        s.set({&u, 1}, {&in, 1});
        std::vector<value> out(reads.size());
        s.get(reads, out);
        all.insert(all.end(), out.begin(), out.end());
        EXPECT_EQ(s.do_step(0.1 * k, 0.1), step_result::done);
    }
    s.terminate();
    return all;
}

// Lines without the resource URI, which names each process's own temporary folder.
std::vector<std::string> without_uris(std::vector<std::string> lines) {
    for (auto& l : lines) {
        const auto at = l.find("file://");
        if (at == std::string::npos)
            continue;
        const auto end = l.find_first_of("\")", at);
        l = l.substr(0, at) + "<uri>" + (end == std::string::npos ? std::string() : l.substr(end));
    }
    return lines;
}

class isolated_slave_test : public ::testing::Test {
protected:
    void TearDown() override {
        EXPECT_TRUE(children_of(::getpid()).empty()) << "a child process was left behind";
    }
};

} // namespace

TEST_F(isolated_slave_test, behaves_like_the_in_process_slave) {
    const auto f = fmu::load(fixture("foreign_gain.fmu"));
    captured in_process, isolated;
    std::vector<value> a, b;
    {
        auto s = make_fmu_slave(f, "g", in_process.options(log_level::info, true));
        a = drive_gain(*s);
    }
    {
        auto md = read_fmu_description(fixture("foreign_gain.fmu"));
        auto s = make_isolated_slave(fixture("foreign_gain.fmu"), md, "g",
                                     isolated.options(log_level::info, true), real_child());
        EXPECT_EQ(children_of(::getpid()).size(), 1u);
        EXPECT_EQ(s->description().guid, f->description().guid);
        b = drive_gain(*s);
    }
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_EQ(a[k], b[k]) << k << ": " << to_string(a[k]) << " vs " << to_string(b[k]);
    ASSERT_FALSE(in_process.logs.empty());
    EXPECT_EQ(without_uris(isolated.logs), without_uris(in_process.logs));
    EXPECT_EQ(without_uris(isolated.traces), without_uris(in_process.traces)); // fmi2FreeInstance included
    EXPECT_NE(isolated.traces.back().find("fmi2FreeInstance"), std::string::npos);
}

TEST_F(isolated_slave_test, rethrows_the_childs_errors_with_their_fields) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    captured c;
    auto s = make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", c.options(), real_child());
    std::size_t mode = 0;
    while (md->variables[mode].name != "mode")
        ++mode;
    const value bad{3};
    try {
        s->set({&mode, 1}, {&bad, 1});
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::model_error);
        EXPECT_EQ(e.instance(), "g");
        EXPECT_EQ(e.function(), "fmi2SetInteger");
        EXPECT_NE(e.detail().find("unknown value reference 3"), std::string::npos) << e.detail();
    }
    const value wrong_type{std::string("scale")};
    try {
        s->set({&mode, 1}, {&wrong_type, 1});
        FAIL() << "no error";
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::usage);
        EXPECT_NE(std::string(e.what()).find("g.mode"), std::string::npos) << e.what();
    }
}

TEST_F(isolated_slave_test, load_errors_keep_their_code) {
    auto md = read_fmu_description(fixture("missing_dostep.fmu"));
    try {
        make_isolated_slave(fixture("missing_dostep.fmu"), md, "m", {}, real_child());
        FAIL() << "no error";
    } catch (const fmu_error&) {
        FAIL() << "expected a plain error";
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::dl_load_error);
        EXPECT_NE(std::string(e.what()).find("fmi2DoStep"), std::string::npos) << e.what();
    }
}

TEST_F(isolated_slave_test, a_segfault_is_reported_with_instance_call_time_and_signal) {
    let_sigsegv_through();
    auto md = read_fmu_description(fixture("fault_fmu.fmu"));
    captured c;
    auto s = make_isolated_slave(fixture("fault_fmu.fmu"), md, "faulty", c.options(log_level::warning),
                                 real_child());
    const std::size_t segv = 3; // segv_at_step
    const value two{2};
    s->set({&segv, 1}, {&two, 1});
    s->setup_experiment(0, 1, std::nullopt);
    s->enter_initialization_mode();
    s->exit_initialization_mode();
    EXPECT_EQ(s->do_step(0.0, 0.25), step_result::done);
    try {
        EXPECT_EQ(s->do_step(0.25, 0.25), step_result::done);
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::model_error);
        EXPECT_EQ(e.instance(), "faulty");
        EXPECT_EQ(e.function(), "fmi2DoStep");
        EXPECT_EQ(e.time(), 0.25);
        EXPECT_NE(e.detail().find("child process died: SIGSEGV"), std::string::npos) << e.detail();
    }
    // The warning the FMU logged just before crashing was not lost.
    ASSERT_FALSE(c.logs.empty());
    EXPECT_NE(c.logs.back().find("segv_at_step reached"), std::string::npos) << c.logs.back();
    EXPECT_TRUE(children_of(::getpid()).empty()); // reaped at once, not only by the destructor
    // The instance is dead from now on.
    std::vector<value> out(1);
    const std::size_t y = 4;
    EXPECT_THROW(s->get({&y, 1}, out), fmu_error);
}

TEST_F(isolated_slave_test, a_hang_times_out_and_the_child_is_killed) {
    auto md = read_fmu_description(fixture("fault_fmu.fmu"));
    auto s = make_isolated_slave(fixture("fault_fmu.fmu"), md, "faulty", {}, real_child(1.0s));
    const std::size_t hang = 2; // hang_at_step
    const value one{1};
    s->set({&hang, 1}, {&one, 1});
    s->setup_experiment(0, 1, std::nullopt);
    s->enter_initialization_mode();
    s->exit_initialization_mode();
    const auto t0 = std::chrono::steady_clock::now();
    try {
        EXPECT_EQ(s->do_step(0.0, 0.5), step_result::done);
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::timeout);
        EXPECT_EQ(e.function(), "fmi2DoStep");
        EXPECT_EQ(e.time(), 0.0);
        EXPECT_NE(e.detail().find("no reply within the --timeout of 1 s; child killed"), std::string::npos)
            << e.detail();
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
    EXPECT_TRUE(children_of(::getpid()).empty());
}

TEST_F(isolated_slave_test, a_child_that_cannot_start) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    isolation_options o;
    o.command = {"/nonexistent/flm-cosim", "slave"};
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {}, o);
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.function(), "fmi2Instantiate");
        EXPECT_NE(e.detail().find("cannot start the isolation child process: /nonexistent/flm-cosim"),
                  std::string::npos)
            << e.detail();
    }
}

TEST_F(isolated_slave_test, a_child_that_exits_at_once) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {}, fake_child("exit 7"));
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::model_error);
        EXPECT_EQ(e.function(), "fmi2Instantiate");
        EXPECT_NE(e.detail().find("child process exited with status 7"), std::string::npos) << e.detail();
    }
}

TEST_F(isolated_slave_test, garbage_from_the_child_is_a_clean_error) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    const auto t0 = std::chrono::steady_clock::now();
    // "garb" read as a frame length is ~1.6 GB: refused before reading on, and the child is killed.
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {},
                            fake_child("printf 'garbage!' >&3; exec sleep 30"));
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::model_error);
        EXPECT_NE(e.detail().find("malformed message from the child process"), std::string::npos)
            << e.detail();
    }
    // A well-framed message of an unknown kind.
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {},
                            fake_child("printf '\\001\\000\\000\\000\\377' >&3; exec sleep 30"));
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_NE(e.detail().find("unknown child message kind 255"), std::string::npos) << e.detail();
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s); // killed, not waited for
}

TEST_F(isolated_slave_test, a_reply_cut_short_is_a_death) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {},
                            fake_child("printf '\\012\\000\\000\\000\\102\\001' >&3; exit 0"));
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_NE(e.detail().find("child process exited with status 0"), std::string::npos) << e.detail();
    }
}

TEST_F(isolated_slave_test, a_silent_child_times_out) {
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    const auto t0 = std::chrono::steady_clock::now();
    try {
        make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {}, fake_child("exec sleep 30", 0.3));
        FAIL() << "no error";
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::timeout);
        EXPECT_EQ(e.function(), "fmi2Instantiate");
        EXPECT_NE(e.detail().find("--timeout of 0.3 s"), std::string::npos) << e.detail();
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
}

TEST_F(isolated_slave_test, a_child_that_ignores_free_is_killed_by_the_destructor) {
    // Answers instantiate correctly (guid and variable count of foreign_gain), then never again.
    auto md = read_fmu_description(fixture("foreign_gain.fmu"));
    ASSERT_EQ(md->variables.size(), 7u);
    ASSERT_EQ(md->guid.size(), 38u);
    // reply: kind 66, ok 1, string guid (u32 38), u64 7.
    const std::string script = "printf '\\064\\000\\000\\000\\102\\001\\046\\000\\000\\000" + md->guid +
                               "\\007\\000\\000\\000\\000\\000\\000\\000' >&3; exec sleep 30";
    isolation_options o = fake_child(script);
    o.free_wait = 0.2s;
    const auto t0 = std::chrono::steady_clock::now();
    {
        auto s = make_isolated_slave(fixture("foreign_gain.fmu"), md, "g", {}, o);
        EXPECT_EQ(children_of(::getpid()).size(), 1u);
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
}
