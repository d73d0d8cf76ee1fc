// FMUs by content, systems built on them.
#include "flm/study/system_loader.hpp"

#include "flm/master/errors.hpp"
#include "flm/study/files.hpp"

namespace flm::study {

using namespace flm::master;

std::shared_ptr<const fmu> fmu_library::get(const std::filesystem::path& file) {
    std::string bytes;
    try {
        bytes = read_file(file);
    } catch (const error&) {
        throw error(errc::bad_archive, file.string() + ": cannot read the FMU");
    }
    auto& slot = loaded_[bytes];
    if (!slot)
        slot = fmu::load(file);
    return slot;
}

loaded_system load_system(const std::filesystem::path& file, fmu_library& library) {
    loaded_system out{read_system_file(file), {}};
    out.system.structure = build_system(out.file, [&](const std::filesystem::path& f) {
        auto loaded = library.get(f);
        return std::shared_ptr<const model_description>(loaded, &loaded->description());
    });
    for (const auto& c : out.file.components)
        out.system.fmus.push_back(library.get(c.path));
    return out;
}

} // namespace flm::study
