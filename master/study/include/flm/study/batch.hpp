#pragma once
// The study engine's batch runner: a pool of threads working through keys (run indices) that a
// generator yields in ascending order, with results handed on in key order through a bounded reorder
// buffer, so that a caller can stream them to a file as they finish with memory that does not grow
// with the number of runs.
//
//   - `jobs` threads (the calling thread is one of them) each take the next key and run `work(key)`;
//   - `window` bounds the keys taken but not yet handed on (running or finished, waiting for an earlier
//     key): a thread waits before taking a new key while the window is full;
//   - `first`: one key taken before every other (the nominal run of a sweep); nothing is handed on
//     before it has finished, so that every later result can refer to it;
//   - `finished(key, result)` is called as each result is ready (progress), `deliver(key, result)` in key
//     order; both under the runner's lock, so they need no locking of their own;
//   - `stop()` true: no new key is taken; running work is expected to end early (the scenarios stop on
//     the same interruption request). Every result of work that was taken is still delivered, in key
//     order, at the end.
// An exception from work, finished or deliver stops the batch and is rethrown after every thread has
// joined (results not yet delivered are then dropped).

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace flm::study {

struct batch_options {
    std::size_t jobs = 1;
    std::size_t window = 64;
    std::optional<std::uint64_t> first;
    std::function<bool()> stop; ///< empty: never
};

template <class Result>
void run_batch(const batch_options& options, const std::function<std::optional<std::uint64_t>()>& next,
               const std::function<Result(std::uint64_t)>& work,
               const std::function<void(std::uint64_t, const Result&)>& finished,
               const std::function<void(std::uint64_t, Result&&)>& deliver) {
    std::mutex m;
    std::condition_variable changed;
    std::map<std::uint64_t, std::optional<Result>> pending; // taken, not yet delivered
    bool first_taken = !options.first.has_value();
    bool first_done = !options.first.has_value();
    std::optional<std::uint64_t> ahead; // the generator's next key, not taken yet: nothing after it is ready
    bool pulled = false;
    bool exhausted = false;
    std::exception_ptr failure;
    const std::size_t window = std::max<std::size_t>(options.window, 1);
    const auto stopping = [&] {
        return failure != nullptr || (options.stop && options.stop());
    };
    const auto pull = [&] { // under the lock
        pulled = true;
        do {
            ahead = next();
        } while (ahead && options.first && *ahead == *options.first);
        exhausted = !ahead;
    };
    // Under the lock: the next key, or nothing when done or stopping.
    const auto take = [&]() -> std::optional<std::uint64_t> {
        if (stopping())
            return std::nullopt;
        if (!pulled)
            pull();
        if (!first_taken) {
            first_taken = true;
            return options.first;
        }
        if (exhausted)
            return std::nullopt;
        const auto k = ahead;
        pull();
        return k;
    };
    // Under the lock: hands on the finished prefix: keys before the generator's next one, once the first
    // key is done.
    const auto release = [&] {
        while (first_done && !pending.empty() && pending.begin()->second.has_value() &&
               (exhausted || pending.begin()->first < *ahead)) {
            auto node = pending.extract(pending.begin());
            deliver(node.key(), std::move(*node.mapped()));
        }
    };
    const auto worker = [&] {
        std::unique_lock lock(m);
        for (;;) {
            changed.wait(lock, [&] { return pending.size() < window || stopping(); });
            const auto key = take();
            if (!key)
                break;
            pending.emplace(*key, std::nullopt);
            lock.unlock();
            std::optional<Result> r;
            std::exception_ptr error;
            try {
                r.emplace(work(*key));
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            try {
                if (error)
                    std::rethrow_exception(error);
                finished(*key, *r);
                pending[*key] = std::move(r);
                if (options.first && *key == *options.first)
                    first_done = true;
                release();
            } catch (...) {
                if (!failure)
                    failure = std::current_exception();
            }
            changed.notify_all();
        }
        changed.notify_all();
    };
    {
        std::vector<std::thread> pool;
        for (std::size_t t = 1; t < std::max<std::size_t>(options.jobs, 1); ++t)
            pool.emplace_back(worker);
        worker();
        for (auto& t : pool)
            t.join();
    }
    if (failure)
        std::rethrow_exception(failure);
    first_done = true; // stopped before the first finished: the rest is still handed on, in order
    for (auto& [key, r] : pending)
        if (r)
            deliver(key, std::move(*r));
}

} // namespace flm::study
