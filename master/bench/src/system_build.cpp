#include "flm/bench/system_build.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/ssp_reader.hpp"

namespace flm::bench {

namespace fs = std::filesystem;

namespace {

void write_chain(const fs::path& ssd, std::size_t n) {
    std::ofstream out(ssd);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
           "<ssd:SystemStructureDescription version=\"1.0\" name=\"chain\" "
           "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "
           "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\">\n"
           "<ssd:System name=\"chain\"><ssd:Elements>\n";
    for (std::size_t i = 0; i < n; ++i)
        out << "<ssd:Component name=\"c" << i << "\" source=\"null_fmu.fmu\"><ssd:Connectors>"
            << "<ssd:Connector name=\"u1\" kind=\"input\"><ssc:Real/></ssd:Connector>"
            << "<ssd:Connector name=\"y1\" kind=\"output\"><ssc:Real/></ssd:Connector>"
            << "</ssd:Connectors></ssd:Component>\n";
    out << "</ssd:Elements><ssd:Connections>\n";
    for (std::size_t i = 0; i + 1 < n; ++i)
        out << "<ssd:Connection startElement=\"c" << i << "\" startConnector=\"y1\" endElement=\"c" << i + 1
            << "\" endConnector=\"u1\"/>\n";
    out << "</ssd:Connections></ssd:System>\n"
           "<ssd:DefaultExperiment startTime=\"0\" stopTime=\"1\"/></ssd:SystemStructureDescription>\n";
    out.close();
    if (!out)
        throw master::error(master::errc::io_error, ssd.string() + ": cannot write");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

system_build_result measure_system_build(const fs::path& null_fmu, const fs::path& dir, std::size_t n,
                                         int repeat) {
    FLM_INPUT_CHECK(n >= 2 && repeat >= 1);
    std::error_code ec;
    fs::copy_file(null_fmu, dir / "null_fmu.fmu", fs::copy_options::overwrite_existing, ec);
    if (ec)
        throw master::error(master::errc::io_error, (dir / "null_fmu.fmu").string() +
                                                        ": cannot copy the null FMU (" + ec.message() + ")");
    const fs::path ssd = dir / ("chain" + std::to_string(n) + ".ssd");
    write_chain(ssd, n);
    const auto fmu = master::fmu::load(dir / "null_fmu.fmu");
    auto md = std::shared_ptr<const master::model_description>(fmu, &fmu->description());

    system_build_result best;
    best.components = n;
    best.seconds = 1e300;
    best.cpu_seconds = 1e300;
    for (int r = 0; r < repeat; ++r) {
        const std::clock_t cpu0 = std::clock();
        const auto t0 = std::chrono::steady_clock::now();
        const master::system_file sf = master::read_system_file(ssd);
        const double read = seconds_since(t0);
        const auto t1 = std::chrono::steady_clock::now();
        const master::system_structure sys = master::build_system(sf, [&](const fs::path&) { return md; });
        const double build = seconds_since(t1);
        const std::clock_t cpu1 = std::clock();
        std::vector<std::unique_ptr<master::slave>> slaves; // outside the timed span
        std::vector<master::slave*> raw;
        for (const auto& inst : sys.instances()) {
            slaves.push_back(master::make_fmu_slave(fmu, inst.name));
            raw.push_back(slaves.back().get());
        }
        const std::clock_t cpu2 = std::clock();
        const auto t2 = std::chrono::steady_clock::now();
        master::experiment ex;
        ex.step_size = 0.01;
        const master::fixed_step_algorithm algo(sys, raw, ex);
        const double setup = seconds_since(t2);
        const double cpu = static_cast<double>((cpu1 - cpu0) + (std::clock() - cpu2)) / CLOCKS_PER_SEC;
        if (read + build + setup < best.seconds) {
            best.seconds = read + build + setup;
            best.read_seconds = read;
            best.build_seconds = build;
            best.setup_seconds = setup;
        }
        best.cpu_seconds = std::min(best.cpu_seconds, cpu);
    }
    return best;
}

} // namespace flm::bench
