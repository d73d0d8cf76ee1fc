#include "flm/master/units.hpp"

#include <cmath>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

const std::array<const char*, 8> base_unit_names = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};

std::string base_unit_text(const unit& u) {
    std::string exponents;
    for (std::size_t k = 0; k < u.exponents.size(); ++k) {
        if (u.exponents[k] == 0)
            continue;
        if (!exponents.empty())
            exponents.push_back('.');
        exponents.append(base_unit_names[k]);
        if (u.exponents[k] != 1)
            exponents.append(std::to_string(u.exponents[k]));
    }
    std::string out;
    if (u.factor != 1.0)
        out.append(format_real(u.factor)).append(" ");
    out.append(exponents.empty() ? std::string("1") : exponents);
    if (u.offset != 0.0)
        out.append(" + ").append(format_real(u.offset));
    return out;
}

unit unit_from(const unit_definition& def) {
    unit u;
    u.name = def.name;
    u.has_base_unit = !def.base_unit.empty();
    for (std::size_t k = 0; k < base_unit_names.size(); ++k)
        if (auto it = def.base_unit.find(base_unit_names[k]); it != def.base_unit.end())
            u.exponents[k] = static_cast<int>(it->second);
    if (auto it = def.base_unit.find("factor"); it != def.base_unit.end())
        u.factor = it->second;
    if (auto it = def.base_unit.find("offset"); it != def.base_unit.end())
        u.offset = it->second;
    return u;
}

std::optional<unit> find_unit(const std::string& name, const std::vector<const std::vector<unit>*>& tables) {
    for (const auto* table : tables)
        if (table != nullptr)
            for (const auto& u : *table)
                if (u.name == name)
                    return u;
    return std::nullopt;
}

affine_map unit_conversion(const unit& from, const unit& to) {
    if (!from.has_base_unit || !to.has_base_unit)
        throw error(errc::invalid_connection, "cannot convert from unit '" + from.name + "' to '" + to.name +
                                                  "': '" + (from.has_base_unit ? to.name : from.name) +
                                                  "' has no BaseUnit");
    if (from.exponents != to.exponents)
        throw error(errc::invalid_connection, "cannot convert from unit '" + from.name + "' (" +
                                                  base_unit_text(from) + ") to '" + to.name + "' (" +
                                                  base_unit_text(to) + "): their base units differ");
    for (const unit* u : {&from, &to})
        if (!std::isfinite(u->factor) || u->factor == 0.0 || !std::isfinite(u->offset))
            throw error(errc::invalid_connection,
                        "cannot convert with unit '" + u->name +
                            "': its BaseUnit factor must be finite and non-zero and "
                            "its offset finite");
    return {from.factor / to.factor, (from.offset - to.offset) / to.factor};
}

} // namespace flm::master
