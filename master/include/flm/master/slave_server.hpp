#pragma once
// The child side of --isolate: serves one FMU instance over the protocol of slave_protocol.hpp.

namespace flm::master {

/// Answers requests on `channel_fd` until `free` or the end of the channel, then frees the instance.
/// Returns the process exit code: 0 after `free` or a closed channel, 3 after a malformed request
/// (answered with a failure when possible). Never writes anything but frames on `channel_fd`.
int serve_slave(int channel_fd);

} // namespace flm::master
