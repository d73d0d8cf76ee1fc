// sweep.csv: header, rows, RI, reading back, atomic writes.
#include "flm/sweep/sweep_table.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/paper/csv.hpp"

namespace flm::sweep {

using master::errc;
using master::error;

namespace {

std::string settled(const std::optional<double>& v) {
    return v ? format_metric(*v) : "nan";
}

std::string metric_fields(const paper::run_metrics& m) {
    std::string s;
    const auto add = [&s](const std::string& f) {
        if (!s.empty())
            s += ',';
        s += f;
    };
    add(settled(m.Tr_s));
    add(settled(m.Ts_s));
    add(format_metric(m.OS_pct));
    add(settled(m.ess_rad));
    add(format_metric(m.RMSE_rad));
    s += ',';
    s += m.RI ? format_metric(*m.RI) : "";
    add(format_metric(m.vib_p2p_rad));
    add(settled(m.vib_stable_s));
    if (m.dist) {
        add(format_metric(m.dist->max_deflection_rad));
        add(settled(m.dist->resettle_s));
        add(format_metric(m.dist->max_alpha_rad));
        add(settled(m.dist->alpha_stable_s));
    } else {
        s += ",,,,";
    }
    add(format_metric(m.V_peak_V));
    return s;
}

std::size_t metrics_count() {
    std::size_t n = 1;
    for (const char c : metrics_columns)
        n += c == ',' ? 1 : 0;
    return n;
}

} // namespace

std::string format_metric(double x) {
    if (x == 0.0)
        x = 0.0; // no "-0"
    return master::format_real(x);
}

std::string sweep_header(const std::vector<std::string>& value_columns) {
    std::string s = "run_index";
    for (const auto& c : value_columns)
        s.append(",").append(paper::csv_quote(c));
    s += ",";
    s += metrics_columns;
    return s;
}

std::string format_sweep_row(const sweep_row& row) {
    std::string s = std::to_string(row.run_index);
    for (const double v : row.values)
        s.append(",").append(format_metric(v));
    if (row.metrics)
        s.append(",").append(metric_fields(*row.metrics));
    else
        s += std::string(metrics_count(), ',');
    return s;
}

std::string ri_field(double rmse_nominal, double rmse) {
    try {
        return format_metric(paper::robustness_index(rmse_nominal, rmse));
    } catch (const std::invalid_argument&) {
        return "";
    }
}

void fill_ri(std::vector<sweep_row>& rows, std::optional<std::size_t> nominal) {
    const paper::run_metrics* nom = nullptr;
    if (nominal)
        for (const auto& r : rows)
            if (r.run_index == *nominal && r.metrics)
                nom = &*r.metrics;
    const double rmse_nom = nom ? nom->RMSE_rad : 0.0;
    for (auto& r : rows) {
        if (!r.metrics)
            continue;
        r.metrics->RI.reset();
        if (nom == nullptr)
            continue;
        try {
            r.metrics->RI = paper::robustness_index(rmse_nom, r.metrics->RMSE_rad);
        } catch (const std::invalid_argument&) {
            // nominal RMSE 0: RI undefined, left empty (ri_field does the same in merge)
        }
    }
}

sweep_text parse_sweep_csv(std::string_view text, const std::string& file) {
    sweep_text t;
    std::istringstream in{std::string(text)};
    std::string line;
    long n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.front() == '#')
            throw error(errc::bad_input_file, file + ":" + std::to_string(n) +
                                                  ": a '#' line: this is a partial result, not a sweep.csv");
        std::vector<std::string> fields;
        try {
            fields = paper::split_csv_line(line);
        } catch (const std::invalid_argument& e) {
            throw error(errc::bad_input_file, file + ":" + std::to_string(n) + ": " + e.what());
        }
        if (n == 1) {
            if (fields.empty() || fields.front() != "run_index")
                throw error(errc::bad_input_file, file + ":1: the header does not start with run_index");
            t.header = std::move(fields);
            continue;
        }
        if (fields.size() != t.header.size())
            throw error(errc::bad_input_file, file + ":" + std::to_string(n) + ": " +
                                                  std::to_string(fields.size()) + " fields, the header has " +
                                                  std::to_string(t.header.size()));
        t.rows.push_back(std::move(fields));
        t.lines.push_back(n);
    }
    if (n == 0)
        throw error(errc::bad_input_file, file + ": empty file");
    return t;
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
    std::filesystem::path tmp = file;
    tmp += ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw error(errc::io_error, tmp.string() + ": cannot write");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw error(errc::io_error, file.string() + ": cannot write (" + ec.message() + ")");
    }
}

std::string read_whole_file(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw error(errc::bad_input_file, file.string() + ": cannot read");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace flm::sweep
