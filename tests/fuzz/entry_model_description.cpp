#include <stdexcept>
#include <string_view>

#include "entries.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"

namespace flm::fuzz {

namespace {
/// check's use of the reader: every finding, none thrown, the walk going on past fatal ones.
class every_finding final : public master::diagnostics_sink {
public:
    void report(const master::diagnostic& d) override {
        if (d.violated == nullptr || d.message.empty())
            throw std::logic_error("a finding without a rule or a message");
    }
};
} // namespace

void model_description(bytes data) {
    const std::string_view xml(reinterpret_cast<const char*>(data.data()), data.size());
    every_finding sink;
    (void)master::read_model_description_text(xml, "fuzz/modelDescription.xml", sink);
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
