#pragma once
/// @file
/// Opening an input file (FMU, system file, parameter set, input CSV) that a user named: one place
/// that tells a missing file, a folder, a FIFO and other non-regular files apart, each with its own
/// message, before anything blocks on them (opening a FIFO for reading waits for a writer).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "flm/master/errors.hpp"

namespace flm::master {

/// Throws error(code) "<file>: <problem>" unless `file` is (or links to) a regular file:
/// "no such file", "is a folder, not <what>", "is a FIFO (named pipe), not <what>; give a regular
/// file", "is a character device / block device / socket, not <what>", or the system's reason.
/// `what` names the expected content ("an FMU file", "a system file", "an input CSV file").
void check_input_file(const std::filesystem::path& file, errc code, std::string_view what);

/// Reads a whole regular file. The file is opened without blocking and checked with fstat on the
/// open descriptor, so a FIFO or device put in its place after a check is refused the same way.
/// Throws error(code) as check_input_file does, and for files over `max_bytes` or read errors.
/// `display` names the file in messages (default: the path).
std::string read_input_file(const std::filesystem::path& file, errc code, std::string_view what,
                            std::size_t max_bytes, const std::string& display = {});

} // namespace flm::master
