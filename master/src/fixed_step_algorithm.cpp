#include "flm/master/fixed_step_algorithm.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

namespace {
bool same(const value& a, const value& b) {
    if (a.index() != b.index())
        return false;
    if (const auto* x = std::get_if<double>(&a)) {
        const double y = std::get<double>(b);
        return *x == y || (std::isnan(*x) && std::isnan(y));
    }
    return a == b;
}
} // namespace

double step_plan::time_at(long long k) const {
    if (rate > 0)
        return start + static_cast<double>(k) / static_cast<double>(rate);
    return start + static_cast<double>(k) * h;
}

step_plan plan_steps(const experiment& ex, bool all_variable_step, const std::string& fixed_step_fmu) {
    auto bad = [](const std::string& why) {
        throw error(errc::bad_scenario, why);
    };
    if (!std::isfinite(ex.start_time) || !std::isfinite(ex.stop_time))
        bad("start and stop time must be finite");
    if (!(ex.step_size > 0) || !std::isfinite(ex.step_size))
        bad("the step size must be positive, not " + format_real(ex.step_size));
    if (!(ex.stop_time > ex.start_time))
        bad("the stop time " + format_real(ex.stop_time) + " must be after the start time " +
            format_real(ex.start_time));
    step_plan p;
    p.start = ex.start_time;
    p.h = ex.step_size;
    const double inv = 1.0 / p.h;
    if (inv >= 1.0 && inv < 9e15 && std::fabs(inv - std::round(inv)) <= 1e-9 * inv)
        p.rate = std::llround(inv);
    const double ratio = (ex.stop_time - ex.start_time) / p.h;
    if (ratio > 1e12)
        bad("(stop - start) / step size = " + format_real(ratio) + " steps is too many");
    const double nearest = std::round(ratio);
    if (std::fabs(ratio - nearest) <= 1e-9 * std::max(1.0, ratio)) {
        p.full_steps = std::llround(nearest);
    } else {
        p.full_steps = static_cast<long long>(std::floor(ratio));
        if (!all_variable_step)
            bad("the stop time " + format_real(ex.stop_time) + " is not a whole number of steps of " +
                format_real(p.h) + " from " + format_real(ex.start_time) + ", and FMU '" + fixed_step_fmu +
                "' cannot shorten the last step (canHandleVariableCommunicationStepSize=false)");
        p.last_step = ex.stop_time - p.time_at(p.full_steps);
    }
    if (ex.output_interval) {
        const double m = *ex.output_interval / p.h;
        const double mr = std::round(m);
        if (!(mr >= 1) || std::fabs(m - mr) > 1e-9 * std::max(1.0, m))
            bad("the output interval " + format_real(*ex.output_interval) +
                " must be a whole multiple of the step size " + format_real(p.h));
        p.output_every = std::llround(mr);
    }
    return p;
}

fixed_step_algorithm::fixed_step_algorithm(const system_structure& sys, std::vector<slave*> slaves,
                                           experiment ex)
    : sys_(sys), slaves_(std::move(slaves)), ex_(ex) {
    FLM_INPUT_CHECK(slaves_.size() == sys_.instances().size());
    bool all_variable = true;
    std::string fixed;
    for (const auto& inst : sys_.instances())
        if (!inst.description->co_simulation.can_handle_variable_communication_step_size && all_variable) {
            all_variable = false;
            fixed = inst.name;
        }
    plan_ = plan_steps(ex_, all_variable, fixed);
    order_ = ex_.jacobi ? sys_.jacobi_order() : sys_.gauss_seidel_order();
    last_read_.resize(sys_.connections().size());
    // Resolved once here, so that a transfer sweep does no lookups and allocates nothing. order_ is cut
    // into runs of consecutive gets and of consecutive sets; within a run the ops of one instance become
    // one batch, i.e. one get/set call (one fmi2GetReal/fmi2SetReal for Reals). Regrouping inside a run
    // keeps the order's meaning: a run of gets contains no set that one of its reads could depend on,
    // and a run of sets only writes values read before it. Each output read has a slot in read_; the
    // slots of one get batch are contiguous, so the batch reads straight into them.
    const auto& conns = sys_.connections();
    auto instance_of = [&](const transfer_op& op) {
        return op.kind == transfer_op::get ? op.var.instance : conns[op.connection].target.instance;
    };
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> slot_of;
    std::unordered_map<std::size_t, std::size_t> batch_of; // instance -> its batch in the current run
    std::vector<std::size_t> batch_instance;               // instance of each batch of the current run
    for (std::size_t run = 0; run < order_.size();) {
        std::size_t end = run;
        while (end < order_.size() && order_[end].kind == order_[run].kind)
            ++end;
        // One batch per instance, in order of the instance's first op in the run: one pass over the run
        // (a hash lookup per op), so that a run of n ops costs O(n), not O(n^2).
        const bool is_get = order_[run].kind == transfer_op::get;
        const std::size_t first_batch = batches_.size();
        batch_of.clear();
        batch_instance.clear();
        for (std::size_t k = run; k < end; ++k) {
            const auto& op = order_[k];
            const std::size_t inst = instance_of(op);
            const auto [it, fresh_batch] = batch_of.emplace(inst, batches_.size());
            if (fresh_batch) {
                transfer_batch nb;
                nb.target = slaves_[inst];
                nb.is_get = is_get;
                batches_.push_back(std::move(nb));
                batch_instance.push_back(inst);
            }
            transfer_batch& b = batches_[it->second];
            if (is_get) {
                b.variables.push_back(op.var.variable);
                continue;
            }
            const auto& c = conns[op.connection];
            const auto found = slot_of.find({c.source.instance, c.source.variable});
            FLM_INPUT_CHECK(found != slot_of.end()); // both orders read a source before setting from it
            if (!c.transform.is_identity())
                b.transforms.push_back({b.variables.size(), &c.transform});
            b.variables.push_back(c.target.variable);
            b.slots.push_back(found->second);
            b.connections.push_back(op.connection);
        }
        for (std::size_t bi = first_batch; bi < batches_.size(); ++bi) {
            auto& b = batches_[bi];
            if (is_get) { // the slots of one get batch are contiguous, so it reads straight into them
                b.first_slot = slot_of.size();
                for (std::size_t v : b.variables) {
                    const bool fresh =
                        slot_of.emplace(std::make_pair(batch_instance[bi - first_batch], v), slot_of.size())
                            .second;
                    FLM_INPUT_CHECK(fresh); // both orders read each connected output once
                }
            }
            b.values.resize(b.slots.size());
        }
        run = end;
    }
    read_.resize(slot_of.size());
}

void fixed_step_algorithm::transfer(double t, bool track_inputs) {
    for (auto& b : batches_) {
        if (b.is_get) {
            b.target->get(b.variables, std::span<value>(read_).subspan(b.first_slot, b.variables.size()));
            continue;
        }
        for (std::size_t m = 0; m < b.slots.size(); ++m) {
            const value& v = read_[b.slots[m]];
            // The common case, without the variant's visitation; a NaN or Inf is not passed on.
            if (const auto* d = std::get_if<double>(&v)) {
                if (!std::isfinite(*d)) [[unlikely]]
                    nonfinite(sys_.connections()[b.connections[m]].source, *d, t);
                b.values[m] = *d;
            } else {
                if (const auto* f = std::get_if<float>(&v); f != nullptr && !std::isfinite(*f)) [[unlikely]]
                    nonfinite(sys_.connections()[b.connections[m]].source, *f, t); // an FMI 3.0 Float32
                b.values[m] = v;
            }
        }
        for (const auto& [m, transform] :
             b.transforms) { // SSP transformations, unit conversions; usually none
            b.values[m] = transform->apply(b.values[m]);
            if (const auto* d = std::get_if<double>(&b.values[m]); d != nullptr && !std::isfinite(*d))
                [[unlikely]]
                nonfinite(sys_.connections()[b.connections[m]].target, *d, t,
                          access::set); // e.g. a huge factor
        }
        b.target->set(b.variables, b.values);
        if (track_inputs)
            for (std::size_t m = 0; m < b.connections.size(); ++m)
                last_read_[b.connections[m]] = b.values[m];
    }
}

void fixed_step_algorithm::set_recorded(std::vector<recorded_variable> vars) {
    recorded_ = std::move(vars);
    record_indices_.clear();
    for (const auto& r : recorded_)
        record_indices_.push_back(r.var.variable);
    sample_.assign(recorded_.size(), value{});
}

void fixed_step_algorithm::record(double t) {
    if (observers_.empty())
        return;
    // sample_ and record_indices_ are sized by set_recorded: no allocation per sample. Consecutive
    // columns of one instance are read in one call.
    for (std::size_t k = 0; k < recorded_.size();) {
        std::size_t end = k + 1;
        while (end < recorded_.size() && recorded_[end].var.instance == recorded_[k].var.instance)
            ++end;
        slaves_[recorded_[k].var.instance]->get(
            std::span<const std::size_t>(record_indices_).subspan(k, end - k),
            std::span<value>(sample_).subspan(k, end - k));
        k = end;
    }
    for (std::size_t k = 0; k < sample_.size(); ++k) {
        if (const auto* d = std::get_if<double>(&sample_[k])) {
            if (!std::isfinite(*d)) [[unlikely]]
                nonfinite(recorded_[k].var, *d, t);
        } else if (const auto* f = std::get_if<float>(&sample_[k]); f != nullptr && !std::isfinite(*f))
            [[unlikely]] {
            nonfinite(recorded_[k].var, *f, t); // an FMI 3.0 Float32
        }
    }
    for (auto* o : observers_)
        o->sample(t, sample_);
}

void fixed_step_algorithm::nonfinite(const variable_ref& source, double v, double t, access how) {
    const std::string name = sys_.name_of(source);
    if (!ex_.allow_nonfinite) {
        // Named as the call that returned it (or would have passed it on), in the FMU's standard.
        const bool fmi3 = sys_.instances()[source.instance].description->is_fmi3();
        const bool f32 = sys_.variable(source).number == number_type::float32;
        const char* function = !fmi3 ? (how == access::get ? "fmi2GetReal" : "fmi2SetReal")
                               : f32 ? (how == access::get ? "fmi3GetFloat32" : "fmi3SetFloat32")
                                     : (how == access::get ? "fmi3GetFloat64" : "fmi3SetFloat64");
        throw nonfinite_error(sys_.instances()[source.instance].name, function, name, t, v);
    }
    if (told_nonfinite_)
        return;
    told_nonfinite_ = true;
    if (notice_)
        notice_("warning: " + name + " = " + format_real(v) + " at t=" + format_real(t) +
                ": a non-finite value; going on as allowed (later non-finite values are not reported)");
}

void fixed_step_algorithm::check_deadline(double t) {
    if (ex_.timeout && std::chrono::steady_clock::now() - began_ > *ex_.timeout)
        throw fmu_error(errc::timeout, "flm-cosim", "timeout", t,
                        "wall-clock limit of " + format_real(ex_.timeout->count()) + " s exceeded");
    if (const int sig = interruption::requested(); sig != 0) [[unlikely]]
        throw interrupted_error(sig, t);
}

void fixed_step_algorithm::run() {
    began_ = std::chrono::steady_clock::now();
    ended_.reset();
    told_nonfinite_ = false;
    const double t0 = ex_.start_time;
    // --- Initialisation: nothing is reported to observers if this fails.
    check_deadline(t0);
    for (const auto& p : sys_.parameters()) {
        const std::size_t idx = p.target.variable;
        slaves_[p.target.instance]->set({&idx, 1}, {&p.v, 1});
    }
    for (auto* s : slaves_)
        s->setup_experiment(t0, ex_.stop_time, ex_.tolerance);
    for (auto* s : slaves_)
        s->enter_initialization_mode();
    if (external_)
        external_(t0, true);
    constexpr int max_sweeps = 10;
    bool converged = sys_.connections().empty();
    std::string still_changing;
    for (int sweep = 0; sweep < max_sweeps && !converged; ++sweep) {
        const auto before = last_read_;
        transfer(t0, true);
        if (sweep > 0) {
            converged = true;
            for (std::size_t k = 0; k < before.size() && converged; ++k)
                if (!same(before[k], last_read_[k])) {
                    converged = false;
                    still_changing = sys_.name_of(sys_.connections()[k].target) + " (from " +
                                     to_string(before[k]) + " to " + to_string(last_read_[k]) + ")";
                }
        }
    }
    if (!converged)
        throw error(errc::model_error, "initialisation did not converge in " + std::to_string(max_sweeps) +
                                           " sweeps: " + still_changing + " still changes");
    check_deadline(t0);
    for (auto* s : slaves_)
        s->exit_initialization_mode();

    // --- Stepping: observers see the whole run, or failed().
    std::vector<std::string> headers;
    for (const auto& r : recorded_)
        headers.push_back(r.header);
    for (auto* o : observers_)
        o->started(headers, t0, ex_.stop_time);
    double t = t0;
    try {
        record(t0);
        const long long n = plan_.full_steps + (plan_.last_step > 0 ? 1 : 0);
        check_deadline(t0);
        for (long long k = 0; k < n && !ended_; ++k) {
            t = plan_.time_at(k);
            const bool last = k + 1 == n;
            const double h = (k < plan_.full_steps) ? plan_.h : plan_.last_step;
            for (auto* s : slaves_)
                if (s->do_step(t, h) == step_result::terminated) {
                    ended_ = early_end{s->name(), t};
                    break;
                }
            if (ended_)
                break;
            const double t_next = (k < plan_.full_steps) ? plan_.time_at(k + 1) : ex_.stop_time;
            t = t_next;
            if (external_)
                external_(t_next, false);
            transfer(t_next, false);
            if (last || (k + 1) % plan_.output_every == 0)
                record(t_next);
            check_deadline(t_next);
        }
        if (ended_ && notice_)
            notice_("notice: " + ended_->instance +
                    " asked to stop the simulation at t=" + format_real(ended_->time) +
                    " (fmi2DoStep returned fmi2Discard with fmi2Terminated = true); the run ends there");
        for (auto* s : slaves_)
            s->terminate();
    } catch (const fmu_error& e) {
        failure_info why{e.instance(), e.function(), e.time(), e.detail()};
        if (const auto* nf = dynamic_cast<const nonfinite_error*>(&e))
            why.variable = nf->variable();
        for (auto* o : observers_)
            o->failed(why);
        throw;
    } catch (const interrupted_error& e) {
        failure_info why{"", "", e.time(), e.what()};
        why.signal = e.signal();
        for (auto* o : observers_)
            o->failed(why);
        throw;
    } catch (const std::exception& e) {
        for (auto* o : observers_)
            o->failed({"flm-cosim", "master", t, e.what()});
        throw;
    }
    for (auto* o : observers_)
        o->finished();
}

} // namespace flm::master
