// FMU-state byte format (state_io): writer/reader round trip, and the reader's contract that its
// buffer is untrusted: every truncation or oversize length throws flm::fmu::error and nothing is
// read outside the buffer. Each truncated buffer is its own heap allocation of exactly that size,
// so the sanitizer tree (ASan) catches any read past its end.

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/errors.hpp"
#include "flm/fmu/state_io.hpp"

namespace {

using flm::fmu::state_reader;
using flm::fmu::state_writer;

const std::string nul_string("a\0b\0", 4);
const std::vector<double> some_doubles = {0.1, -0.0, 5e-324, 1e300, std::numeric_limits<double>::infinity()};

// One record of every kind.
state_writer write_record() {
    state_writer w;
    w.put_u32(0xdeadbeefU);
    w.put_u64(std::numeric_limits<std::uint64_t>::max());
    w.put_double(1 / 3.);
    w.put_doubles(some_doubles);
    w.put_string("\xC3\xBC <&> %s");
    w.put_string("");
    w.put_string(nul_string);
    w.put_u32(7);
    return w;
}

// Reads the record back; throws flm::fmu::error at the first truncation.
void read_record(state_reader& r) {
    EXPECT_EQ(r.get_u32(), 0xdeadbeefU);
    EXPECT_EQ(r.get_u64(), std::numeric_limits<std::uint64_t>::max());
    EXPECT_EQ(r.get_double(), 1 / 3.);
    std::vector<double> d(some_doubles.size());
    r.get_doubles(d);
    for (std::size_t i = 0; i < d.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(d[i]), std::bit_cast<std::uint64_t>(some_doubles[i])) << i;
    }
    EXPECT_EQ(r.get_string(), "\xC3\xBC <&> %s");
    EXPECT_EQ(r.get_string(), "");
    EXPECT_EQ(r.get_string(), nul_string);
    EXPECT_EQ(r.get_u32(), 7U);
}

TEST(StateIo, RoundTrip) {
    const auto w = write_record();
    state_reader r(w.bytes());
    read_record(r);
    EXPECT_EQ(r.remaining(), 0U);
}

// Regression: an empty span (a model with no values of that kind) must not pass a null pointer
// to std::memcpy, which is undefined even for 0 bytes (UBSan caught it).
TEST(StateIo, EmptyDoubleSpanRoundTrip) {
    state_writer w;
    w.put_doubles(std::span<const double>{});
    w.put_u32(7);
    EXPECT_EQ(w.bytes().size(), 8U + 4U);
    state_reader r(w.bytes());
    r.get_doubles(std::span<double>{});
    EXPECT_EQ(r.get_u32(), 7U);
    EXPECT_EQ(r.remaining(), 0U);
}

TEST(StateIo, LayoutSizes) {
    state_writer w;
    w.put_u32(1);
    EXPECT_EQ(w.bytes().size(), 4U);
    w.put_u64(1);
    EXPECT_EQ(w.bytes().size(), 12U);
    w.put_double(1.0);
    EXPECT_EQ(w.bytes().size(), 20U);
    w.put_string("abc"); // u64 length + bytes
    EXPECT_EQ(w.bytes().size(), 31U);
    const double three[] = {1, 2, 3};
    w.put_doubles(three); // u64 count + 8 bytes each
    EXPECT_EQ(w.bytes().size(), 63U);
}

TEST(StateIo, NaNPayloadSurvives) {
    const double nan = std::bit_cast<double>(std::uint64_t{0x7ff8000000001234ULL});
    state_writer w;
    w.put_double(nan);
    state_reader r(w.bytes());
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.get_double()), 0x7ff8000000001234ULL);
}

TEST(StateIo, TakeMovesTheBytesOut) {
    auto w = write_record();
    const std::vector<char> copy = w.bytes();
    const std::vector<char> taken = w.take();
    EXPECT_EQ(taken, copy);
}

TEST(StateIo, LongStringRoundTrip) {
    std::string big(100000, 'x');
    for (std::size_t i = 0; i < big.size(); ++i)
        big[i] = static_cast<char>(i * 31U);
    state_writer w;
    w.put_string(big);
    state_reader r(w.bytes());
    EXPECT_EQ(r.get_string(), big);
    EXPECT_EQ(r.remaining(), 0U);
}

TEST(StateIo, EveryTruncationThrowsAndNeverReadsOutOfBounds) {
    const std::vector<char> full = write_record().bytes();
    for (std::size_t k = 0; k < full.size(); ++k) {
        SCOPED_TRACE("prefix of " + std::to_string(k) + " of " + std::to_string(full.size()) + " bytes");
        // A fresh allocation of exactly k bytes (k == 0: no allocation at all).
        const std::vector<char> prefix(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(k));
        state_reader r(prefix);
        EXPECT_THROW(read_record(r), flm::fmu::error);
        EXPECT_LE(r.remaining(), k);
    }
}

TEST(StateIo, TruncationMessageSaysSo) {
    const std::vector<char> three(3, '\0');
    state_reader r(three);
    try {
        (void)r.get_u32();
        FAIL() << "no flm::fmu::error";
    } catch (const flm::fmu::error& e) {
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
    EXPECT_EQ(r.remaining(), 3U); // a failed read consumes nothing
}

TEST(StateIo, EmptyBufferThrowsOnEveryRead) {
    state_reader r(std::span<const char>{});
    EXPECT_EQ(r.remaining(), 0U);
    EXPECT_THROW((void)r.get_u32(), flm::fmu::error);
    EXPECT_THROW((void)r.get_u64(), flm::fmu::error);
    EXPECT_THROW((void)r.get_double(), flm::fmu::error);
    EXPECT_THROW((void)r.get_string(), flm::fmu::error);
    double d[1];
    EXPECT_THROW(r.get_doubles(d), flm::fmu::error);
}

std::vector<char> length_then(std::uint64_t n, std::size_t payload) {
    state_writer w;
    w.put_u64(n);
    std::vector<char> b = w.bytes();
    b.resize(b.size() + payload, 'z');
    return b;
}

TEST(StateIo, StringLengthLargerThanTheBufferThrows) {
    for (const std::uint64_t n :
         {std::uint64_t{4}, std::uint64_t{1} << 20, std::uint64_t{1} << 40,
          std::numeric_limits<std::uint64_t>::max(), std::numeric_limits<std::uint64_t>::max() - 7}) {
        SCOPED_TRACE(n);
        const auto bytes = length_then(n, 3); // 3 bytes follow the length
        state_reader r(bytes);
        EXPECT_THROW((void)r.get_string(), flm::fmu::error);
    }
    const auto exact = length_then(3, 3); // the boundary: exactly enough bytes
    state_reader r(exact);
    EXPECT_EQ(r.get_string(), "zzz");
}

TEST(StateIo, DoubleCountMismatchThrows) {
    state_writer w;
    const double two[] = {1.0, 2.0};
    w.put_doubles(two);
    {
        state_reader r(w.bytes());
        double three[3];
        EXPECT_THROW(r.get_doubles(three), flm::fmu::error);
    }
    {
        state_reader r(w.bytes());
        double one[1];
        EXPECT_THROW(r.get_doubles(one), flm::fmu::error);
    }
}

TEST(StateIo, HugeDoubleCountThrows) {
    // A count that would overflow count * 8: must be rejected, not multiplied.
    for (const std::uint64_t n : {std::numeric_limits<std::uint64_t>::max(), std::uint64_t{1} << 61}) {
        const auto bytes = length_then(n, 16);
        state_reader r(bytes);
        double two[2];
        EXPECT_THROW(r.get_doubles(two), flm::fmu::error);
    }
}

TEST(StateIo, RandomBytesEitherParseOrThrowError) {
    std::mt19937 rng(12345); // fixed seed
    std::uniform_int_distribution<int> byte(0, 255);
    std::uniform_int_distribution<std::size_t> len(0, 48);
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<char> b(len(rng));
        for (auto& c : b)
            c = static_cast<char>(byte(rng));
        // Make small string lengths likely so that the success path is exercised too.
        if (b.size() >= 8 && trial % 2 == 0) {
            const std::uint64_t n = static_cast<std::uint64_t>(trial % 24);
            std::memcpy(b.data(), &n, sizeof n);
        }
        state_reader r(b);
        try {
            (void)r.get_string();
            (void)r.get_u32();
            double d[1];
            r.get_doubles(d);
            (void)r.get_double();
        } catch (const flm::fmu::error&) {
        }
        EXPECT_LE(r.remaining(), b.size());
    }
}

} // namespace
