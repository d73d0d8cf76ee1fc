#include "flm/master/slave_protocol.hpp"

#include <bit>
#include <cerrno>
#include <cstring>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "overloaded.hpp"

namespace flm::master::protocol {

namespace {

enum class kind : std::uint8_t {
    instantiate = 1,
    setup = 2,
    enter_init = 3,
    exit_init = 4,
    do_step = 5,
    terminate = 6,
    get = 7,
    set = 8,
    free = 9,
    log = 64,
    trace = 65,
    reply = 66,
};

enum class tag : std::uint8_t {
    real = 0,
    integer = 1,
    boolean = 2,
    string = 3,
    float32 = 4,
    int64 = 5,
    uint64 = 6,
    binary = 7
};

class writer {
public:
    explicit writer(kind k) { u8(static_cast<std::uint8_t>(k)); }
    void u8(std::uint8_t x) { out_.push_back(static_cast<std::byte>(x)); }
    void u32(std::uint32_t x) {
        for (int i = 0; i < 4; ++i)
            u8(static_cast<std::uint8_t>(x >> (8 * i)));
    }
    void u64(std::uint64_t x) {
        for (int i = 0; i < 8; ++i)
            u8(static_cast<std::uint8_t>(x >> (8 * i)));
    }
    void f64(double x) { u64(std::bit_cast<std::uint64_t>(x)); }
    void boolean(bool x) { u8(x ? 1 : 0); }
    void string(const std::string& s) {
        if (s.size() > max_frame)
            throw error(errc::io_error,
                        "protocol: a string of " + std::to_string(s.size()) + " bytes is too long");
        u32(static_cast<std::uint32_t>(s.size()));
        for (char c : s)
            u8(static_cast<std::uint8_t>(c));
    }
    void optional_f64(const std::optional<double>& x) {
        boolean(x.has_value());
        if (x)
            f64(*x);
    }
    void count(std::size_t n) {
        if (n > max_frame)
            throw error(errc::io_error, "protocol: " + std::to_string(n) + " items are too many");
        u32(static_cast<std::uint32_t>(n));
    }
    void val(const value& v) {
        if (const auto* r = std::get_if<double>(&v)) {
            u8(static_cast<std::uint8_t>(tag::real));
            f64(*r);
        } else if (const auto* i = std::get_if<int>(&v)) {
            u8(static_cast<std::uint8_t>(tag::integer));
            u32(static_cast<std::uint32_t>(*i));
        } else if (const auto* b = std::get_if<bool>(&v)) {
            u8(static_cast<std::uint8_t>(tag::boolean));
            boolean(*b);
        } else if (const auto* f = std::get_if<float>(&v)) { // FMI 3.0 Float32, bit for bit
            u8(static_cast<std::uint8_t>(tag::float32));
            u32(std::bit_cast<std::uint32_t>(*f));
        } else if (const auto* s = std::get_if<std::int64_t>(&v)) {
            u8(static_cast<std::uint8_t>(tag::int64));
            u64(static_cast<std::uint64_t>(*s));
        } else if (const auto* u = std::get_if<std::uint64_t>(&v)) {
            u8(static_cast<std::uint8_t>(tag::uint64));
            u64(*u);
        } else if (const auto* bytes = std::get_if<binary_value>(&v)) { // length, then the bytes
            u8(static_cast<std::uint8_t>(tag::binary));
            string(std::string(bytes->begin(), bytes->end()));
        } else {
            u8(static_cast<std::uint8_t>(tag::string));
            string(std::get<std::string>(v));
        }
    }
    bytes finish() { return std::move(out_); }

private:
    bytes out_;
};

class reader {
public:
    explicit reader(std::span<const std::byte> in) : in_(in) {}
    std::uint8_t u8() {
        need(1);
        return static_cast<std::uint8_t>(in_[pos_++]);
    }
    std::uint32_t u32() {
        need(4);
        std::uint32_t x = 0;
        for (int i = 0; i < 4; ++i)
            x |= static_cast<std::uint32_t>(in_[pos_++]) << (8 * i);
        return x;
    }
    std::uint64_t u64() {
        need(8);
        std::uint64_t x = 0;
        for (int i = 0; i < 8; ++i)
            x |= static_cast<std::uint64_t>(in_[pos_++]) << (8 * i);
        return x;
    }
    double f64() { return std::bit_cast<double>(u64()); }
    bool boolean() {
        const auto b = u8();
        if (b > 1)
            throw protocol_error("protocol: boolean byte " + std::to_string(b) + " is neither 0 nor 1");
        return b == 1;
    }
    std::string string() {
        const std::uint32_t n = u32();
        need(n);
        std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
        pos_ += n;
        return s;
    }
    std::optional<double> optional_f64() {
        if (!boolean())
            return std::nullopt;
        return f64();
    }
    /// A count of items each at least `min_size` bytes long: refused before allocating when the
    /// rest of the payload cannot hold them.
    std::size_t count(std::size_t min_size) {
        const std::uint32_t n = u32();
        if (static_cast<std::uint64_t>(n) * min_size > in_.size() - pos_)
            throw protocol_error("protocol: " + std::to_string(n) + " items do not fit in the " +
                                 std::to_string(in_.size() - pos_) + " bytes left");
        return n;
    }
    std::size_t index() {
        const std::uint64_t i = u64();
        if (i > static_cast<std::uint64_t>(max_frame))
            throw protocol_error("protocol: variable index " + std::to_string(i) + " is out of range");
        return static_cast<std::size_t>(i);
    }
    value val() {
        const auto t = u8();
        switch (static_cast<tag>(t)) {
        case tag::real:
            return f64();
        case tag::integer:
            return static_cast<int>(u32());
        case tag::boolean:
            return boolean();
        case tag::string:
            return string();
        case tag::float32:
            return std::bit_cast<float>(u32());
        case tag::int64:
            return static_cast<std::int64_t>(u64());
        case tag::uint64:
            return u64();
        case tag::binary: {
            const std::string s = string();
            return binary_value(s.begin(), s.end());
        }
        }
        throw protocol_error("protocol: unknown value tag " + std::to_string(t));
    }
    log_level level() {
        const auto l = u8();
        if (l > static_cast<std::uint8_t>(log_level::debug))
            throw protocol_error("protocol: unknown log level " + std::to_string(l));
        return static_cast<log_level>(l);
    }
    void end() const {
        if (pos_ != in_.size())
            throw protocol_error("protocol: " + std::to_string(in_.size() - pos_) +
                                 " unexpected bytes after the message");
    }

private:
    void need(std::size_t n) const {
        if (n > in_.size() - pos_)
            throw protocol_error("protocol: message truncated (" + std::to_string(n) + " bytes needed, " +
                                 std::to_string(in_.size() - pos_) + " left)");
    }
    std::span<const std::byte> in_;
    std::size_t pos_ = 0;
};

constexpr auto last_errc = errc::interrupted;

using detail::overloaded;

} // namespace

bytes encode(const request& r) {
    return std::visit(overloaded{
                          [](const instantiate_request& q) {
                              writer w(kind::instantiate);
                              w.u32(q.protocol_version);
                              w.string(q.fmu_file);
                              w.string(q.instance);
                              w.u8(static_cast<std::uint8_t>(q.level));
                              w.boolean(q.trace_fmi);
                              return w.finish();
                          },
                          [](const setup_request& q) {
                              writer w(kind::setup);
                              w.f64(q.start);
                              w.optional_f64(q.stop);
                              w.optional_f64(q.tolerance);
                              return w.finish();
                          },
                          [](const enter_init_request&) { return writer(kind::enter_init).finish(); },
                          [](const exit_init_request&) { return writer(kind::exit_init).finish(); },
                          [](const do_step_request& q) {
                              writer w(kind::do_step);
                              w.f64(q.t);
                              w.f64(q.h);
                              return w.finish();
                          },
                          [](const terminate_request&) { return writer(kind::terminate).finish(); },
                          [](const get_request& q) {
                              writer w(kind::get);
                              w.count(q.indices.size());
                              for (auto i : q.indices)
                                  w.u64(i);
                              return w.finish();
                          },
                          [](const set_request& q) {
                              if (q.indices.size() != q.values.size())
                                  throw error(errc::usage, "protocol: set with " +
                                                               std::to_string(q.indices.size()) +
                                                               " indices but " +
                                                               std::to_string(q.values.size()) + " values");
                              writer w(kind::set);
                              w.count(q.indices.size());
                              for (std::size_t k = 0; k < q.indices.size(); ++k) {
                                  w.u64(q.indices[k]);
                                  w.val(q.values[k]);
                              }
                              return w.finish();
                          },
                          [](const free_request&) { return writer(kind::free).finish(); },
                      },
                      r);
}

bytes encode(const log_message& m) {
    writer w(kind::log);
    w.u8(static_cast<std::uint8_t>(m.level));
    w.string(m.line);
    return w.finish();
}

bytes encode(const trace_message& m) {
    writer w(kind::trace);
    w.string(m.line);
    return w.finish();
}

bytes encode(const reply& r, const request& answered) {
    writer w(kind::reply);
    w.boolean(!r.failed);
    if (r.failed) {
        const failure& f = *r.failed;
        w.u8(static_cast<std::uint8_t>(f.code));
        w.boolean(f.from_fmu);
        w.string(f.instance);
        w.string(f.function);
        w.f64(f.time);
        w.string(f.message);
    } else if (std::holds_alternative<instantiate_request>(answered)) {
        w.string(r.guid);
        w.u64(r.variables);
    } else if (std::holds_alternative<get_request>(answered)) {
        w.count(r.values.size());
        for (const auto& v : r.values)
            w.val(v);
    } else if (std::holds_alternative<do_step_request>(answered)) {
        w.boolean(r.terminated);
    }
    return w.finish();
}

request decode_request(std::span<const std::byte> payload) {
    reader in(payload);
    const auto k = in.u8();
    request out;
    switch (static_cast<kind>(k)) {
    case kind::instantiate: {
        instantiate_request q;
        q.protocol_version = in.u32();
        q.fmu_file = in.string();
        q.instance = in.string();
        q.level = in.level();
        q.trace_fmi = in.boolean();
        out = std::move(q);
        break;
    }
    case kind::setup: {
        setup_request q;
        q.start = in.f64();
        q.stop = in.optional_f64();
        q.tolerance = in.optional_f64();
        out = q;
        break;
    }
    case kind::enter_init:
        out = enter_init_request{};
        break;
    case kind::exit_init:
        out = exit_init_request{};
        break;
    case kind::do_step: {
        do_step_request q;
        q.t = in.f64();
        q.h = in.f64();
        out = q;
        break;
    }
    case kind::terminate:
        out = terminate_request{};
        break;
    case kind::get: {
        get_request q;
        q.indices.resize(in.count(8));
        for (auto& i : q.indices)
            i = in.index();
        out = std::move(q);
        break;
    }
    case kind::set: {
        set_request q;
        const std::size_t n = in.count(8 + 2);
        q.indices.reserve(n);
        q.values.reserve(n);
        for (std::size_t k2 = 0; k2 < n; ++k2) {
            q.indices.push_back(in.index());
            q.values.push_back(in.val());
        }
        out = std::move(q);
        break;
    }
    case kind::free:
        out = free_request{};
        break;
    default:
        throw protocol_error("protocol: unknown request kind " + std::to_string(k));
    }
    in.end();
    return out;
}

child_message decode_child_message(std::span<const std::byte> payload, const request& answered) {
    reader in(payload);
    const auto k = in.u8();
    child_message out;
    switch (static_cast<kind>(k)) {
    case kind::log: {
        log_message m;
        m.level = in.level();
        m.line = in.string();
        out = std::move(m);
        break;
    }
    case kind::trace:
        out = trace_message{in.string()};
        break;
    case kind::reply: {
        reply r;
        if (!in.boolean()) {
            failure f;
            const auto code = in.u8();
            if (code > static_cast<std::uint8_t>(last_errc))
                throw protocol_error("protocol: unknown error code " + std::to_string(code));
            f.code = static_cast<errc>(code);
            f.from_fmu = in.boolean();
            f.instance = in.string();
            f.function = in.string();
            f.time = in.f64();
            f.message = in.string();
            r.failed = std::move(f);
        } else if (std::holds_alternative<instantiate_request>(answered)) {
            r.guid = in.string();
            r.variables = in.u64();
        } else if (std::holds_alternative<get_request>(answered)) {
            r.values.resize(in.count(2));
            for (auto& v : r.values)
                v = in.val();
        } else if (std::holds_alternative<do_step_request>(answered)) {
            r.terminated = in.boolean();
        }
        out = std::move(r);
        break;
    }
    default:
        throw protocol_error("protocol: unknown child message kind " + std::to_string(k));
    }
    in.end();
    return out;
}

std::string call_name(const request& r, const model_description& md) {
    auto accessor = [&](const char* verb, const std::vector<std::size_t>& indices) {
        std::string type = "Real";
        if (!indices.empty() && indices.front() < md.variables.size())
            switch (md.variables[indices.front()].type) {
            case var_type::real:
                break;
            case var_type::integer:
            case var_type::enumeration:
                type = "Integer";
                break;
            case var_type::boolean:
                type = "Boolean";
                break;
            case var_type::string:
                type = "String";
                break;
            case var_type::binary:
                type = "Binary";
                break;
            }
        return std::string("fmi2") + verb + type;
    };
    return std::visit(
        overloaded{
            [](const instantiate_request&) { return std::string("fmi2Instantiate"); },
            [](const setup_request&) { return std::string("fmi2SetupExperiment"); },
            [](const enter_init_request&) { return std::string("fmi2EnterInitializationMode"); },
            [](const exit_init_request&) { return std::string("fmi2ExitInitializationMode"); },
            [](const do_step_request&) { return std::string("fmi2DoStep"); },
            [](const terminate_request&) { return std::string("fmi2Terminate"); },
            [&](const get_request& q) { return accessor("Get", q.indices); },
            [&](const set_request& q) { return accessor("Set", q.indices); },
            [](const free_request&) { return std::string("fmi2FreeInstance"); },
        },
        r);
}

bool send_frame(int fd, std::span<const std::byte> payload) {
    if (payload.empty() || payload.size() > max_frame)
        throw error(errc::io_error,
                    "protocol: refusing to send a frame of " + std::to_string(payload.size()) + " bytes");
    bytes frame(4 + payload.size());
    const auto n = static_cast<std::uint32_t>(payload.size());
    for (int i = 0; i < 4; ++i)
        frame[static_cast<std::size_t>(i)] = static_cast<std::byte>(n >> (8 * i));
    std::memcpy(frame.data() + 4, payload.data(), payload.size());
    std::size_t done = 0;
    while (done < frame.size()) {
        const ssize_t w = ::send(fd, frame.data() + done, frame.size() - done, MSG_NOSIGNAL);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            if (errno == EPIPE || errno == ECONNRESET)
                return false;
            throw error(errc::io_error, std::string("protocol: send failed: ") + std::strerror(errno));
        }
        done += static_cast<std::size_t>(w);
    }
    return true;
}

namespace {

// Reads exactly `out.size()` bytes. `closed` on EOF/reset before they all arrived. Without a deadline
// recv simply blocks; with one, recv is tried first (the payload usually follows its header at once)
// and poll waits only when nothing is there yet.
read_status read_exactly(int fd, std::span<std::byte> out,
                         const std::optional<std::chrono::steady_clock::time_point>& deadline) {
    std::size_t done = 0;
    while (done < out.size()) {
        const ssize_t r = ::recv(fd, out.data() + done, out.size() - done, deadline ? MSG_DONTWAIT : 0);
        if (r > 0) {
            done += static_cast<std::size_t>(r);
            continue;
        }
        if (r == 0)
            return read_status::closed;
        if (errno == EINTR)
            continue;
        if (errno == ECONNRESET)
            return read_status::closed;
        if (!deadline || (errno != EAGAIN && errno != EWOULDBLOCK))
            throw error(errc::io_error, std::string("protocol: receive failed: ") + std::strerror(errno));
        const auto left =
            std::chrono::ceil<std::chrono::milliseconds>(*deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0)
            return read_status::timed_out;
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30))) < 0 && errno != EINTR)
            throw error(errc::io_error, std::string("protocol: poll failed: ") + std::strerror(errno));
    }
    return read_status::ok;
}

} // namespace

read_status receive_frame(int fd, bytes& payload,
                          std::optional<std::chrono::steady_clock::time_point> deadline) {
    std::byte header[4];
    if (const auto s = read_exactly(fd, header, deadline); s != read_status::ok)
        return s;
    std::uint32_t n = 0;
    for (int i = 0; i < 4; ++i)
        n |= static_cast<std::uint32_t>(header[i]) << (8 * i);
    if (n == 0 || n > max_frame)
        throw protocol_error("protocol: frame length " + std::to_string(n) + " is outside 1.." +
                             std::to_string(max_frame));
    payload.resize(n);
    return read_exactly(fd, payload, deadline);
}

} // namespace flm::master::protocol
