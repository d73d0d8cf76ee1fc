// sample_store: the first block in memory, the rest in an anonymous spill file, read back exactly.
#include <filesystem>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/study/sample_store.hpp"

namespace {

using flm::paper::run_sample;
using flm::study::sample_store;

run_sample sample(std::size_t i) {
    const double x = static_cast<double>(i);
    return {1e-3 * x, 1.0 + x, -x / 3.0, x * x, 1.0 / (1.0 + x)};
}

void expect_same(const run_sample& a, const run_sample& b, std::size_t i) {
    EXPECT_EQ(a.t, b.t) << i;
    EXPECT_EQ(a.r, b.r) << i;
    EXPECT_EQ(a.theta, b.theta) << i;
    EXPECT_EQ(a.alpha, b.alpha) << i;
    EXPECT_EQ(a.V_m, b.V_m) << i;
}

TEST(sample_store, keeps_every_sample_in_memory_then_in_its_spill_file) {
    flm::master::temp_dir folder("flm-store-test-");
    for (const std::size_t n : {0u, 1u, 7u, 8u, 9u, 100u}) {
        sample_store store(8, folder.path());
        for (std::size_t i = 0; i < n; ++i)
            store.add(sample(i));
        ASSERT_EQ(store.size(), n);
        EXPECT_EQ(store.spilled(), n > 8 ? (n - 1) / 8 * 8 : 0u) << n; // whole blocks, the last one in memory
        for (std::size_t i = 0; i < n; ++i)
            expect_same(store.at(i), sample(i), i);
        std::size_t k = 0;
        store.scan([&](const run_sample& s) {
            expect_same(s, sample(k), k);
            ++k;
        });
        EXPECT_EQ(k, n);
        EXPECT_THROW((void)store.at(n), std::out_of_range);
        // The spill file has no name: nothing in the folder, even while the store lives.
        EXPECT_TRUE(std::filesystem::is_empty(folder.path())) << n;
    }
    EXPECT_THROW(sample_store(0), std::invalid_argument);
}

TEST(sample_store, a_spill_folder_that_cannot_hold_it_is_an_output_error) {
    sample_store store(2, "/nonexistent/folder");
    store.add(sample(0));
    store.add(sample(1));
    try {
        store.add(sample(2)); // the first spill
        FAIL() << "no error";
    } catch (const flm::master::error& e) {
        EXPECT_EQ(e.code(), flm::master::errc::io_error);
        EXPECT_NE(std::string(e.what()).find("/nonexistent/folder: cannot create"), std::string::npos)
            << e.what();
    }
}

} // namespace
