// The paper's run list.
#include "flm/paper/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace flm::paper {
namespace {

constexpr double paper_lengths[] = {0.50, 0.75, 1.00};

long cm(double L_m) {
    return std::lround(L_m * 100.0);
}

} // namespace

const std::vector<std::string>& paper_controllers() {
    static const std::vector<std::string> names{"LQR", "PD-Hinf", "Hinf-designed", "PD"};
    return names;
}

std::string controller_fmu_of(std::string_view controller) {
    if (controller == "LQR")
        return "flm_lqr";
    if (controller == "PD-Hinf")
        return "flm_pd_hinf";
    if (controller == "Hinf-designed")
        return "flm_hinf_designed";
    if (controller == "PD")
        return "flm_pd";
    throw std::invalid_argument("unknown controller '" + std::string(controller) +
                                "' (expected LQR, PD-Hinf, Hinf-designed or PD)");
}

std::string length_tag(double L_m) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "L%03ld", cm(L_m));
    return buf;
}

std::string make_run_id(std::string_view controller, double L_m, bool disturbance) {
    return std::string(controller) + "_" + length_tag(L_m) + (disturbance ? "_dist" : "_nodist");
}

std::vector<paper_run> paper_runs() {
    std::vector<paper_run> runs;
    for (const auto& c : paper_controllers())
        for (const double L : paper_lengths)
            for (const bool dist : {false, true})
                runs.push_back({make_run_id(c, L, dist), c, controller_fmu_of(c), L, length_tag(L), dist});
    return runs;
}

std::vector<paper_run> select_runs(const std::vector<paper_run>& runs,
                                   const std::vector<std::string>& controllers,
                                   const std::vector<double>& lengths) {
    for (const auto& c : controllers)
        (void)controller_fmu_of(c); // throws for an unknown name
    for (const double L : lengths)
        if (!std::isfinite(L) || std::none_of(std::begin(paper_lengths), std::end(paper_lengths),
                                              [&](double p) { return cm(p) == cm(L); }))
            throw std::invalid_argument("length " + std::to_string(L) +
                                        " m is not one of the paper's 0.50, 0.75, 1.00");
    std::vector<paper_run> out;
    for (const auto& r : runs) {
        const bool c_ok = controllers.empty() || std::find(controllers.begin(), controllers.end(),
                                                           r.controller) != controllers.end();
        const bool L_ok = lengths.empty() || std::any_of(lengths.begin(), lengths.end(),
                                                         [&](double L) { return cm(L) == cm(r.L_m); });
        if (c_ok && L_ok)
            out.push_back(r);
    }
    return out;
}

} // namespace flm::paper
