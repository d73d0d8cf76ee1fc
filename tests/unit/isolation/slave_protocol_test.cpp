// The --isolate pipe protocol: every message round-trips bit-exact; malformed, truncated or oversized
// bytes from the other side are a clean protocol_error; frames over a socket handle EOF, deadlines
// and a dead peer (EPIPE, not SIGPIPE).

#include <bit>
#include <cmath>
#include <limits>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/master/slave_protocol.hpp"

using namespace flm::master;
using namespace flm::master::protocol;

namespace {

std::vector<request> sample_requests() {
    return {
        instantiate_request{version, "/tmp/a b/ü.fmu", "plant", log_level::debug, true},
        setup_request{0.25, 5.0, std::nullopt},
        setup_request{-1.0, std::nullopt, 1e-6},
        enter_init_request{},
        exit_init_request{},
        do_step_request{0.1 + 0.2, 1e-4},
        do_step_request{-0.0, std::numeric_limits<double>::denorm_min()},
        terminate_request{},
        get_request{{0, 3, 7, 1u << 20}},
        get_request{{}},
        set_request{{1, 2, 3, 4}, {value{-2.5}, value{-7}, value{true}, value{std::string("x\0y", 3)}}},
        free_request{},
    };
}

std::vector<std::pair<child_message, request>> sample_child_messages() {
    reply failed;
    failed.failed = failure{errc::timeout, true, "plant", "fmi2DoStep", 0.3, "no reply"};
    reply plain_failure;
    plain_failure.failed = failure{errc::dl_load_error, false, "", "", 0.0, "x.so: cannot load"};
    reply inst;
    inst.guid = "{1234}";
    inst.variables = 42;
    reply got;
    got.values = {value{std::numeric_limits<double>::infinity()}, value{std::numeric_limits<int>::min()},
                  value{false}, value{std::string()}};
    return {
        {log_message{log_level::warning, "plant [fmi2Warning] logStatusWarning: hot"}, do_step_request{}},
        {trace_message{"[fmi2] plant: fmi2DoStep(...) -> fmi2OK"}, do_step_request{}},
        {reply{}, do_step_request{}},
        {failed, do_step_request{}},
        {plain_failure, instantiate_request{}},
        {inst, instantiate_request{}},
        {got, get_request{{1, 2, 3, 4}}},
    };
}

std::vector<std::byte> with(std::vector<std::byte> b, std::size_t at, std::uint8_t x) {
    b.at(at) = static_cast<std::byte>(x);
    return b;
}

struct socket_pair {
    int a = -1, b = -1;
    socket_pair() {
        int sv[2];
        EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv), 0);
        a = sv[0];
        b = sv[1];
    }
    ~socket_pair() {
        close_a();
        close_b();
    }
    void close_a() {
        if (a >= 0)
            ::close(a);
        a = -1;
    }
    void close_b() {
        if (b >= 0)
            ::close(b);
        b = -1;
    }
    void raw(const std::vector<unsigned char>& bytes_) const {
        ASSERT_EQ(::write(b, bytes_.data(), bytes_.size()), static_cast<ssize_t>(bytes_.size()));
    }
};

} // namespace

TEST(slave_protocol, every_request_round_trips) {
    for (const auto& r : sample_requests()) {
        const auto bytes_ = encode(r);
        EXPECT_EQ(decode_request(bytes_), r) << "kind " << static_cast<int>(bytes_.front());
    }
}

TEST(slave_protocol, reals_cross_bit_exact) {
    for (double x : {std::nan(""), -std::nan(""), -0.0, 0.1 + 0.2, std::numeric_limits<double>::max()}) {
        const auto back = std::get<do_step_request>(decode_request(encode(do_step_request{x, x})));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(back.t), std::bit_cast<std::uint64_t>(x));
    }
}

TEST(slave_protocol, every_child_message_round_trips) {
    for (const auto& [m, answered] : sample_child_messages()) {
        const auto bytes_ = std::visit(
            [&](const auto& x) {
                if constexpr (std::is_same_v<std::decay_t<decltype(x)>, reply>)
                    return encode(x, answered);
                else
                    return encode(x);
            },
            m);
        EXPECT_EQ(decode_child_message(bytes_, answered), m);
    }
}

TEST(slave_protocol, every_truncation_and_any_trailing_byte_is_a_protocol_error) {
    for (const auto& r : sample_requests()) {
        const auto full = encode(r);
        for (std::size_t n = 0; n < full.size(); ++n)
            EXPECT_THROW(decode_request(std::span(full).first(n)), protocol_error)
                << n << " of " << full.size();
        auto longer = full;
        longer.push_back(std::byte{0});
        EXPECT_THROW(decode_request(longer), protocol_error);
    }
    for (const auto& [m, answered] : sample_child_messages()) {
        if (!std::holds_alternative<reply>(m))
            continue;
        const auto full = encode(std::get<reply>(m), answered);
        for (std::size_t n = 0; n < full.size(); ++n)
            EXPECT_THROW(decode_child_message(std::span(full).first(n), answered), protocol_error) << n;
    }
}

TEST(slave_protocol, malformed_fields_are_protocol_errors) {
    const auto step = encode(do_step_request{1, 2});
    EXPECT_THROW(decode_request(with(step, 0, 200)), protocol_error);            // unknown kind
    EXPECT_THROW(decode_child_message(step, do_step_request{}), protocol_error); // a request as a reply

    const auto set = encode(set_request{{1}, {value{1.0}}});
    EXPECT_THROW(decode_request(with(set, 1 + 4 + 8, 9)), protocol_error); // unknown value tag

    const auto inst = encode(instantiate_request{version, "f", "i", log_level::error, false});
    EXPECT_THROW(decode_request(with(inst, inst.size() - 2, 17)), protocol_error); // log level
    EXPECT_THROW(decode_request(with(inst, inst.size() - 1, 2)), protocol_error);  // boolean 2

    reply failed;
    failed.failed = failure{};
    const auto f = encode(failed, do_step_request{});
    EXPECT_THROW(decode_child_message(with(f, 2, 250), do_step_request{}), protocol_error); // errc

    // A count far beyond the payload is refused before anything is allocated.
    auto get = encode(get_request{{5}});
    get[1] = get[2] = get[3] = std::byte{0xFF};
    get[4] = std::byte{0x7F};
    EXPECT_THROW(decode_request(get), protocol_error);
    // A string length past the end.
    auto log = encode(log_message{log_level::info, "abc"});
    log[2] = std::byte{0xFF};
    EXPECT_THROW(decode_child_message(log, do_step_request{}), protocol_error);
    // An index over the limit.
    auto big = encode(get_request{{std::size_t{1} << 40}});
    EXPECT_THROW(decode_request(big), protocol_error);
}

TEST(slave_protocol, call_names_follow_the_variable_type) {
    model_description md;
    md.variables.resize(2);
    md.variables[0].type = var_type::real;
    md.variables[1].type = var_type::enumeration;
    EXPECT_EQ(call_name(do_step_request{}, md), "fmi2DoStep");
    EXPECT_EQ(call_name(get_request{{0}}, md), "fmi2GetReal");
    EXPECT_EQ(call_name(set_request{{1}, {value{1}}}, md), "fmi2SetInteger");
    EXPECT_EQ(call_name(free_request{}, md), "fmi2FreeInstance");
}

TEST(slave_protocol, frames_cross_a_socket) {
    socket_pair s;
    const auto payload = encode(set_request{{1, 2}, {value{1.5}, value{std::string(100000, 'x')}}});
    ASSERT_TRUE(send_frame(s.b, payload));
    bytes in;
    ASSERT_EQ(receive_frame(s.a, in), read_status::ok);
    EXPECT_EQ(in, payload);
}

TEST(slave_protocol, bad_lengths_eof_and_deadlines) {
    {
        socket_pair s;
        s.raw({0, 0, 0, 0});
        bytes in;
        EXPECT_THROW(receive_frame(s.a, in), protocol_error);
    }
    {
        socket_pair s;
        s.raw({0x01, 0x00, 0x00, 0x7F}); // 2 GiB
        bytes in;
        EXPECT_THROW(receive_frame(s.a, in), protocol_error);
    }
    {
        socket_pair s;
        s.raw({10, 0, 0, 0, 5, 5}); // 2 of 10 bytes, then EOF
        s.close_b();
        bytes in;
        EXPECT_EQ(receive_frame(s.a, in), read_status::closed);
    }
    {
        socket_pair s;
        s.raw({10, 0}); // half a header, then silence
        bytes in;
        const auto t0 = std::chrono::steady_clock::now();
        EXPECT_EQ(receive_frame(s.a, in, t0 + std::chrono::milliseconds(100)), read_status::timed_out);
        const auto waited = std::chrono::steady_clock::now() - t0;
        EXPECT_GE(waited, std::chrono::milliseconds(95));
        EXPECT_LT(waited, std::chrono::seconds(5));
    }
}

TEST(slave_protocol, a_dead_peer_is_epipe_not_sigpipe) {
    socket_pair s;
    s.close_a();
    // Without MSG_NOSIGNAL this would kill the test process with SIGPIPE.
    EXPECT_FALSE(send_frame(s.b, encode(free_request{})));
}
