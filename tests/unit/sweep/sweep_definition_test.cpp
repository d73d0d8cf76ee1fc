// Grid and sample definitions, the specified generator, shards (flm/sweep/sweep_definition.hpp).

#include <algorithm>
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/sweep/sampling.hpp"
#include "flm/sweep/sweep_definition.hpp"

using namespace flm::sweep;
using flm::master::errc;
using flm::master::error;

namespace {

errc code_of(const std::string& text, sweep_mode mode) {
    try {
        (void)parse_vary(text, mode);
    } catch (const error& e) {
        return e.code();
    }
    ADD_FAILURE() << "no error for '" << text << "'";
    return errc::io_error;
}

sweep_definition grid(std::initializer_list<const char*> specs) {
    sweep_definition d;
    for (const char* s : specs)
        d.varies.push_back(parse_vary(s, sweep_mode::grid));
    return d;
}

// The generator written out the other way round from sampling.hpp (a stateful SplitMix64 stepping its
// state), so that the closed form k -> mix(seed + k*gamma) is checked against an independent reading.
struct reference_splitmix {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
};

} // namespace

TEST(sweep_grid, inclusive_ends_and_even_spacing) {
    const auto v = parse_vary("plant.L=0.3:1.2:91", sweep_mode::grid);
    ASSERT_EQ(v.targets.size(), 1u);
    EXPECT_EQ(v.targets[0].instance, "plant");
    EXPECT_EQ(v.targets[0].variable, "L");
    EXPECT_EQ(v.count, 91u);
    EXPECT_EQ(grid_value(v, 0), 0.3);
    EXPECT_EQ(grid_value(v, 90), 1.2);
    EXPECT_EQ(grid_value(v, 20), 0.5); // the paper's 50 cm lands on the double 0.5 exactly
    EXPECT_EQ(grid_value(v, 45), 0.75);
    for (std::size_t i = 0; i < 91; ++i)
        EXPECT_NEAR(grid_value(v, i), 0.3 + 0.01 * static_cast<double>(i), 1e-15) << i;
    const auto d = parse_vary("x.y=1:-1:3", sweep_mode::grid); // descending is allowed
    EXPECT_EQ(grid_value(d, 1), 0.0);
    EXPECT_EQ(grid_value(d, 2), -1.0);
}

TEST(sweep_grid, count_one_is_a_single_point) {
    const auto v = parse_vary("plant.L=0.5:0.5:1", sweep_mode::grid);
    EXPECT_EQ(v.count, 1u);
    EXPECT_EQ(grid_value(v, 0), 0.5);
    auto d = grid({"plant.L=0.5:0.5:1"});
    EXPECT_EQ(d.run_count(), 1u);
    EXPECT_EQ(code_of("plant.L=0.5:0.6:1", sweep_mode::grid), errc::usage);
}

TEST(sweep_grid, bad_specs_are_usage_errors) {
    for (const char* bad :
         {"plant.L", "plant.L=", "=0:1:3", "L=0:1:3", "plant.=0:1:3", ".L=0:1:3", "plant.L=0:1",
          "plant.L=0:1:3:4", "plant.L=a:1:3", "plant.L=0:nan:3", "plant.L=0:inf:3", "plant.L=0:1:0",
          "plant.L=0:1:-2", "plant.L=0:1:2.5", "plant.L=0:1:x", "plant.L,=0:1:3", "plant.L=0:1:1e9"})
        EXPECT_EQ(code_of(bad, sweep_mode::grid), errc::usage) << bad;
    for (const char* bad : {"plant.L=0:1:3", "plant.L=1:0", "plant.L=1:1", "plant.L=0", "plant.L=0:x"})
        EXPECT_EQ(code_of(bad, sweep_mode::samples), errc::usage) << bad;
    sweep_definition none;
    EXPECT_THROW((void)none.run_count(), error);
    auto huge = grid({"a.x=0:1:100000", "a.y=0:1:100000"});
    EXPECT_THROW((void)huge.run_count(), error);
}

TEST(sweep_grid, cartesian_product_first_vary_slowest) {
    const auto d = grid({"a.x=0:1:2", "b.y=10:30:3"});
    ASSERT_EQ(d.run_count(), 6u);
    const std::vector<std::vector<double>> expected = {{0, 10}, {0, 20}, {0, 30}, {1, 10}, {1, 20}, {1, 30}};
    for (std::size_t i = 0; i < 6; ++i)
        EXPECT_EQ(d.axis_values(i), expected[i]) << i;
    EXPECT_EQ(d.columns(), (std::vector<std::string>{"a.x", "b.y"}));
}

TEST(sweep_grid, linked_variables_share_one_axis) {
    const auto d = grid({"plant.L,controller.L_design=0.5:1:3", "plant.K_s=1:2:2"});
    EXPECT_EQ(d.run_count(), 6u);
    EXPECT_EQ(d.columns(), (std::vector<std::string>{"plant.L", "controller.L_design", "plant.K_s"}));
    EXPECT_EQ(d.column_values(3), (std::vector<double>{0.75, 0.75, 2.0}));
    const auto v = parse_vary("c.A_k[1,2],c.B_k[3]=0:1:2", sweep_mode::grid); // commas inside [] stay
    ASSERT_EQ(v.targets.size(), 2u);
    EXPECT_EQ(v.targets[0].variable, "A_k[1,2]");
    EXPECT_EQ(v.targets[1].variable, "B_k[3]");
}

TEST(sweep_samples, generator_matches_splitmix64_reference) {
    // Published first output of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
    EXPECT_EQ(splitmix64_output(0, 1), 0xE220A8397B1DCDAFULL);
    for (const std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xFFFFFFFFFFFFFFFFULL}) {
        reference_splitmix ref{seed};
        for (std::uint64_t k = 1; k <= 50; ++k)
            EXPECT_EQ(splitmix64_output(seed, k), ref.next()) << seed << " " << k;
    }
    EXPECT_EQ(unit_interval(0), 0.0);
    EXPECT_EQ(unit_interval(~0ULL), 1.0 - 0x1p-53);
    // Pinned: run 0, range 0 of 1, seed 0 -> u = (0xE220A8397B1DCDAF >> 11) * 2^-53.
    EXPECT_EQ(sample_unit(0, 0, 0, 1), static_cast<double>(0xE220A8397B1DCDAFULL >> 11) / 9007199254740992.0);
}

TEST(sweep_samples, draws_are_a_function_of_seed_run_and_range) {
    sweep_definition d;
    d.mode = sweep_mode::samples;
    d.samples = 100;
    d.seed = 7;
    d.varies = {parse_vary("a.x=0.3:1.2", sweep_mode::samples), parse_vary("b.y=-1:1", sweep_mode::samples)};
    ASSERT_EQ(d.run_count(), 100u);
    reference_splitmix ref{7};
    for (std::size_t i = 0; i < 100; ++i) {
        const auto v = d.axis_values(i);
        // Row by row: run i's ranges are outputs 2i+1 and 2i+2.
        const double ux = static_cast<double>(ref.next() >> 11) * 0x1p-53;
        const double uy = static_cast<double>(ref.next() >> 11) * 0x1p-53;
        EXPECT_EQ(v[0], 0.3 + (1.2 - 0.3) * ux);
        EXPECT_EQ(v[1], -1.0 + 2.0 * uy);
        EXPECT_GE(v[0], 0.3);
        EXPECT_LT(v[0], 1.2);
    }
    // The same index gives the same values whatever was drawn before (no hidden state).
    EXPECT_EQ(d.axis_values(57), d.axis_values(57));
    sweep_definition other = d;
    other.seed = 8;
    EXPECT_NE(other.axis_values(0), d.axis_values(0));
}

TEST(sweep_shards, disjoint_and_covering) {
    for (const std::size_t total : {1u, 7u, 91u, 100u}) {
        for (const std::size_t n : {1u, 2u, 3u, 8u, 150u}) {
            std::multiset<std::size_t> all;
            for (std::size_t i = 1; i <= n; ++i) {
                const shard s{i, n};
                for (std::size_t p = 0; p < shard_run_count(total, s); ++p) {
                    const std::size_t r = shard_run_index(s, p);
                    EXPECT_TRUE(s.holds(r));
                    EXPECT_LT(r, total);
                    if (p > 0) {
                        EXPECT_GT(r, shard_run_index(s, p - 1)); // ascending
                    }
                    all.insert(r);
                }
            }
            ASSERT_EQ(all.size(), total) << total << " " << n;
            for (std::size_t r = 0; r < total; ++r)
                EXPECT_EQ(all.count(r), 1u) << r;
        }
    }
    EXPECT_EQ(shard_run_count(10, {2, 3}), 3u); // 1, 4, 7
    EXPECT_EQ(shard_run_index({2, 3}, 2), 7u);
    EXPECT_EQ(shard_run_count(1, {2, 3}), 0u);
}

TEST(sweep_shards, parse) {
    const auto s = parse_shard("3/4");
    EXPECT_EQ(s.index, 3u);
    EXPECT_EQ(s.count, 4u);
    EXPECT_EQ(s.str(), "3/4");
    for (const char* bad : {"0/4", "5/4", "1", "1/0", "a/b", "1/2/3", "1.5/4", "-1/4", ""})
        EXPECT_THROW((void)parse_shard(bad), error) << bad;
}
