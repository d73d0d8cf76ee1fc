#include <filesystem>

#include "builtin_models.hpp"
#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/ssp_reader.hpp"
#include "scratch.hpp"

namespace flm::fuzz {

void ssp(bytes data) {
    auto& s = scratch::get();
    // A zip goes through the .ssp path (archive, then SystemStructure.ssd inside it).
    const bool zip = data.size() >= 2 && data[0] == 'P' && data[1] == 'K';
    const std::filesystem::path file = s.write(zip ? "input.ssp" : "input.ssd", data);
    try {
        const master::system_file sf = master::read_system_file(file);
        (void)master::build_system(sf,
                                   [](const std::filesystem::path& fmu) { return builtin_model_for(fmu); });
    } catch (const master::error&) {
        // a clean rejection
    }
    s.check_clean();
}

} // namespace flm::fuzz
