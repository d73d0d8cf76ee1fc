#pragma once
// The pipe protocol between the master and an isolated instance (`flm-cosim slave`, --isolate).
//
// Channel: one AF_UNIX stream socket; the child has it as fd 3 (`slave_channel_fd`) and uses no other
// descriptor for the protocol (its fd 1 is the parent's stderr, so an FMU printing on stdout cannot
// corrupt the channel). Both sides send with MSG_NOSIGNAL: a dead peer is EPIPE, never SIGPIPE.
//
// Frame: a 4-byte little-endian payload length N, 1 <= N <= max_frame, then N payload bytes. The first
// payload byte is the message kind; every later field is one of
//   u8, u32 (4 bytes LE), i32 (u32 bits), u64 (8 bytes LE), f64 (IEEE-754 bits as u64, so values
//   cross bit-exact), bool (u8 0/1), string (u32 length + bytes), optional<f64> (bool + f64 if set),
//   value (u8 tag 0 real / 1 integer / 2 boolean / 3 string, then f64 / i32 / bool / string).
// A payload must be consumed exactly: missing or trailing bytes, an unknown kind or tag, a length past
// the end are protocol_error. Neither side trusts the other's bytes.
//
// Conversation: the parent sends one request, the child answers with zero or more `log`/`trace`
// messages (sent as they happen, so lines logged before a crash or hang are not lost) and then exactly
// one `reply`. The first request is `instantiate`; `free` (or the end of the channel) ends the child.
//
//   request            fields                                           reply payload when ok
//   instantiate   (1)  u32 version, string fmu_file, string instance,  string guid, u64 variables
//                      u8 log_level, bool trace_fmi
//   setup         (2)  f64 start, optional<f64> stop, optional<f64> tol  -
//   enter_init    (3)  -                                                -
//   exit_init     (4)  -                                                -
//   do_step       (5)  f64 t, f64 h                                     bool terminated (step_result)
//   terminate     (6)  -                                                -
//   get           (7)  u32 n, n x u64 index                             u32 n, n x value
//   set           (8)  u32 n, n x (u64 index, value)                    -
//   free          (9)  -                                                -
//
//   child message      fields
//   log          (64)  u8 log_level, string line (already filtered by the requested level)
//   trace        (65)  string line (--trace-fmi)
//   reply        (66)  bool ok; ok: the payload above; not ok: u8 errc, bool from_fmu, string instance,
//                      string function, f64 time, string message (an fmu_error's fields when from_fmu)

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"
#include "flm/master/slave.hpp"

namespace flm::master::protocol {

constexpr std::uint32_t version = 2;           // 2: the do_step reply says whether the FMU asked to stop
constexpr std::uint32_t max_frame = 64u << 20; // 64 MiB: far above any honest get/set batch
constexpr int slave_channel_fd = 3;

/// Bytes that do not form a valid message (from a broken or hostile peer).
class protocol_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using bytes = std::vector<std::byte>;

// --- Requests (parent -> child).
struct instantiate_request {
    std::uint32_t protocol_version = version;
    std::string fmu_file;
    std::string instance;
    log_level level = log_level::warning;
    bool trace_fmi = false;
    bool operator==(const instantiate_request&) const = default;
};
struct setup_request {
    double start = 0.0;
    std::optional<double> stop;
    std::optional<double> tolerance;
    bool operator==(const setup_request&) const = default;
};
struct enter_init_request {
    bool operator==(const enter_init_request&) const = default;
};
struct exit_init_request {
    bool operator==(const exit_init_request&) const = default;
};
struct do_step_request {
    double t = 0.0;
    double h = 0.0;
    bool operator==(const do_step_request&) const = default;
};
struct terminate_request {
    bool operator==(const terminate_request&) const = default;
};
struct get_request {
    std::vector<std::size_t> indices;
    bool operator==(const get_request&) const = default;
};
struct set_request {
    std::vector<std::size_t> indices;
    std::vector<value> values;
    bool operator==(const set_request&) const = default;
};
struct free_request {
    bool operator==(const free_request&) const = default;
};
using request = std::variant<instantiate_request, setup_request, enter_init_request, exit_init_request,
                             do_step_request, terminate_request, get_request, set_request, free_request>;

// --- Child messages (child -> parent).
struct log_message {
    log_level level = log_level::info;
    std::string line;
    bool operator==(const log_message&) const = default;
};
struct trace_message {
    std::string line;
    bool operator==(const trace_message&) const = default;
};
/// An exception thrown in the child, carried back so the parent can rethrow it.
struct failure {
    errc code = errc::model_error;
    bool from_fmu = false; ///< an fmu_error: instance, function and time are meaningful
    std::string instance;
    std::string function;
    double time = 0.0;
    std::string message; ///< fmu_error::detail() when from_fmu, else what()
    bool operator==(const failure&) const = default;
};
struct reply {
    std::optional<failure> failed;
    std::string guid;            ///< instantiate
    std::uint64_t variables = 0; ///< instantiate
    std::vector<value> values;   ///< get
    bool terminated = false;     ///< do_step: step_result::terminated
    bool operator==(const reply&) const = default;
};
using child_message = std::variant<log_message, trace_message, reply>;

/// Payload of a request / child message. `encode(reply)` needs the request it answers, because the
/// ok payload depends on it.
bytes encode(const request& r);
bytes encode(const log_message& m);
bytes encode(const trace_message& m);
bytes encode(const reply& r, const request& answered);

/// Decode a payload; throw protocol_error for anything malformed.
request decode_request(std::span<const std::byte> payload);
child_message decode_child_message(std::span<const std::byte> payload, const request& answered);

/// The fmi2-level name of a request for messages ("fmi2DoStep"); get/set name the function of the
/// first variable's type in `md` ("fmi2GetReal").
std::string call_name(const request& r, const model_description& md);

// --- Frames over a file descriptor.
enum class read_status { ok, closed, timed_out };

/// Writes one frame (length + payload), retrying on EINTR and short writes, with MSG_NOSIGNAL.
/// Returns false when the peer is gone (EPIPE/ECONNRESET); throws error(io_error) on other errors.
bool send_frame(int fd, std::span<const std::byte> payload);

/// Reads one frame into `payload`, waiting at most until `deadline` (none: forever). `closed`: the
/// peer closed the channel before a whole frame (or reset it). Throws protocol_error for a length of
/// 0 or over max_frame, error(io_error) on other errors.
read_status receive_frame(int fd, bytes& payload,
                          std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);

} // namespace flm::master::protocol
