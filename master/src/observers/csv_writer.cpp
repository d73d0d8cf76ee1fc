#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"

namespace flm::master {

std::size_t csv_field_size(const value& v) noexcept {
    if (const auto* s = std::get_if<std::string>(&v))
        return 2 * s->size() + 2;
    if (const auto* b = std::get_if<binary_value>(&v))
        return 2 * b->size();
    return max_real_chars;
}

char* csv_field_to(char* out, const value& v) noexcept {
    switch (v.index()) {
    case 0:
        return format_real_to(out, *std::get_if<double>(&v));
    case 1:
        return std::to_chars(out, out + max_real_chars, *std::get_if<int>(&v)).ptr;
    case 2:
        *out++ = *std::get_if<bool>(&v) ? '1' : '0';
        return out;
    case 4: // FMI 3.0 Float32: the shortest text that reads back as the same float
        return format_float32_to(out, *std::get_if<float>(&v));
    case 5:
        return std::to_chars(out, out + max_real_chars, *std::get_if<std::int64_t>(&v)).ptr;
    case 6:
        return std::to_chars(out, out + max_real_chars, *std::get_if<std::uint64_t>(&v)).ptr;
    case 7: // FMI 3.0 Binary: lowercase hexadecimal, no prefix, no quotes (no bytes: an empty field)
        return format_hex_to(out, *std::get_if<binary_value>(&v));
    case 3:
    default: {
        *out++ = '"';
        for (char c : *std::get_if<std::string>(&v)) {
            if (c == '"')
                *out++ = '"';
            *out++ = c;
        }
        *out++ = '"';
        return out;
    }
    }
}

std::string csv_field(const value& v) {
    std::string out(csv_field_size(v), '\0');
    out.resize(static_cast<std::size_t>(csv_field_to(out.data(), v) - out.data()));
    return out;
}

std::string failure_info::reason() const {
    if (instance.empty())
        return message;
    return instance + " " + function + " at t=" + format_real(time) + ": " + message;
}

namespace {

constexpr std::size_t buffer_bytes = 1 << 16; // one write(2) per 64 KiB

std::string quoted_header(const std::string& h) {
    if (h.find_first_of(",\"\n\r") == std::string::npos)
        return h;
    return csv_field(value(h));
}

} // namespace

csv_writer::csv_writer(std::filesystem::path output) : target_(std::move(output)) {}

csv_writer::csv_writer(output_target target) : target_(std::move(target)) {}

csv_writer::~csv_writer() = default; // an unfinished output_file removes its temporary

std::filesystem::path csv_writer::partial_path() const {
    return target_.is_stream() ? target_.path() : target_.partial_file();
}

void csv_writer::flush() {
    if (used_ > 0 && file_)
        file_->write(std::string_view(buffer_.data(), used_));
    used_ = 0;
}

void csv_writer::started(const std::vector<std::string>& headers, double, double) {
    file_.emplace(target_);
    buffer_.resize(buffer_bytes);
    used_ = 0;
    std::string line = "time";
    for (const auto& h : headers)
        line.append(",").append(quoted_header(h));
    line += '\n';
    flush();
    file_->write(line);
}

void csv_writer::sample(double t, const std::vector<value>& values) {
    if (!file_)
        return;
    std::size_t need = max_real_chars + 1; // time and the newline
    for (const auto& v : values)
        need += csv_field_size(v) + 1;
    if (buffer_.size() - used_ < need) {
        flush();
        if (buffer_.size() < need)
            buffer_.resize(need);
    }
    char* const begin = buffer_.data();
    char* p = format_real_to(begin + used_, t);
    for (const auto& v : values) {
        *p++ = ',';
        p = csv_field_to(p, v);
    }
    *p++ = '\n';
    used_ = static_cast<std::size_t>(p - begin);
}

void csv_writer::finished() {
    if (!file_)
        return;
    try {
        flush();
        file_->commit();
    } catch (...) {
        file_.reset(); // removes the temporary; the target stays as it was
        throw;
    }
    file_.reset();
}

void csv_writer::failed(const failure_info& why) {
    if (!file_)
        return; // failed before the first sample: no file at all
    try {
        flush();
    } catch (const error&) {
        // keep going: the rows written so far are still better than nothing
    }
    wrote_partial_ = file_->commit_partial(why.reason()).has_value();
    file_.reset();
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
        else if (const auto* f = std::get_if<float>(&v))
            out.push_back(*f);
        else if (const auto* s = std::get_if<std::int64_t>(&v))
            out.push_back(static_cast<double>(*s));
        else if (const auto* u = std::get_if<std::uint64_t>(&v))
            out.push_back(static_cast<double>(*u));
        else
            out.push_back(0.0);
    }
    return out;
}

} // namespace flm::master
