// The metric fields of a run, written once for metrics.csv (%.6g) and sweep.csv (shortest round trip).
#include <cstdio>
#include <string>

#include "flm/paper/csv.hpp"
#include "flm/paper/metrics.hpp"

namespace flm::paper {

static_assert(metrics_csv_header.ends_with(metric_columns), "metrics.csv ends with the metric columns");

std::string six_digits(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string format_metric_fields(const run_metrics& m, std::string (*number)(double)) {
    const auto num = [number](double v) {
        return number(v == 0.0 ? 0.0 : v); // no "-0"
    };
    const auto settled = [&num](const std::optional<double>& v) { // not settled -> "nan"
        return v ? num(*v) : std::string("nan");
    };
    std::string s = settled(m.Tr_s);
    const auto add = [&s](const std::string& field) {
        s += ',';
        s += field;
    };
    add(settled(m.Ts_s));
    add(num(m.OS_pct));
    add(settled(m.ess_rad));
    add(num(m.RMSE_rad));
    add(m.RI ? num(*m.RI) : "");
    add(num(m.vib_p2p_rad));
    add(settled(m.vib_stable_s));
    if (m.dist) {
        add(num(m.dist->max_deflection_rad));
        add(settled(m.dist->resettle_s));
        add(num(m.dist->max_alpha_rad));
        add(settled(m.dist->alpha_stable_s));
    } else {
        s += ",,,,";
    }
    add(num(m.V_peak_V));
    return s;
}

std::string format_metrics_row(const run_metrics& m) {
    char L[32];
    std::snprintf(L, sizeof L, "%.2f", m.L_m);
    return csv_quote(m.run_id) + ',' + csv_quote(m.controller) + ',' + L + ',' + (m.disturbance ? "1" : "0") +
           ',' + format_metric_fields(m, six_digits);
}

} // namespace flm::paper
