// flm-cosim: the master's command line. Each command library exports its subcommands; this file
// lists them, in the order `flm-cosim --help` shows.
// Exit codes: 0 ok, 1 output (or temporary files) could not be written, 2 usage, 3 bad input file,
// 4 FMU error, 5 `check` found violations, 6 timeout, 128 + N stopped by signal N (SIGINT, SIGTERM,
// SIGHUP: see master/include/flm/master/interruption.hpp).

#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "flm/cli/bench_command.hpp"
#include "flm/cli/check_command.hpp"
#include "flm/cli/core_commands.hpp"
#include "flm/cli/paper_command.hpp"
#include "flm/cli/sweep_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/version.hpp"

namespace {

using flm::cosim_app::subcommand;

const std::vector<subcommand>& subcommands() {
    static const std::vector<subcommand> all = [] {
        using namespace flm::cosim_app;
        std::vector<subcommand> list;
        for (const auto& s : core_commands())
            list.push_back(s);
        list.push_back(check_command());
        list.push_back(paper_command());
        for (const auto& s : sweep_commands())
            list.push_back(s);
        list.push_back(bench_command());
        list.push_back(slave_command());
        return list;
    }();
    return all;
}

void print_help(std::ostream& out) {
    out << "usage: flm-cosim <command> [options]\n\n"
           "Loads, connects and steps FMI 2.0 co-simulation FMUs.\n\ncommands:\n";
    for (const auto& s : subcommands()) {
        std::string name = s.name;
        name.resize(12, ' ');
        out << "  " << name << s.summary << "\n";
    }
    out << "\n`flm-cosim <command> --help` describes each command.\n"
           "exit codes: 0 ok, 1 output not written, 2 usage, 3 bad input file, 4 FMU error,\n"
           "            5 check found violations, 6 timeout, 128+N stopped by signal N\n"
           "            (130 SIGINT, 143 SIGTERM, 129 SIGHUP; a second signal stops at once)\n";
}

} // namespace

int main(int argc, char** argv) {
    using flm::master::errc;
    try {
        if (argc < 2) {
            print_help(std::cerr);
            return 2;
        }
        const std::string command = argv[1];
        if (command == "--help" || command == "-h" || command == "help") {
            print_help(std::cout);
            return 0;
        }
        if (command == "--version") {
            std::cout << "flm-cosim " << flm::version << " (FMI 2.0 co-simulation)\n";
            return 0;
        }
        // Before any thread exists. The isolation child leaves the signals to its master.
        if (command != "slave")
            flm::master::interruption::install();
        const std::vector<std::string> args(argv + 2, argv + argc);
        for (const auto& s : subcommands())
            if (command == s.name)
                return s.run(args);
        std::cerr << "flm-cosim: unknown command '" << command << "' (try flm-cosim --help)\n";
        return 2;
    } catch (const flm::master::error& e) {
        std::cerr << "flm-cosim: error: " << e.what() << "\n";
        return flm::master::exit_code(e);
    } catch (const std::bad_alloc&) {
        std::cerr << "flm-cosim: error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "flm-cosim: error: " << e.what() << "\n";
        return 1;
    }
}
