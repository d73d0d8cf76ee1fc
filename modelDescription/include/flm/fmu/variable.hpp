#pragma once
// One scalar variable of an FMU as FMI 2.0 section 2.2.7 describes it (FMI 3.0 section 2.4.7
// describes the same attributes for the scalar types used here).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flm::fmu {

enum class var_type { real, integer, boolean, string };
enum class causality { parameter, calculated_parameter, input, output, local, independent };
enum class variability { constant, fixed, tunable, discrete, continuous };
/// `unspecified` means the attribute is absent in the XML (its FMI default applies).
enum class initial_kind { unspecified, exact, approx, calculated };

/// The FMI 2.0 element name of a type: Real, Integer, Boolean, String.
[[nodiscard]] std::string_view to_string(var_type t);
/// The FMI 3.0 element name of the same type: Float64, Int32, Boolean, String.
[[nodiscard]] std::string_view fmi3_type_name(var_type t);
[[nodiscard]] std::string_view to_string(causality c);
[[nodiscard]] std::string_view to_string(variability v);
[[nodiscard]] std::string_view to_string(initial_kind i);

/// Everything modelDescription.xml says of one variable, except its start value, which is
/// always read from the bound member of a freshly constructed model.
struct variable_spec {
    std::string name;
    unsigned value_reference = 0;
    var_type type = var_type::real;
    enum causality causality = causality::local;
    enum variability variability = variability::continuous;
    initial_kind initial = initial_kind::unspecified;
    std::string unit;
    std::string display_unit;
    std::string description;
    std::optional<double> min;
    std::optional<double> max;
    /// Outputs only: names of the inputs the output depends on directly (direct feedthrough).
    /// Empty means no direct feedthrough; it is written as dependencies="".
    std::vector<std::string> dependencies;
};

} // namespace flm::fmu
