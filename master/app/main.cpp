// flm-cosim: the master's command line. Subcommands come from the table in subcommands.cpp.
// Exit codes: 0 ok, 1 output could not be written, 2 usage, 3 bad input file, 4 FMU error,
// 5 `check` found violations, 6 timeout.

#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "flm/master/errors.hpp"
#include "subcommand.hpp"

namespace {

void print_help(std::ostream& out) {
    out << "usage: flm-cosim <command> [options]\n\n"
           "Loads, connects and steps FMI 2.0 co-simulation FMUs.\n\ncommands:\n";
    for (const auto& s : flm::cosim_app::subcommands()) {
        std::string name = s.name;
        name.resize(12, ' ');
        out << "  " << name << s.summary << "\n";
    }
    out << "\n`flm-cosim <command> --help` describes each command.\n"
           "exit codes: 0 ok, 1 output not written, 2 usage, 3 bad input file, 4 FMU error,\n"
           "            5 check found violations, 6 timeout\n";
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
            std::cout << "flm-cosim 0.1.0 (FMI 2.0 co-simulation)\n";
            return 0;
        }
        const std::vector<std::string> args(argv + 2, argv + argc);
        for (const auto& s : flm::cosim_app::subcommands())
            if (command == s.name)
                return s.run(args);
        std::cerr << "flm-cosim: unknown command '" << command << "' (try flm-cosim --help)\n";
        return 2;
    } catch (const flm::master::error& e) {
        std::cerr << "flm-cosim: error: " << e.what() << "\n";
        return flm::master::exit_code(e.code());
    } catch (const std::bad_alloc&) {
        std::cerr << "flm-cosim: error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "flm-cosim: error: " << e.what() << "\n";
        return 1;
    }
}
