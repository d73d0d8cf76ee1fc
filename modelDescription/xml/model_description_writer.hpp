#pragma once
// modelDescription.xml from the compiled variable table (host-side only; links libxml2), for
// FMI 2.0 and for FMI 3.0: one table, two documents.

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

/// The FMI 2.0 document as UTF-8 text. No timestamps: two builds give identical bytes.
/// @throws declaration_error for an invalid table, std::runtime_error if libxml2 fails.
[[nodiscard]] std::string write_model_description(const model_info& info, const variable_table& table,
                                                  const generation_info& gen);

/// The FMI 3.0 co-simulation document (fmiVersion="3.0"): Float64/Int32/Boolean/String variables,
/// the implicit independent variable "time" when the table has none, <Output> and
/// <InitialUnknown> by value reference. Same guarantees and exceptions as the FMI 2.0 one.
[[nodiscard]] std::string write_fmi3_model_description(const model_info& info, const variable_table& table,
                                                       const generation_info& gen);

/// documentation/index.html: the model's own text (an HTML fragment the model provides: what it is,
/// its equations, the paper it comes from, a usage example; inserted as it is), then the variables as a
/// table (same source as the XML, HTML-escaped).
[[nodiscard]] std::string write_documentation(const model_info& info, const variable_table& table,
                                              const generation_info& gen, const std::string& model_html = {});

/// The model's section of docs/variables.md (GitHub-flavoured Markdown): a heading with the model
/// identifier, the model's name and description, then the variable table with the same columns as
/// documentation/index.html (name, valueReference, causality, variability, type, unit, start, min,
/// max, description). Cells are escaped so that they render as written: '|', inline markup
/// characters and line breaks never break the table.
[[nodiscard]] std::string write_variables_markdown(const model_info& info, const variable_table& table);

/// FMI 2.0 InitialUnknowns and FMI 3.0 InitialUnknown: outputs with initial approx/calculated and
/// calculated parameters.
[[nodiscard]] bool is_initial_unknown(const variable_spec& spec);

} // namespace flm::fmu
