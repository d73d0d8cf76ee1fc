#pragma once
// Observers: what the algorithm reports to, one job each (CSV file, memory, progress bar).

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/safe_output.hpp"

namespace flm::master {

/// Why a run stopped early, for the `# INCOMPLETE:` line.
struct failure_info {
    failure_info() = default;
    failure_info(std::string instance_, std::string function_, double time_, std::string message_)
        : instance(std::move(instance_)), function(std::move(function_)), time(time_),
          message(std::move(message_)) {}
    std::string instance; ///< instance name, "flm-cosim" for a master-side problem, empty for a signal
    std::string function; ///< fmi2 function, or the master's step that failed
    double time = 0.0;
    std::string message;
    std::string variable; ///< `instance.variable` of a non-finite value (nonfinite_error), else empty
    int signal = 0;       ///< the signal of an interruption (interrupted_error), else 0
    /// `<instance> <function> at t=<time>: <message>`, or the message alone when instance is empty
    /// ("interrupted by SIGTERM at t=0.35").
    std::string reason() const;
};

/// Receives samples. The algorithm calls started() once after initialisation, sample() at t0 and
/// at every output point, then exactly one of finished() or failed(). A run that fails during
/// initialisation calls neither started() nor anything else.
class observer {
public:
    virtual ~observer() = default;
    virtual void started(const std::vector<std::string>& headers, double start_time, double stop_time) = 0;
    virtual void sample(double t, const std::vector<value>& values) = 0;
    virtual void finished() = 0;
    virtual void failed(const failure_info& why) = 0;
};

/// CSV: first column `time`, then the headers; numbers in the shortest round-trip form, booleans
/// 1/0, strings quoted. Written through output_file (safe_output.hpp): a regular target appears only
/// on success (temporary, fsync, rename), a stream (standard output, a device, a FIFO) is written
/// through. On failure the rows go to `<output>.partial.csv` (a stream: stay in the stream), last
/// line `# INCOMPLETE: <failure_info::reason()>`; `<output>` is never created or changed. Nothing is
/// created at all before started(). Rows are formatted straight into one buffer (no allocation per
/// value) and written with one write(2) per 64 KiB. Throws error(io_error) when it cannot write.
class csv_writer final : public observer {
public:
    /// Inspects `output` now (output_target): a missing folder is an error here, before any work.
    explicit csv_writer(std::filesystem::path output);
    explicit csv_writer(output_target target);
    ~csv_writer() override;
    csv_writer(const csv_writer&) = delete;
    csv_writer& operator=(const csv_writer&) = delete;

    void started(const std::vector<std::string>& headers, double start_time, double stop_time) override;
    void sample(double t, const std::vector<value>& values) override;
    void finished() override;
    void failed(const failure_info& why) override;

    /// Where a partial result goes: `<output>.partial.csv` (links followed), or the stream itself.
    std::filesystem::path partial_path() const;
    /// True once failed() has kept the partial result.
    bool wrote_partial() const noexcept { return wrote_partial_; }
    const output_target& target() const noexcept { return target_; }

private:
    void flush();
    output_target target_;
    std::optional<output_file> file_;
    std::vector<char> buffer_;
    std::size_t used_ = 0;
    bool wrote_partial_ = false;
};

/// Keeps every sample in memory (tests, metrics). Rows are stored one after another: as doubles
/// (8 bytes a value) while every value recorded is a Real, which is the usual case; from the first
/// sample with another type on, as values. So a sample costs no allocation of its own.
class memory_recorder final : public observer {
public:
    void started(const std::vector<std::string>& headers, double, double) override { headers_ = headers; }
    /// Throws std::invalid_argument when `values` does not have one value per header.
    void sample(double t, const std::vector<value>& values) override;
    void finished() override { complete_ = true; }
    void failed(const failure_info& why) override { failure_ = why; }

    const std::vector<std::string>& headers() const noexcept { return headers_; }
    const std::vector<double>& times() const noexcept { return times_; }
    std::size_t size() const noexcept { return times_.size(); } ///< number of samples
    /// The values of sample `i` (one per header). Throws std::out_of_range if there is no such sample.
    std::vector<value> row(std::size_t i) const;
    bool complete() const noexcept { return complete_; }
    const failure_info& failure() const noexcept { return failure_; }
    /// Column by header as doubles (ints and bools converted). Throws std::out_of_range if absent.
    std::vector<double> column(const std::string& header) const;

private:
    std::vector<std::string> headers_;
    std::vector<double> times_;
    bool all_real_ = true;      ///< every value so far was a double: they are in reals_
    std::vector<double> reals_; ///< row-major, while all_real_
    std::vector<value> cells_;  ///< row-major, once a value of another type was recorded
    bool complete_ = false;
    failure_info failure_;
};

/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class progress_bar final : public observer {
public:
    progress_bar();
    void started(const std::vector<std::string>&, double start_time, double stop_time) override;
    void sample(double t, const std::vector<value>&) override;
    void finished() override;
    void failed(const failure_info&) override;

private:
    bool enabled_;
    double start_ = 0.0;
    double stop_ = 1.0;
    int last_percent_ = -1;
};

/// One CSV field: shortest round-trip reals, 1/0 booleans, quoted strings (`"` doubled).
std::string csv_field(const value& v);
/// Room csv_field_to needs for `v`.
std::size_t csv_field_size(const value& v) noexcept;
/// Writes csv_field(v) at `out` (at least csv_field_size(v) bytes) and returns the end; no allocation.
char* csv_field_to(char* out, const value& v) noexcept;

} // namespace flm::master
