// `flm-cosim info SYSTEM.ssd|.ssp`: the system as the master would run it, and the step it would use
// and from where. Reads model descriptions only: no FMU code runs.

#include <iostream>
#include <map>

#include "flm/cli/common.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/isolated_slave.hpp"
#include "flm/master/number_format.hpp"

namespace flm::cosim_app {

using namespace flm::master;

void print_system_info(const std::filesystem::path& file, std::ostream& out) {
    const system_file sf = read_system_file(file);
    std::map<std::filesystem::path, std::shared_ptr<const model_description>> described;
    std::vector<std::string> notices = sf.notices;
    const system_structure sys = build_system(
        sf,
        [&](const std::filesystem::path& p) {
            auto& md = described[p];
            if (!md)
                md = read_fmu_description(p);
            return md;
        },
        &notices);
    for (const auto& n : notices)
        std::cerr << n << "\n";
    auto line = [&](const std::string& key, const std::string& v) {
        std::string k = key;
        k.resize(40, ' ');
        out << "  " << k << v << "\n";
    };
    auto opt = [](const std::optional<double>& x) {
        return x ? format_real(*x) : std::string("-");
    };
    out << "system\n";
    line("file", file.string());
    line("name", sf.name);
    line("components", std::to_string(sf.components.size()));
    line("nested systems", std::to_string(sf.systems.size() - 1));
    line("connections", std::to_string(sys.connections().size()));
    line("parameters", std::to_string(sys.parameters().size()));
    out << "default experiment\n";
    line("startTime", opt(sf.start_time));
    line("stopTime", opt(sf.stop_time));
    try {
        const auto step = choose_step_and_source(parsed_args{}, sf, sys);
        line("stepSize", format_real(step.step_size) + " (from " + step.source + ")");
    } catch (const error& e) {
        line("stepSize", std::string("none: ") + e.what());
    }
    out << "components (" << sf.components.size() << ")\n";
    for (std::size_t i = 0; i < sf.components.size(); ++i)
        line(sf.components[i].name,
             sys.instances()[i].description->model_name + " (" + sf.components[i].display + ")");
    out << "connections (" << sys.connections().size() << ")\n";
    for (const auto& c : sys.connections())
        out << "  " << sys.name_of(c.source) << " -> " << sys.name_of(c.target)
            << (c.transform.is_identity() ? "" : "  [" + c.transform.describe() + "]") << "\n";
}

} // namespace flm::cosim_app
