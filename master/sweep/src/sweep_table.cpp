// sweep.csv: header, rows, RI, and the checks of a row read back.
#include "flm/sweep/sweep_table.hpp"

#include <cmath>
#include <stdexcept>

#include "flm/master/number_format.hpp"
#include "flm/paper/csv.hpp"

namespace flm::sweep {

using study::run_status;

namespace {

// The metric columns' names, in order.
std::vector<std::string> metric_names() {
    return paper::split_csv_line(paper::metric_columns);
}

// What a metric column of an ok row may hold.
enum class rule { number, number_or_nan, number_or_empty };

rule rule_of(std::size_t metric) {
    switch (metric) {
    case 0:  // Tr_s
    case 1:  // Ts_s
    case 3:  // ess_rad
    case 7:  // vib_stable_s
    case 9:  // dist_resettle_s
    case 11: // dist_alpha_stable_s
        return rule::number_or_nan;
    case 5: // RI
        return rule::number_or_empty;
    default:
        return rule::number;
    }
}

std::optional<double> number(const std::string& text) {
    if (text.empty() || text.front() == ' ' || text.back() == ' ' || text.front() == '+')
        return std::nullopt;
    const auto x = master::parse_real(text);
    if (!x || !std::isfinite(*x))
        return std::nullopt;
    return x;
}

std::optional<run_status> status_of(const std::string& text) {
    for (const auto s : {run_status::ok, run_status::diverged, run_status::failed})
        if (text == study::to_string(s))
            return s;
    return std::nullopt;
}

std::string join(const std::vector<std::string>& fields) {
    std::string s;
    for (std::size_t i = 0; i < fields.size(); ++i)
        s.append(i ? "," : "").append(paper::csv_quote(fields[i]));
    return s;
}

} // namespace

std::string format_metric(double x) {
    if (x == 0.0)
        x = 0.0; // no "-0"
    return master::format_real(x);
}

std::string sweep_layout::header() const {
    std::string s = "run_index";
    for (const auto& c : value_columns)
        s.append(",").append(paper::csv_quote(c));
    s += ",status,";
    s += paper::metric_columns;
    return s;
}

std::string sweep_layout::column_name(std::size_t i) const {
    if (i == 0)
        return "run_index";
    if (i < status_column())
        return value_columns[i - 1];
    if (i == status_column())
        return "status";
    const auto names = metric_names();
    return i - first_metric_column() < names.size() ? names[i - first_metric_column()]
                                                    : "(beyond the header)";
}

std::string format_sweep_row(const sweep_row& row) {
    if (row.status == run_status::interrupted)
        throw std::invalid_argument("format_sweep_row: an interrupted run has no row");
    std::string s = std::to_string(row.run_index);
    for (const double v : row.values)
        s.append(",").append(format_metric(v));
    s.append(",").append(study::to_string(row.status)).append(",");
    if (row.status == run_status::ok && row.metrics)
        s += paper::format_metric_fields(*row.metrics, master::format_real);
    else
        s += std::string(paper::metric_column_count - 1, ',');
    return s;
}

std::optional<double> ri_against(std::optional<double> rmse_nominal, double rmse) {
    if (!rmse_nominal || !(*rmse_nominal > 0.0) || !std::isfinite(*rmse_nominal) || !std::isfinite(rmse) ||
        rmse < 0.0)
        return std::nullopt;
    return paper::robustness_index(*rmse_nominal, rmse);
}

std::optional<row_problem> check_row(const std::vector<std::string>& f, const row_rules& rules,
                                     checked_row& out) {
    const sweep_layout& layout = *rules.layout;
    if (f.size() != layout.field_count())
        return row_problem{"", std::to_string(f.size()) + " fields, the header has " +
                                   std::to_string(layout.field_count())};
    const auto index = number(f[0]);
    if (!index || *index != std::floor(*index) || *index < 0.0 || *index >= static_cast<double>(rules.runs))
        return row_problem{"run_index",
                           "'" + f[0] + "' is not a run of the sweep's " + std::to_string(rules.runs)};
    out.run_index = static_cast<std::size_t>(*index);
    if (!rules.holder.holds(out.run_index))
        return row_problem{"run_index", "run " + f[0] + " does not belong to shard " + rules.holder.str()};
    const auto values = rules.definition->column_values(out.run_index);
    for (std::size_t j = 0; j < values.size(); ++j) {
        const std::string expected = format_metric(values[j]);
        if (f[1 + j] != expected)
            return row_problem{layout.value_columns[j], "'" + f[1 + j] + "' is not the sweep's value " +
                                                            expected + " for run " + f[0]};
    }
    const auto status = status_of(f[layout.status_column()]);
    if (!status || (*status == run_status::failed && !rules.allow_failed))
        return row_problem{"status", "'" + f[layout.status_column()] + "' is not " +
                                         (rules.allow_failed ? "ok, diverged or failed" : "ok or diverged")};
    out.status = *status;
    const std::size_t m0 = layout.first_metric_column();
    const auto name = [&](std::size_t k) {
        return layout.column_name(m0 + k);
    };
    if (*status != run_status::ok) {
        for (std::size_t k = 0; k < paper::metric_column_count; ++k)
            if (!f[m0 + k].empty())
                return row_problem{name(k), "'" + f[m0 + k] + "' in a row whose status is " +
                                                f[layout.status_column()] + " (its metrics are empty)"};
    } else {
        const bool dist =
            !f[m0 + 8].empty() || !f[m0 + 9].empty() || !f[m0 + 10].empty() || !f[m0 + 11].empty();
        for (std::size_t k = 0; k < paper::metric_column_count; ++k) {
            const std::string& x = f[m0 + k];
            if (k >= 8 && k <= 11 && !dist)
                continue; // no disturbance: all four empty
            const rule r = rule_of(k);
            if ((r == rule::number_or_nan && x == "nan") || (r == rule::number_or_empty && x.empty()))
                continue;
            if (!number(x))
                return row_problem{name(k), (x.empty() ? std::string("empty") : "'" + x + "'") +
                                                (r == rule::number_or_nan ? " is neither a number nor nan"
                                                                          : " is not a number")};
        }
        out.rmse = number(f[layout.rmse_column()]);
    }
    out.fields = f;
    return std::nullopt;
}

std::string row_text_with_ri(const checked_row& row, const sweep_layout& layout,
                             std::optional<double> rmse_nominal) {
    std::vector<std::string> f = row.fields;
    const auto ri =
        row.status == run_status::ok && row.rmse ? ri_against(rmse_nominal, *row.rmse) : std::nullopt;
    f[layout.ri_column()] = ri ? format_metric(*ri) : "";
    return join(f);
}

} // namespace flm::sweep
