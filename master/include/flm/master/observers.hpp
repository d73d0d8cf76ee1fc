#pragma once
// Observers: what the algorithm reports to, one job each (CSV file, memory, progress bar).

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "flm/master/model_description.hpp"

namespace flm::master {

/// Why a run stopped early, for the `# INCOMPLETE:` line.
struct failure_info {
    std::string instance; ///< instance name, or "flm-cosim" for a master-side problem
    std::string function; ///< fmi2 function, or the master's step that failed
    double time = 0.0;
    std::string message;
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
/// 1/0, strings quoted. Writes to `<output>.tmp-<pid>` and renames it to `<output>` only on
/// success. On failure the rows go to `<output>.partial.csv`, last line
/// `# INCOMPLETE: <instance> <function> at t=<time>: <message>`; `<output>` is never created.
/// Nothing is created at all before started(). Throws error(io_error) when it cannot write.
class csv_writer final : public observer {
public:
    explicit csv_writer(std::filesystem::path output);
    ~csv_writer() override;
    csv_writer(const csv_writer&) = delete;
    csv_writer& operator=(const csv_writer&) = delete;

    void started(const std::vector<std::string>& headers, double start_time, double stop_time) override;
    void sample(double t, const std::vector<value>& values) override;
    void finished() override;
    void failed(const failure_info& why) override;

    /// `<output>.partial.csv`
    std::filesystem::path partial_path() const;
    /// True once failed() has written the partial file.
    bool wrote_partial() const noexcept { return wrote_partial_; }

private:
    void write(const std::string& text);
    std::filesystem::path output_;
    std::filesystem::path temp_;
    std::FILE* file_ = nullptr;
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

/// One CSV field: shortest round-trip reals, 1/0 booleans, quoted strings.
std::string csv_field(const value& v);

} // namespace flm::master
