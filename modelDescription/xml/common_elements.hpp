#pragma once
// The parts of modelDescription.xml that FMI 2.0 and FMI 3.0 write alike: <UnitDefinitions>,
// <LogCategories>, <DefaultExperiment>, and the checks and number formats both documents share.

#include <set>
#include <string>

#include "flm/fmu/model.hpp"
#include "xml_out.hpp"

namespace flm::fmu {

/// @throws declaration_error if the model's identifier, name or description has a control character.
void check_model_text(const model_info& info);

/// The unit names the variables use (each is defined: variable_table::validate checks it).
[[nodiscard]] std::set<std::string> used_units(const variable_table& table);

void write_unit_definitions(xml_out& o, const std::set<std::string>& unit_names);
void write_log_categories(xml_out& o, const model_info& info);
void write_default_experiment(xml_out& o, const model_info& info);

/// A min or max as the schema types it: Integer/Int32 bounds are xs:int, never "1e+05".
[[nodiscard]] std::string bound_text(const variable_spec& s, double bound);

} // namespace flm::fmu
