// run_batch: results in key order through a bounded window, the first key first, stop, errors.
#include <chrono>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "flm/study/batch.hpp"

namespace {

using flm::study::batch_options;
using flm::study::run_batch;

// Keys 0, 3, 6, ... below `end` (like a shard's run indices).
std::function<std::optional<std::uint64_t>()> keys(std::uint64_t end, std::uint64_t step = 3) {
    auto next = std::make_shared<std::uint64_t>(0);
    return [=]() -> std::optional<std::uint64_t> {
        if (*next >= end)
            return std::nullopt;
        const auto k = *next;
        *next += step;
        return k;
    };
}

TEST(batch, delivers_in_key_order_with_a_bounded_window) {
    for (const std::size_t jobs : {1u, 2u, 4u}) {
        batch_options o;
        o.jobs = jobs;
        o.window = 5;
        std::mt19937 rng(jobs);
        std::vector<int> pause(400);
        for (auto& p : pause)
            p = static_cast<int>(rng() % 300);
        std::vector<std::uint64_t> delivered;
        std::size_t running = 0;
        std::size_t most = 0;
        std::mutex m;
        std::size_t taken_not_delivered = 0; // counted under the runner's lock, in finished/deliver
        std::size_t most_waiting = 0;
        run_batch<std::uint64_t>(
            o, keys(1200),
            [&](std::uint64_t k) {
                {
                    std::lock_guard lock(m);
                    most = std::max(most, ++running);
                }
                std::this_thread::sleep_for(std::chrono::microseconds(pause[k / 3]));
                std::lock_guard lock(m);
                --running;
                return k * 10;
            },
            [&](std::uint64_t, const std::uint64_t&) {
                most_waiting = std::max(most_waiting, ++taken_not_delivered);
            },
            [&](std::uint64_t k, std::uint64_t&& r) {
                --taken_not_delivered;
                EXPECT_EQ(r, k * 10);
                delivered.push_back(k);
            });
        ASSERT_EQ(delivered.size(), 400u) << jobs;
        for (std::size_t i = 0; i < delivered.size(); ++i)
            EXPECT_EQ(delivered[i], 3 * i) << jobs;
        EXPECT_LE(most, jobs);
        EXPECT_LE(most_waiting, 5u); // finished but not yet handed on: never more than the window
    }
}

TEST(batch, the_first_key_runs_first_and_nothing_is_handed_on_before_it) {
    batch_options o;
    o.jobs = 2;
    o.first = 30; // a key of the sequence, in the middle
    std::vector<std::uint64_t> started;
    std::vector<std::uint64_t> delivered;
    bool first_finished = false;
    std::mutex m;
    run_batch<int>(
        o, keys(90),
        [&](std::uint64_t k) {
            {
                std::lock_guard lock(m);
                started.push_back(k);
            }
            if (k == 30)
                std::this_thread::sleep_for(std::chrono::milliseconds(50)); // the others finish meanwhile
            return 0;
        },
        [&](std::uint64_t k, const int&) {
            if (k == 30)
                first_finished = true;
        },
        [&](std::uint64_t k, int&&) {
            EXPECT_TRUE(first_finished) << k;
            delivered.push_back(k);
        });
    ASSERT_FALSE(started.empty());
    EXPECT_EQ(started.front(), 30u);
    ASSERT_EQ(delivered.size(), 30u);
    for (std::size_t i = 0; i < delivered.size(); ++i)
        EXPECT_EQ(delivered[i], 3 * i); // 30 in its place, once
}

TEST(batch, a_stop_takes_no_new_key_and_hands_on_what_was_taken) {
    batch_options o;
    o.jobs = 2;
    std::atomic<bool> stop{false};
    o.stop = [&] {
        return stop.load();
    };
    std::vector<std::uint64_t> delivered;
    run_batch<int>(
        o, keys(3000),
        [&](std::uint64_t k) {
            if (k == 60)
                stop = true;
            return 0;
        },
        [](std::uint64_t, const int&) {}, [&](std::uint64_t k, int&&) { delivered.push_back(k); });
    ASSERT_FALSE(delivered.empty());
    EXPECT_LT(delivered.size(), 30u); // stopped near key 60, far from 1000 keys
    for (std::size_t i = 1; i < delivered.size(); ++i)
        EXPECT_LT(delivered[i - 1], delivered[i]);
    EXPECT_NE(std::find(delivered.begin(), delivered.end(), 60u), delivered.end());
}

TEST(batch, an_error_stops_the_batch_and_is_rethrown) {
    batch_options o;
    o.jobs = 2;
    std::atomic<int> after{0};
    EXPECT_THROW(run_batch<int>(
                     o, keys(3000),
                     [&](std::uint64_t k) {
                         if (k == 30)
                             throw std::runtime_error("work failed");
                         return 0;
                     },
                     [](std::uint64_t, const int&) {}, [&](std::uint64_t, int&&) { ++after; }),
                 std::runtime_error);
    EXPECT_LT(after.load(), 100);
    EXPECT_THROW(run_batch<int>(
                     o, keys(30), [](std::uint64_t) { return 0; }, [](std::uint64_t, const int&) {},
                     [](std::uint64_t k, int&&) {
                         if (k == 9)
                             throw std::runtime_error("cannot write");
                     }),
                 std::runtime_error);
}

} // namespace
