#include <stdexcept>
#include <string>

#include "builtin_models.hpp"
#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/input_csv.hpp"
#include "flm/master/slave.hpp"
#include "scratch.hpp"

namespace flm::fuzz {

namespace {

// A slave that only checks what input_schedule::apply hands it.
class recording_slave final : public master::slave {
public:
    explicit recording_slave(std::shared_ptr<const master::model_description> md) : md_(std::move(md)) {}
    const std::string& name() const override { return name_; }
    const master::model_description& description() const override { return *md_; }
    void setup_experiment(double, std::optional<double>, std::optional<double>) override {}
    void enter_initialization_mode() override {}
    void exit_initialization_mode() override {}
    master::step_result do_step(double, double) override { return master::step_result::done; }
    void terminate() override {}
    void get(std::span<const std::size_t>, std::span<master::value>) override {}
    void set(std::span<const std::size_t> indices, std::span<const master::value> values) override {
        if (indices.size() != values.size())
            throw std::logic_error("set: " + std::to_string(indices.size()) + " indices, " +
                                   std::to_string(values.size()) + " values");
        for (const auto i : indices)
            if (i >= md_->variables.size() || md_->variables[i].causality_ != master::causality::input)
                throw std::logic_error("set: index " + std::to_string(i) + " is not an input");
        ++sets;
    }
    std::size_t sets = 0;

private:
    std::string name_ = "fuzz";
    std::shared_ptr<const master::model_description> md_;
};

} // namespace

void input_csv(bytes data) {
    auto& s = scratch::get();
    const auto file = s.write("input.csv", data);
    try {
        const auto table = master::read_input_csv(file);
        if (table.times.size() != table.cells.size() || table.times.size() != table.lines.size())
            throw std::logic_error("input_table: rows of different lengths");
        const auto md = builtin_model("controller");
        master::input_schedule schedule(table, *md);
        recording_slave slave(md);
        schedule.apply(slave, -1e300);
        for (const double t : table.times) {
            schedule.apply(slave, t);
            schedule.apply(slave, t + 1e-3);
        }
    } catch (const master::error&) {
        // a clean rejection
    }
    s.check_clean();
}

} // namespace flm::fuzz
