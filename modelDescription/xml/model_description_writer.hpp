#pragma once
// modelDescription.xml from the compiled variable table (host-side only; links libxml2).

#include <string>

#include "flm/fmu/model.hpp"

namespace flm::fmu {

struct generation_info {
    std::string version;         ///< project version, e.g. "0.1.0"
    std::string generation_tool; ///< e.g. "flm-fmu 0.1.0"
    std::string copyright;       ///< the copyright attribute (FMI 2.0 section 2.2.1)
    std::string license;         ///< the license attribute: the licence and where its texts are
};

/// What every flm-fmu FMU says of its copyright and licence (LICENSE at the repository root).
[[nodiscard]] generation_info flm_generation_info(const std::string& version);

/// The whole document as UTF-8 text. No timestamps: two builds give identical bytes.
/// @throws declaration_error for an invalid table, std::runtime_error if libxml2 fails.
[[nodiscard]] std::string write_model_description(const model_info& info, const variable_table& table,
                                                  const generation_info& gen);

/// documentation/index.html: the variables as a table (same source, HTML-escaped).
[[nodiscard]] std::string write_documentation(const model_info& info, const variable_table& table,
                                              const generation_info& gen);

/// FMI 2.0 InitialUnknowns: outputs with initial approx/calculated and calculated parameters.
[[nodiscard]] bool is_initial_unknown(const variable_spec& spec);

} // namespace flm::fmu
