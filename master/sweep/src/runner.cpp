// One sweep run with the master's own layers (slaves, fixed_step_algorithm, memory_recorder, csv_writer).
#include "flm/sweep/runner.hpp"

#include <cmath>
#include <exception>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"
#include "flm/sweep/sweep_definition.hpp"

namespace flm::sweep {

using namespace flm::master;

std::string signal_names::str() const {
    std::string s;
    for (std::size_t i = 0; i < roles.size(); ++i)
        s += (i ? "," : "") + roles[i] + "=" + variables[i];
    return s;
}

signal_names parse_signals(std::string_view text) {
    signal_names out;
    for (const auto& item : split_names(text)) {
        if (item.empty())
            continue;
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw error(errc::usage, "--signals '" + item + "': expected ROLE=instance.variable");
        const std::string role = item.substr(0, eq);
        const std::string var = item.substr(eq + 1);
        std::size_t k = 0;
        while (k < out.roles.size() && out.roles[k] != role)
            ++k;
        if (k == out.roles.size())
            throw error(errc::usage, "--signals: unknown role '" + role + "' (roles: r, theta, alpha, V_m)");
        const auto dot = var.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == var.size())
            throw error(errc::usage, "--signals " + role + ": '" + var + "' is not instance.variable");
        out.variables[k] = var;
    }
    return out;
}

value typed_value(const system_structure& sys, const variable_id& id, double x) {
    const auto& v = sys.variable(sys.resolve(id));
    if (v.type == var_type::real)
        return x;
    if (v.type == var_type::integer) {
        if (x != std::floor(x) || std::abs(x) > 2147483647.0)
            throw error(errc::usage,
                        id.str() + " is an Integer: the value " + format_real(x) + " is not whole");
        return static_cast<int>(x);
    }
    throw error(errc::usage, id.str() + ": only Real and Integer variables can be varied");
}

namespace {

double read_real(slave& s, std::size_t variable) {
    const std::size_t idx[] = {variable};
    value out[1];
    s.get(idx, out);
    if (const auto* d = std::get_if<double>(&out[0]))
        return *d;
    if (const auto* i = std::get_if<int>(&out[0]))
        return *i;
    throw error(errc::model_error, s.name() + ": the disturbance variable is not a number");
}

sweep_row run_point(const sweep_system& base, const run_request& request, const run_options& options) {
    sweep_row row;
    row.run_index = request.run_index;
    row.values = request.values;
    system_structure sys = base.structure; // this run's copy: the varied values on top of the file's
    for (std::size_t i = 0; i < request.targets.size(); ++i)
        sys.set_parameter(request.targets[i], typed_value(sys, request.targets[i], request.values[i]));

    std::vector<std::unique_ptr<slave>> slaves;
    std::vector<slave*> raw;
    for (std::size_t i = 0; i < sys.instances().size(); ++i) {
        slaves.push_back(make_fmu_slave(base.fmus[i], sys.instances()[i].name, options.slave));
        raw.push_back(slaves.back().get());
    }
    fixed_step_algorithm algo(sys, raw, options.ex);
    static const char* const headers[] = {"r", "theta", "alpha", "V_m"};
    std::vector<recorded_variable> rec;
    for (std::size_t k = 0; k < 4; ++k)
        rec.push_back({base.signals[k], headers[k]});
    algo.set_recorded(rec);
    memory_recorder mem;
    algo.add_observer(&mem);
    std::optional<csv_writer> series;
    if (options.series_file) {
        series.emplace(*options.series_file);
        algo.add_observer(&*series);
    }
    algo.run();

    std::optional<double> t_d;
    if (base.disturbance) {
        const auto& [angle, time] = *base.disturbance;
        if (read_real(*slaves[angle.instance], angle.variable) != 0.0)
            t_d = read_real(*slaves[time.instance], time.variable);
    }
    const auto t = mem.times();
    const auto r = mem.column("r");
    const auto theta = mem.column("theta");
    const auto alpha = mem.column("alpha");
    const auto V_m = mem.column("V_m");
    try {
        row.metrics = paper::compute_run_metrics({"run_" + std::to_string(request.run_index), "sweep", 1.0},
                                                 {t, r, theta, alpha, V_m}, t_d, options.alpha_threshold);
    } catch (const std::invalid_argument& e) {
        throw error(errc::model_error, std::string("metrics: ") + e.what());
    }
    return row;
}

} // namespace

sweep_row execute_run(const sweep_system& base, const run_request& request, const run_options& options) {
    try {
        return run_point(base, request, options);
    } catch (const std::exception& e) {
        sweep_row row;
        row.run_index = request.run_index;
        row.values = request.values;
        row.failure = e.what();
        if (row.failure.empty())
            row.failure = "failed";
        return row;
    }
}

} // namespace flm::sweep
