// The transfer sweep applies each connection's transform (SSP transformations, unit conversions) to
// the value on its way, and only that connection's; batching many instances keeps every value
// on its own connection.

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "mock_slave.hpp"
#include "test_support.hpp"

using namespace flm::master;
using namespace flm::master::test;

namespace {

experiment one_step(bool jacobi) {
    experiment e;
    e.start_time = 0.0;
    e.stop_time = 0.1;
    e.step_size = 0.1;
    e.jacobi = jacobi;
    return e;
}

TEST(transfer_transform, each_connection_transforms_only_its_value) {
    for (bool jacobi : {false, true}) {
        auto src_md = mock_description("src", {{"a", causality::output, std::vector<std::size_t>{}},
                                               {"b", causality::output, std::vector<std::size_t>{}}});
        auto dst_md = mock_description(
            "dst", {{"a", causality::input, {}}, {"b", causality::input, {}}, {"c", causality::input, {}}});
        system_structure sys;
        sys.add_instance("src", src_md);
        sys.add_instance("dst", dst_md);
        sys.connect({"src", "a"}, {"dst", "a"}, value_transform::linear({2.0, 1.0}));
        sys.connect({"src", "b"}, {"dst", "b"});
        sys.connect({"src", "a"}, {"dst", "c"}, value_transform::linear({1.0, 273.15}));
        mock_slave src("src", src_md, nullptr);
        mock_slave dst("dst", dst_md, nullptr);
        src.values["a"] = 3.0;
        src.values["b"] = 5.0;
        fixed_step_algorithm algo(sys, {&src, &dst}, one_step(jacobi));
        algo.run();
        EXPECT_EQ(dst.values["a"], 7.0) << "jacobi=" << jacobi;
        EXPECT_EQ(dst.values["b"], 5.0) << "jacobi=" << jacobi;
        EXPECT_EQ(dst.values["c"], 276.15) << "jacobi=" << jacobi;
    }
}

TEST(transfer_transform, a_transform_that_overflows_is_a_non_finite_value_of_the_input) {
    auto src_md = mock_description("src", {{"a", causality::output, std::vector<std::size_t>{}}});
    auto dst_md = mock_description("dst", {{"a", causality::input, {}}});
    system_structure sys;
    sys.add_instance("src", src_md);
    sys.add_instance("dst", dst_md);
    sys.connect({"src", "a"}, {"dst", "a"}, value_transform::linear({1e308, 0.0}));
    mock_slave src("src", src_md, nullptr);
    mock_slave dst("dst", dst_md, nullptr);
    src.values["a"] = 10.0; // finite; 1e309 after the transform
    fixed_step_algorithm algo(sys, {&src, &dst}, one_step(false));
    try {
        algo.run();
        FAIL() << "an infinite input was set";
    } catch (const nonfinite_error& e) {
        EXPECT_EQ(e.variable(), "dst.a");
    }
    EXPECT_EQ(dst.values["a"], 0.0) << "never set";
}

TEST(transfer_transform, many_instances_in_one_batch_run_keep_their_values) {
    // A hub output feeds 300 instances, each echoing its input to an output that feeds the hub's
    // input i: under Jacobi all 301 reads form one run of gets, all sets one run of sets.
    constexpr std::size_t n = 300;
    std::vector<mock_var> hub_vars = {{"y", causality::output, std::vector<std::size_t>{}}};
    for (std::size_t i = 0; i < n; ++i)
        hub_vars.push_back({numbered("u", i), causality::input, {}});
    auto hub_md = mock_description("hub", hub_vars);
    auto leaf_md = mock_description(
        "leaf", {{"u", causality::input, {}}, {"y", causality::output, std::vector<std::size_t>{}}});
    system_structure sys;
    sys.add_instance("hub", hub_md);
    for (std::size_t i = 0; i < n; ++i) {
        const std::string name = numbered("leaf", i);
        sys.add_instance(name, leaf_md);
        sys.connect({"hub", "y"}, {name, "u"},
                    i % 3 == 0 ? value_transform::linear({1.0, static_cast<double>(i)}) : value_transform{});
        sys.connect({name, "y"}, {"hub", numbered("u", i)});
    }
    mock_slave hub("hub", hub_md, nullptr);
    std::vector<std::unique_ptr<mock_slave>> leaves;
    std::vector<slave*> slaves = {&hub};
    hub.values["y"] = 10.0;
    for (std::size_t i = 0; i < n; ++i) {
        leaves.push_back(std::make_unique<mock_slave>(numbered("leaf", i), leaf_md, nullptr));
        leaves.back()->values["y"] = 1000.0 + static_cast<double>(i);
        slaves.push_back(leaves.back().get());
    }
    for (bool jacobi : {true, false}) {
        fixed_step_algorithm algo(sys, slaves, one_step(jacobi));
        algo.run();
        for (std::size_t i = 0; i < n; ++i) {
            EXPECT_EQ(leaves[i]->values["u"], 10.0 + (i % 3 == 0 ? static_cast<double>(i) : 0.0)) << i;
            EXPECT_EQ(hub.values[numbered("u", i)], 1000.0 + static_cast<double>(i)) << i;
        }
    }
}

} // namespace
