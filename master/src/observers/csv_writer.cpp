#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"

namespace flm::master {

std::string csv_field(const value& v) {
    if (const auto* s = std::get_if<std::string>(&v)) {
        std::string out = "\"";
        for (char c : *s) {
            if (c == '"')
                out += '"';
            out += c;
        }
        return out + "\"";
    }
    if (const auto* b = std::get_if<bool>(&v))
        return *b ? "1" : "0";
    return to_string(v);
}

namespace {
std::string quoted_header(const std::string& h) {
    if (h.find_first_of(",\"\n\r") == std::string::npos)
        return h;
    return csv_field(value(h));
}
} // namespace

csv_writer::csv_writer(std::filesystem::path output) : output_(std::move(output)) {
    temp_ = output_;
    temp_ += ".tmp-" + std::to_string(::getpid());
}

csv_writer::~csv_writer() {
    if (file_ != nullptr) {
        std::fclose(file_);
        std::error_code ec;
        std::filesystem::remove(temp_, ec);
    }
}

std::filesystem::path csv_writer::partial_path() const {
    auto p = output_;
    p += ".partial.csv";
    return p;
}

void csv_writer::write(const std::string& text) {
    if (file_ == nullptr)
        return;
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
        throw error(errc::io_error, temp_.string() + ": cannot write: " + std::strerror(errno));
}

void csv_writer::started(const std::vector<std::string>& headers, double, double) {
    file_ = std::fopen(temp_.c_str(), "wx");
    if (file_ == nullptr)
        throw error(errc::io_error, temp_.string() + ": cannot create: " + std::strerror(errno));
    std::string line = "time";
    for (const auto& h : headers)
        line.append(",").append(quoted_header(h));
    write(line + "\n");
}

void csv_writer::sample(double t, const std::vector<value>& values) {
    std::string line = format_real(t);
    for (const auto& v : values)
        line.append(",").append(csv_field(v));
    write(line + "\n");
}

void csv_writer::finished() {
    if (file_ == nullptr)
        return;
    const bool ok = std::fflush(file_) == 0;
    std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    if (!ok)
        std::filesystem::remove(temp_, ec);
    if (!ok)
        throw error(errc::io_error, temp_.string() + ": cannot write: " + std::strerror(errno));
    std::filesystem::rename(temp_, output_, ec);
    if (ec) {
        std::filesystem::remove(temp_, ec);
        throw error(errc::io_error, output_.string() + ": cannot create: " + ec.message());
    }
}

void csv_writer::failed(const failure_info& why) {
    if (file_ == nullptr)
        return; // failed before the first sample: no file at all
    std::string msg = why.message;
    for (char& c : msg)
        if (c == '\n' || c == '\r')
            c = ' ';
    try {
        write("# INCOMPLETE: " + why.instance + " " + why.function + " at t=" + format_real(why.time) + ": " +
              msg + "\n");
    } catch (const error&) {
        // keep going: the partial file is still better than nothing
    }
    std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    std::filesystem::rename(temp_, partial_path(), ec);
    if (ec)
        std::filesystem::remove(temp_, ec);
    else
        wrote_partial_ = true;
}

void memory_recorder::sample(double t, const std::vector<value>& values) {
    if (values.size() != headers_.size())
        throw std::invalid_argument("memory_recorder: a sample has " + std::to_string(values.size()) +
                                    " values for " + std::to_string(headers_.size()) + " headers");
    if (all_real_) {
        const bool reals = std::all_of(values.begin(), values.end(),
                                       [](const value& v) { return std::holds_alternative<double>(v); });
        if (reals) {
            for (const auto& v : values)
                reals_.push_back(std::get<double>(v));
            times_.push_back(t);
            return;
        }
        cells_.assign(reals_.begin(), reals_.end()); // from now on every value keeps its type
        reals_ = {};
        all_real_ = false;
    }
    cells_.insert(cells_.end(), values.begin(), values.end());
    times_.push_back(t);
}

std::vector<value> memory_recorder::row(std::size_t i) const {
    if (i >= times_.size())
        throw std::out_of_range("memory_recorder: no sample " + std::to_string(i));
    const std::size_t n = headers_.size();
    if (all_real_)
        return std::vector<value>(reals_.begin() + static_cast<std::ptrdiff_t>(i * n),
                                  reals_.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
    return std::vector<value>(cells_.begin() + static_cast<std::ptrdiff_t>(i * n),
                              cells_.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
}

std::vector<double> memory_recorder::column(const std::string& header) const {
    std::size_t k = 0;
    while (k < headers_.size() && headers_[k] != header)
        ++k;
    if (k == headers_.size())
        throw std::out_of_range("no column " + header);
    const std::size_t n = headers_.size();
    std::vector<double> out;
    out.reserve(times_.size());
    for (std::size_t row = 0; row < times_.size(); ++row) {
        if (all_real_) {
            out.push_back(reals_[row * n + k]);
            continue;
        }
        const value& v = cells_[row * n + k];
        if (const auto* d = std::get_if<double>(&v))
            out.push_back(*d);
        else if (const auto* i = std::get_if<int>(&v))
            out.push_back(*i);
        else if (const auto* b = std::get_if<bool>(&v))
            out.push_back(*b ? 1.0 : 0.0);
        else
            out.push_back(0.0);
    }
    return out;
}

} // namespace flm::master
