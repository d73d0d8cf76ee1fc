#pragma once
// The FMI 2.0 rules on causality x variability x initial and on start values (standard
// section 2.2.7, the table of combinations and the table of "initial"), encoded once.

#include <string_view>

#include "flm/fmu/variable.hpp"

namespace flm::fmu {

/// Is this causality/variability pair one of the standard's legal cells (A)-(F)?
[[nodiscard]] bool is_legal_combination(causality c, variability v);

/// The default `initial` of a legal combination, or unspecified where none is allowed.
[[nodiscard]] initial_kind default_initial(causality c, variability v);

/// Is `i` allowed for this legal combination? unspecified is always allowed (it means the default).
[[nodiscard]] bool is_allowed_initial(causality c, variability v, initial_kind i);

/// The effective `initial` (default applied).
[[nodiscard]] initial_kind effective_initial(causality c, variability v, initial_kind i);

/// Must a start value be given (initial exact/approx, or causality input)?
/// Where this is false a start value must NOT be given.
[[nodiscard]] bool start_required(causality c, variability v, initial_kind i);

/// Can this text go into an XML 1.0 attribute (no control characters but tab, LF, CR)?
[[nodiscard]] bool is_xml_text(std::string_view text);

/// Checks one declaration against all of the above.
/// @throws flm::fmu::declaration_error naming the variable and the broken rule.
void validate_declaration(const variable_spec& spec);

} // namespace flm::fmu
