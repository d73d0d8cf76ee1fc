// flm-cosim on the foreign-style FMI 3.0 fixtures of tests/fixtures/fmi3: what the master must
// refuse (clocks, which need event mode; Scheduled Execution, which needs a scheduler) is refused by
// info, simulate and run with exit 3 and "<file>:<line>: <feature>", and nothing is written.

#include <algorithm>

#include "../master/cli_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

std::string fixture3(const std::string& id) {
    return FLM_FMI3_FIXTURE_DIR "/" + id + ".fmu";
}

class fmi3_import : public cli {
protected:
    // A one-component system around a copy of fixture `id` beside it.
    std::string system_of(const std::string& id) {
        fs::copy_file(fixture3(id), path(id + ".fmu"), fs::copy_options::overwrite_existing);
        const std::string name = id + ".ssd";
        write_file(path(name), R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="one"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="one">
    <ssd:Elements>
      <ssd:Component name="c" source=")" +
                                   id + R"(.fmu"/>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
)");
        return name;
    }
    // The names in the test folder (the harness's stdout/stderr files are gone after run()).
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_.path()))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    // info, simulate and run each refuse fixture `id` with exit 3 and `message` (the file and line
    // included), and simulate and run write no output file.
    void expect_refused(const std::string& id, const std::string& message) {
        const std::string ssd = system_of(id);
        const auto before = listing();
        for (const std::string& command :
             {"info '" + fixture3(id) + "'", "simulate '" + fixture3(id) + "' --output-file out.csv",
              "simulate '" + fixture3(id) + "' --isolate --output-file out.csv",
              "run " + ssd + " --output-file out.csv"}) {
            SCOPED_TRACE(command);
            const auto r = run(command);
            EXPECT_EQ(r.code, 3) << r.err;
            EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err; // that error alone
            EXPECT_EQ(r.out, "");
            EXPECT_EQ(listing(), before); // no out.csv, no partial file
        }
    }
};

TEST_F(fmi3_import, refuses_a_clocked_fmu) {
    // <Clock name="tick"> is on line 10 of its modelDescription.xml.
    expect_refused("clocked3",
                   "clocked3.fmu/modelDescription.xml:10: FMI 3.0 Clock variables (event mode) are not "
                   "supported by flm-cosim yet");
}

TEST_F(fmi3_import, refuses_a_scheduled_execution_only_fmu) {
    // <ScheduledExecution> is on line 6.
    expect_refused("scheduled3",
                   "scheduled3.fmu/modelDescription.xml:6: no <CoSimulation> element: an FMI 3.0 Scheduled "
                   "Execution FMU (model partitions activated by clocks); flm-cosim imports FMI 3.0 "
                   "Co-Simulation only");
}

} // namespace
