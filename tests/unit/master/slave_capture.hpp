#pragma once
// Slave options whose log and --trace-fmi lines are kept in vectors, for the slave tests.

#include <string>
#include <vector>

#include "flm/master/slave.hpp"

namespace flm::master::test {

struct captured {
    std::vector<std::string> log;
    std::vector<std::string> trace;
    slave_options options(bool trace_on = false, log_level level = log_level::info) {
        slave_options o;
        o.level = level;
        o.trace_fmi = trace_on;
        o.log_sink = [this](log_level, const std::string& line) {
            log.push_back(line);
        };
        o.trace_sink = [this](const std::string& line) {
            trace.push_back(line);
        };
        return o;
    }
    /// The fmi2 function names of the trace, in order ("fmi2Terminate", ...).
    std::vector<std::string> calls() const {
        std::vector<std::string> out;
        for (const auto& line : trace) {
            const auto begin = line.find("fmi2", line.find(": "));
            out.push_back(line.substr(begin, line.find('(', begin) - begin));
        }
        return out;
    }
};

} // namespace flm::master::test
