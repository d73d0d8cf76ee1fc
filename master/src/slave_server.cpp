#include "flm/master/slave_server.hpp"

#include <iostream>
#include <memory>
#include <new>

#include "flm/master/errors.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/slave_protocol.hpp"
#include "overloaded.hpp"

namespace flm::master {

namespace {

using namespace protocol;

using detail::overloaded;

class server {
public:
    explicit server(int fd) : fd_(fd) {
        // Lines are sent as they happen, so a crash or hang later in the call does not lose them.
        // A sink must not throw into the FMU's logger; a dead parent is noticed by the main loop.
        options_.log_sink = [this](log_level level, const std::string& line) {
            send_quietly(encode(log_message{level, line}));
        };
        options_.trace_sink = [this](const std::string& line) {
            send_quietly(encode(trace_message{line}));
        };
    }

    int run() {
        bytes in;
        for (;;) {
            read_status st = read_status::closed;
            try {
                st = receive_frame(fd_, in);
            } catch (const protocol_error& e) {
                std::cerr << "flm-cosim slave: " << e.what() << "\n";
                return 3;
            }
            if (st != read_status::ok)
                return 0; // the parent is gone: the destructors free the instance
            request r;
            try {
                r = decode_request(in);
            } catch (const protocol_error& e) {
                reply bad;
                bad.failed = failure{errc::usage, false, "", "", 0.0, e.what()};
                send_quietly(encode(bad, free_request{}));
                return 3;
            }
            const bool last = std::holds_alternative<free_request>(r);
            const reply answer = handle(r);
            if (!send_frame(fd_, encode(answer, r)) || last)
                return 0;
        }
    }

private:
    void send_quietly(const bytes& b) noexcept {
        try {
            (void)send_frame(fd_, b);
        } catch (...) {
        }
    }

    reply handle(const request& r) {
        reply out;
        try {
            std::visit(
                overloaded{
                    [&](const instantiate_request& q) { instantiate(q, out); },
                    [&](const setup_request& q) { live().setup_experiment(q.start, q.stop, q.tolerance); },
                    [&](const enter_init_request&) { live().enter_initialization_mode(); },
                    [&](const exit_init_request&) { live().exit_initialization_mode(); },
                    [&](const do_step_request& q) {
                        out.terminated = live().do_step(q.t, q.h) == step_result::terminated;
                    },
                    [&](const terminate_request&) { live().terminate(); },
                    [&](const get_request& q) {
                        out.values.resize(q.indices.size());
                        live().get(q.indices, out.values);
                    },
                    [&](const set_request& q) { live().set(q.indices, q.values); },
                    [&](const free_request&) {
                        slave_.reset(); // fmi2Terminate if needed, fmi2FreeInstance
                        fmu_.reset();
                    },
                },
                r);
        } catch (const fmu_error& e) {
            out.failed = failure{e.code(), true, e.instance(), e.function(), e.time(), e.detail()};
        } catch (const error& e) {
            out.failed = failure{e.code(), false, "", "", 0.0, e.what()};
        } catch (const std::bad_alloc&) {
            out.failed = failure{errc::model_error, false, "", "", 0.0, "out of memory in the child process"};
        } catch (const std::exception& e) {
            out.failed = failure{errc::model_error, false, "", "", 0.0, e.what()};
        }
        return out;
    }

    void instantiate(const instantiate_request& q, reply& out) {
        if (q.protocol_version != version)
            throw error(errc::usage, "flm-cosim slave: protocol version " +
                                         std::to_string(q.protocol_version) +
                                         " requested, this executable speaks " + std::to_string(version));
        if (fmu_)
            throw error(errc::usage, "flm-cosim slave: a second instantiate request");
        options_.level = q.level;
        options_.trace_fmi = q.trace_fmi;
        fmu_ = fmu::load(q.fmu_file);
        slave_ = make_fmu_slave(fmu_, q.instance, options_);
        out.guid = fmu_->description().guid;
        out.variables = fmu_->description().variables.size();
    }

    slave& live() {
        if (!slave_)
            throw error(errc::usage, "flm-cosim slave: no instance (instantiate first)");
        return *slave_;
    }

    int fd_;
    slave_options options_;
    std::shared_ptr<const fmu> fmu_;
    std::unique_ptr<slave> slave_; // declared after fmu_: destroyed first
};

} // namespace

int serve_slave(int channel_fd) {
    server s(channel_fd);
    return s.run();
}

} // namespace flm::master
