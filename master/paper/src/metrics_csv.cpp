// One metrics.csv row (format fixed by the paper issue: %.6g, nan, empty).
#include <cstdio>
#include <string>

#include "flm/paper/csv.hpp"
#include "flm/paper/metrics.hpp"

namespace flm::paper {
namespace {

std::string number(double v) {
    if (v == 0.0) {
        v = 0.0; // no "-0"
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Not settled -> "nan".
std::string settled(const std::optional<double>& v) {
    return v ? number(*v) : "nan";
}

} // namespace

std::string format_metrics_row(const run_metrics& m) {
    char L[32];
    std::snprintf(L, sizeof L, "%.2f", m.L_m);
    std::string row =
        csv_quote(m.run_id) + ',' + csv_quote(m.controller) + ',' + L + ',' + (m.disturbance ? "1" : "0");
    const auto add = [&row](const std::string& field) {
        row += ',';
        row += field;
    };
    add(settled(m.Tr_s));
    add(settled(m.Ts_s));
    add(number(m.OS_pct));
    add(settled(m.ess_rad));
    add(number(m.RMSE_rad));
    add(m.RI ? number(*m.RI) : "");
    add(number(m.vib_p2p_rad));
    add(settled(m.vib_stable_s));
    if (m.dist) {
        add(number(m.dist->max_deflection_rad));
        add(settled(m.dist->resettle_s));
        add(number(m.dist->max_alpha_rad));
        add(settled(m.dist->alpha_stable_s));
    } else {
        row += ",,,,";
    }
    add(number(m.V_peak_V));
    return row;
}

} // namespace flm::paper
