#include <cerrno>
#include <cstring>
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

std::vector<double> memory_recorder::column(const std::string& header) const {
    std::size_t k = 0;
    while (k < headers_.size() && headers_[k] != header)
        ++k;
    if (k == headers_.size())
        throw std::out_of_range("no column " + header);
    std::vector<double> out;
    for (const auto& row : rows_) {
        const value& v = row[k];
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
