#pragma once
// The parts of modelDescription.xml that FMI 2.0 and FMI 3.0 write alike: <UnitDefinitions>,
// <LogCategories>, <DefaultExperiment>, and the checks and number formats both documents share.

#include <set>
#include <string>

#include "flm/fmu/model.hpp"
#include "model_description_writer.hpp"
#include "xml_out.hpp"

namespace flm::fmu {

/// @throws declaration_error if the model's identifier, name or description has a control character.
void check_model_text(const model_info& info);

/// The unit names the variables use (each is defined: variable_table::validate checks it).
[[nodiscard]] std::set<std::string> used_units(const variable_table& table);

void write_unit_definitions(xml_out& o, const std::set<std::string>& unit_names);
void write_log_categories(xml_out& o, const model_info& info);
void write_default_experiment(xml_out& o, const model_info& info);

/// The root's attributes: fmiVersion, modelName, the GUID or token under `token_name`, and the
/// descriptive ones, in this order for both standards.
void write_root_attributes(xml_out& o, const std::string& fmi_version, const char* token_name,
                           const std::string& token, const model_info& info, const generation_info& gen);

/// name, valueReference, description, causality, variability, initial (the standards agree on them).
void write_variable_attributes(xml_out& o, const variable_spec& s);

/// unit, displayUnit, min, max. Integer/Int32 bounds are xs:int: whole numbers, never "1e+05".
void write_value_attributes(xml_out& o, const variable_spec& s);

} // namespace flm::fmu
