#include <filesystem>
#include <stdexcept>

#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/model_description.hpp"
#include "scratch.hpp"

namespace flm::fuzz {

namespace fs = std::filesystem;

void archive(bytes data) {
    auto& s = scratch::get();
    const fs::path zip = s.write("input.fmu", data);
    try {
        // Small caps, so that a declared size is the limit that trips, not the disk.
        master::archive_limits limits;
        limits.max_entries = 64;
        limits.max_entry_size = std::uint64_t{1} << 20;
        limits.max_total_size = std::uint64_t{4} << 20;
        const master::extracted_archive a(zip, "modelDescription.xml", limits);
        // The promises of extracted_archive: regular files and folders only, all inside root().
        const fs::path root = fs::canonical(a.root());
        for (const auto& e : fs::recursive_directory_iterator(root)) {
            const auto st = fs::symlink_status(e.path());
            if (!fs::is_regular_file(st) && !fs::is_directory(st))
                throw std::logic_error("extracted a non-regular entry: " + e.path().string());
            const auto rel = fs::relative(fs::canonical(e.path()), root);
            if (rel.empty() || *rel.begin() == "..")
                throw std::logic_error("extracted outside the root: " + e.path().string());
        }
        (void)master::parse_model_description(a.root() / "modelDescription.xml",
                                              "input.fmu/modelDescription.xml");
    } catch (const master::error&) {
        // a clean rejection
    }
    s.check_clean();
}

} // namespace flm::fuzz
