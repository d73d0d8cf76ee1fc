#pragma once
// What a benchmark figure was measured on, and the process's memory: Linux /proc readings.

#include <optional>
#include <string>

namespace flm::bench {

/// "2 CPUs (nproc), AMD EPYC ..., load average 1.23 0.98 0.75" from sysconf, /proc/cpuinfo and
/// /proc/loadavg; parts that cannot be read are "unknown".
std::string machine_description();

/// Peak resident set size of this process in KiB (VmHWM of /proc/self/status; getrusage's
/// ru_maxrss when that cannot be read).
long long peak_rss_kib();

/// Resets the peak RSS to the current RSS (writes "5" to /proc/self/clear_refs, Linux >= 4.0), so
/// that the next peak_rss_kib() is the peak of what ran since. False when the kernel refuses.
bool reset_peak_rss();

/// CPU time of the calling thread in seconds (CLOCK_THREAD_CPUTIME_ID): on a shared machine a
/// steadier figure than wall time, which also counts the other processes' turns.
double thread_cpu_seconds();

} // namespace flm::bench
