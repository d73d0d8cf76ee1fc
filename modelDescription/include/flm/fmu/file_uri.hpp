#pragma once

#include <string>

namespace flm::fmu {

/// How a local path is spelled: POSIX (/a/b) or Windows (C:/a/b, //server/share/a).
enum class path_style { posix, windows };

/// The style of the platform this code is compiled for.
#if defined(_WIN32)
inline constexpr path_style native_path_style = path_style::windows;
#else
inline constexpr path_style native_path_style = path_style::posix;
#endif

/// The local path of an fmuResourceLocation URI (file:///p, file://localhost/p, file:/p), with
/// %XX escapes decoded; on Windows a drive letter loses the URI's leading slash (file:///C:/x is
/// C:/x) and file://server/share is the UNC path //server/share. Empty for NULL, "", other schemes
/// and, on POSIX, other hosts.
[[nodiscard]] std::string local_path_of_file_uri(const char* uri, path_style style = native_path_style);

} // namespace flm::fmu
