#pragma once
// The random-sample generator of `flm-cosim sweep --samples K --seed S`, specified exactly so that any
// shard, any --jobs and any other implementation draw the same values:
//
//   SplitMix64 (Steele, Lea, Flood 2014): output k (k = 1, 2, ...) of the generator seeded with S is
//     mix(S + k * 0x9E3779B97F4A7C15 mod 2^64), where
//     mix(z): z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9; z = (z ^ (z >> 27)) * 0x94D049BB133111EB;
//             return z ^ (z >> 31)   (all mod 2^64);
//   u = (output >> 11) * 2^-53, a double in [0, 1) from the top 53 bits;
//   run i (0-based), range j (0-based, in the order of the --vary options), V ranges:
//     k = i * V + j + 1 (the generator's outputs read row by row), value = LO + (HI - LO) * u.
//
// Written here (not std::uniform_real_distribution, whose output the C++ standard leaves to the
// implementation).

#include <cstdint>

namespace flm::sweep {

/// SplitMix64's output function.
[[nodiscard]] constexpr std::uint64_t splitmix64_mix(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/// Output k (1-based) of SplitMix64 seeded with `seed`.
[[nodiscard]] constexpr std::uint64_t splitmix64_output(std::uint64_t seed, std::uint64_t k) noexcept {
    return splitmix64_mix(seed + k * 0x9E3779B97F4A7C15ULL);
}

/// The top 53 bits as a double in [0, 1).
[[nodiscard]] constexpr double unit_interval(std::uint64_t bits) noexcept {
    return static_cast<double>(bits >> 11) * 0x1p-53;
}

/// u in [0, 1) of run `run_index`, range `range_index` of `range_count`.
[[nodiscard]] constexpr double sample_unit(std::uint64_t seed, std::uint64_t run_index,
                                           std::uint64_t range_index, std::uint64_t range_count) noexcept {
    return unit_interval(splitmix64_output(seed, run_index * range_count + range_index + 1));
}

} // namespace flm::sweep
