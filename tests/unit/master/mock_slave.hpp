#pragma once
// A slave whose behaviour is given by std::function members (libcosim's mock_slave idea), so the
// algorithm can be tested without any FMU. Every call is appended to a shared log.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/slave.hpp"

namespace flm::master::test {

/// Model description with Real variables given as {name, causality, dependencies}.
struct mock_var {
    std::string name;
    causality c;
    std::optional<std::vector<std::size_t>> deps; ///< outputs only: 1-based input indices (nullopt: all)
};

inline std::shared_ptr<model_description>
mock_description(const std::string& model, const std::vector<mock_var>& vars, bool variable_step = true) {
    auto md = std::make_shared<model_description>();
    md->model_name = model;
    md->guid = "{" + model + "}";
    md->co_simulation.model_identifier = model;
    md->co_simulation.can_handle_variable_communication_step_size = variable_step;
    for (std::size_t i = 0; i < vars.size(); ++i) {
        scalar_variable v;
        v.name = vars[i].name;
        v.vr = static_cast<value_reference>(100 + i);
        v.causality_ = vars[i].c;
        v.variability_ = vars[i].c == causality::parameter ? variability::fixed : variability::continuous;
        v.alias_of = i + 1;
        if (vars[i].c == causality::input || vars[i].c == causality::parameter)
            v.start = 0.0;
        md->variables.push_back(v);
        if (vars[i].c == causality::output)
            md->outputs.push_back({i + 1, vars[i].deps});
    }
    return md;
}

class mock_slave final : public slave {
public:
    mock_slave(std::string name, std::shared_ptr<model_description> md, std::vector<std::string>* log)
        : name_(std::move(name)), md_(std::move(md)), log_(log) {}

    /// Real values by variable name; behaviours may read and write them.
    std::map<std::string, double> values;
    std::function<void(mock_slave&, double t, double h)> on_step;
    /// Called before a get of `name` (e.g. to compute a feedthrough output).
    std::function<void(mock_slave&, const std::string& name)> on_get;
    std::vector<std::pair<double, double>> steps; ///< (t, h) of each do_step
    /// The step from this time on is refused as an FMU asking to stop (step_result::terminated).
    std::optional<double> ask_to_stop_at;

    const std::string& name() const override { return name_; }
    const model_description& description() const override { return *md_; }
    void setup_experiment(double, std::optional<double>, std::optional<double>) override { note("setup"); }
    void enter_initialization_mode() override { note("enter_init"); }
    void exit_initialization_mode() override { note("exit_init"); }
    step_result do_step(double t, double h) override {
        note("step");
        steps.emplace_back(t, h);
        if (ask_to_stop_at && t >= *ask_to_stop_at)
            return step_result::terminated;
        if (on_step)
            on_step(*this, t, h);
        return step_result::done;
    }
    void terminate() override { note("terminate"); }
    void get(std::span<const std::size_t> idx, std::span<value> out) override {
        for (std::size_t k = 0; k < idx.size(); ++k) {
            const auto& n = md_->variables.at(idx[k]).name;
            if (on_get)
                on_get(*this, n);
            if (md_->variables.at(idx[k]).number == number_type::float32)
                out[k] = static_cast<float>(values[n]); // an FMI 3.0 Float32
            else
                out[k] = values[n];
            note("get " + n + "=" + to_string(out[k]));
        }
    }
    void set(std::span<const std::size_t> idx, std::span<const value> in) override {
        for (std::size_t k = 0; k < idx.size(); ++k) {
            const auto& n = md_->variables.at(idx[k]).name;
            values[n] = std::get<double>(in[k]);
            note("set " + n + "=" + to_string(in[k]));
        }
    }

private:
    void note(const std::string& what) {
        if (log_ != nullptr)
            log_->push_back(name_ + " " + what);
    }
    std::string name_;
    std::shared_ptr<model_description> md_;
    std::vector<std::string>* log_;
};

} // namespace flm::master::test
