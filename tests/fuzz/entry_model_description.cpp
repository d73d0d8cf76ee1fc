#include <string_view>

#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"

namespace flm::fuzz {

void model_description(bytes data) {
    const std::string_view xml(reinterpret_cast<const char*>(data.data()), data.size());
    try {
        const auto md = master::parse_model_description_text(xml, "fuzz/modelDescription.xml");
        // Use what the importer uses next: lookups and the dependency query over every pair.
        for (const auto& v : md.variables)
            if (md.find(v.name) == nullptr || md.index_of(v.name) == 0)
                throw std::logic_error("variable '" + v.name + "' not found again");
        for (const auto& o : md.outputs)
            for (std::size_t i = 1; i <= md.variables.size() && i <= 64; ++i)
                (void)md.output_depends_on(o.index, i);
    } catch (const master::error&) {
        // a clean rejection
    }
}

} // namespace flm::fuzz
