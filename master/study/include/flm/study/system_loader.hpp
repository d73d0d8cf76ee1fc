#pragma once
// Loading the systems of a study: each distinct FMU extracted and loaded once. The FMUs inside the
// paper's 24 .ssp archives are byte-identical copies at different paths, so the cache is keyed by the
// archive's content, not its path: an fmu is immutable and its instances are independent, so every run
// of every system shares it.

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "flm/master/slave.hpp"
#include "flm/master/ssp_reader.hpp"
#include "flm/study/scenario.hpp"

namespace flm::study {

class fmu_library {
public:
    /// The loaded FMU with the bytes of `file`. Throws master::error(bad_archive) naming a file that
    /// cannot be read, and what fmu::load throws.
    std::shared_ptr<const master::fmu> get(const std::filesystem::path& file);

private:
    std::map<std::string, std::shared_ptr<const master::fmu>> loaded_; ///< by content
};

/// A system file read and built, with its FMUs from `library`. `file` keeps the extracted .ssp folder
/// (its FMUs' paths) alive.
struct loaded_system {
    master::system_file file;
    prepared_system system;
};

/// Reads a .ssd or .ssp and builds its system. Throws what read_system_file, build_system and
/// fmu_library::get throw.
[[nodiscard]] loaded_system load_system(const std::filesystem::path& file, fmu_library& library);

} // namespace flm::study
