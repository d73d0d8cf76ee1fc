// `flm-cosim slave`: the child process of --isolate. It serves one FMU instance over the channel on
// fd 3 (slave_protocol.hpp); the parent starts it with posix_spawn and is its only user.

#include <csignal>
#include <iostream>
#include <string>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flm/cli/core_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/slave_protocol.hpp"
#include "flm/master/slave_server.hpp"

namespace flm::cosim_app {

using namespace flm::master;

int run_slave(const std::vector<std::string>& argv) {
    const std::string usage = "flm-cosim slave --parent-pid PID (started by --isolate; not for direct use)";
    long parent = -1;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        if (argv[i] == "--help") {
            std::cout
                << "usage: " << usage
                << "\n\nServes one FMU instance to the master over the socket on fd 3 (the protocol in\n"
                   "master/include/flm/master/slave_protocol.hpp). `run --isolate` and `simulate "
                   "--isolate`\nstart one such child per instance.\n";
            return 0;
        }
        if (argv[i] == "--parent-pid" && i + 1 < argv.size()) {
            try {
                parent = std::stol(argv[++i]);
            } catch (const std::exception&) {
                throw error(errc::usage, "--parent-pid: '" + argv[i] + "' is not a process id");
            }
        } else {
            throw error(errc::usage, "unexpected argument '" + argv[i] + "'; usage: " + usage);
        }
    }
    struct stat st {};
    if (::fstat(protocol::slave_channel_fd, &st) != 0 || !S_ISSOCK(st.st_mode))
        throw error(errc::usage, "fd 3 is not a socket; usage: " + usage);
    // SIGINT, SIGTERM and SIGHUP are the master's to handle (a Ctrl-C reaches the whole process
    // group): it stops the run between steps and frees this instance, or kills us on a second signal.
    for (int sig : {SIGINT, SIGTERM, SIGHUP})
        ::signal(sig, SIG_IGN);
    // End with the parent even if it is killed without a chance to free us; checked after the
    // prctl, since the parent may already be gone.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (parent > 0 && ::getppid() != static_cast<pid_t>(parent))
        return 1;
    return serve_slave(protocol::slave_channel_fd);
}

} // namespace flm::cosim_app
