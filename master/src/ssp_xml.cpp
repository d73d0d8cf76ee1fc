#include "ssp_xml.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master::detail {

std::string qname(const xmlNode* n) {
    std::string prefix = n->ns != nullptr && n->ns->prefix != nullptr
                             ? std::string(reinterpret_cast<const char*>(n->ns->prefix)) + ":"
                             : "";
    return prefix + name_of(n);
}

std::pair<std::filesystem::path, std::string> ssp_base::resolve(const ssp_file& f, const xmlNode* n,
                                                                const std::string& reference,
                                                                const std::string& what) const {
    if (reference.empty())
        f.fail(n, "empty " + what);
    const auto colon = reference.find(':');
    if (colon != std::string::npos && reference.find('/') > colon)
        f.fail(n, what + " '" + reference + "' is a URI; only relative paths are supported");
    const std::filesystem::path p(reference);
    if (p.is_absolute())
        f.fail(n, what + " '" + reference + "' is absolute; it must be relative");
    if (inside_archive)
        for (const auto& part : p)
            if (part == "..")
                f.fail(n, what + " '" + reference + "' leaves the archive ('..')");
    const auto path = folder / p;
    return {path, inside_archive ? display_prefix + p.lexically_normal().generic_string() : path.string()};
}

ssp_file::ssp_file(const std::filesystem::path& path, const std::string& display,
                   std::vector<std::string>& notices, std::set<std::string>& noticed)
    : doc_(path, errc::bad_system, display), notices_(notices), noticed_(noticed) {}

void ssp_file::outside(const xmlNode* n, const std::string& what) const {
    fail(n, "<" + qname(n) + "> (" + what + ") is outside the supported SSP 1.0 subset");
}

void ssp_file::notice(const xmlNode* n, const std::string& why) {
    if (!noticed_.insert(qname(n)).second)
        return;
    notices_.push_back(where(n) + ": notice: ignoring <" + qname(n) + "> (" + why + ")");
}

void ssp_file::note(const xmlNode* n, const std::string& text) {
    notices_.push_back(where(n) + ": notice: " + text);
}

void ssp_file::unexpected(const xmlNode* child, const xmlNode* parent) const {
    fail(child, "unexpected <" + qname(child) + "> in <" + qname(parent) + ">");
}

std::string ssp_file::required(const xmlNode* n, const char* attr) const {
    auto v = attribute(n, attr);
    if (!v || v->empty())
        fail(n, "<" + qname(n) + "> lacks the required attribute '" + attr + "'");
    return *v;
}

std::optional<double> ssp_file::real_attr(const xmlNode* n, const char* attr) const {
    auto v = attribute(n, attr);
    if (!v)
        return std::nullopt;
    auto x = parse_real(*v);
    if (!x || !std::isfinite(*x))
        fail(n, std::string("attribute '") + attr + "' is not a finite real number: '" + *v + "'");
    return x;
}

std::optional<int> ssp_file::int_attr(const xmlNode* n, const char* attr) const {
    auto v = attribute(n, attr);
    if (!v)
        return std::nullopt;
    auto x = parse_int(*v);
    if (!x)
        fail(n, std::string("attribute '") + attr + "' is not a 32-bit integer: '" + *v + "'");
    return x;
}

std::optional<bool> ssp_file::bool_attr(const xmlNode* n, const char* attr) const {
    auto v = attribute(n, attr);
    if (!v)
        return std::nullopt;
    auto x = parse_bool(*v);
    if (!x)
        fail(n, std::string("attribute '") + attr + "' is not a boolean (true, false, 1, 0): '" + *v + "'");
    return x;
}

unit read_unit(const ssp_file& f, const xmlNode* n) {
    unit u;
    u.name = f.required(n, "name");
    const xmlNode* base = nullptr;
    for (const xmlNode* c : children(n)) {
        if (name_of(c) == "BaseUnit") {
            if (base != nullptr)
                f.fail(c, "unit '" + u.name + "' has two <ssc:BaseUnit> elements");
            base = c;
        } else if (name_of(c) != "Annotations") {
            f.unexpected(c, n);
        }
    }
    if (base == nullptr)
        f.fail(n, "unit '" + u.name + "' has no <ssc:BaseUnit>");
    for (std::size_t k = 0; k < base_unit_names.size(); ++k)
        u.exponents[k] = f.int_attr(base, base_unit_names[k]).value_or(0);
    u.factor = f.real_attr(base, "factor").value_or(1.0);
    u.offset = f.real_attr(base, "offset").value_or(0.0);
    if (u.factor == 0.0)
        f.fail(base, "unit '" + u.name + "': factor must not be 0");
    return u;
}

void read_parameter_set(ssp_file& f, const xmlNode* set, const std::string& prefix, ssp_binding& out) {
    if (name_of(set) != "ParameterSet")
        f.fail(set, "expected <ssv:ParameterSet>, found <" + qname(set) + ">");
    const std::string version = f.required(set, "version");
    if (version != "1.0")
        f.fail(set, "parameter set version '" + version + "' is not supported (only 1.0)");
    for (const xmlNode* part : children(set)) {
        const std::string pn = name_of(part);
        if (pn == "Units") {
            for (const xmlNode* u : children(part))
                if (name_of(u) == "Unit")
                    out.units.push_back(read_unit(f, u));
                else
                    f.unexpected(u, part);
            continue;
        }
        if (pn == "Enumerations") {
            f.notice(part, "enumeration definitions; the FMUs' own are used");
            continue;
        }
        if (pn == "Annotations" || pn == "MetaData" || pn == "Signature") {
            f.notice(part, "annotations and metadata of parameter sets");
            continue;
        }
        if (pn != "Parameters")
            f.unexpected(part, set);
        for (const xmlNode* p : children(part)) {
            if (name_of(p) != "Parameter")
                f.unexpected(p, part);
            ssp_parameter sp;
            sp.variable = prefix + f.required(p, "name");
            sp.file = f.display();
            sp.line = xmlGetLineNo(p);
            const xmlNode* typed = nullptr;
            for (const xmlNode* t : children(p)) {
                const std::string tn = name_of(t);
                if (tn == "Real" || tn == "Integer" || tn == "Boolean" || tn == "String" ||
                    tn == "Enumeration") {
                    if (typed != nullptr)
                        f.fail(t, "parameter '" + sp.variable + "' has two values");
                    typed = t;
                } else if (tn == "Binary") {
                    f.outside(t, "binary parameter values");
                } else if (tn != "Annotations") {
                    f.unexpected(t, p);
                }
            }
            if (typed == nullptr)
                f.fail(p, "parameter '" + sp.variable + "' has no value element");
            sp.type = name_of(typed);
            sp.text = f.required(typed, "value");
            if (sp.type == "Real")
                sp.unit = attribute(typed, "unit").value_or("");
            out.parameters.push_back(std::move(sp));
        }
    }
}

std::vector<mapping_entry> read_parameter_mapping(ssp_file& f, const xmlNode* mapping) {
    if (name_of(mapping) != "ParameterMapping")
        f.fail(mapping, "expected <ssm:ParameterMapping>, found <" + qname(mapping) + ">");
    const std::string version = f.required(mapping, "version");
    if (version != "1.0")
        f.fail(mapping, "parameter mapping version '" + version + "' is not supported (only 1.0)");
    std::vector<mapping_entry> entries;
    for (const xmlNode* e : children(mapping)) {
        const std::string en = name_of(e);
        if (en == "Annotations" || en == "MetaData" || en == "Signature") {
            f.notice(e, "annotations and metadata of parameter mappings");
            continue;
        }
        if (en != "MappingEntry")
            f.unexpected(e, mapping);
        mapping_entry m;
        m.source = f.required(e, "source");
        m.target = f.required(e, "target");
        m.suppress_unit_conversion = f.bool_attr(e, "suppressUnitConversion").value_or(false);
        m.line = xmlGetLineNo(e);
        for (const xmlNode* t : children(e)) {
            if (name_of(t) == "Annotations")
                continue;
            f.outside(t,
                      "a parameter mapping that transforms values; only mappings that rename are supported");
        }
        entries.push_back(std::move(m));
    }
    return entries;
}

void apply_mapping(ssp_file& f, const xmlNode* mapping_node, const std::vector<mapping_entry>& entries,
                   ssp_binding& binding) {
    std::unordered_multimap<std::string, std::size_t> by_source;
    for (std::size_t k = 0; k < entries.size(); ++k)
        by_source.emplace(entries[k].source, k);
    std::vector<ssp_parameter> mapped;
    std::vector<bool> used(entries.size(), false);
    for (auto& p : binding.parameters) {
        auto [first, last] = by_source.equal_range(p.variable);
        if (first == last) {
            mapped.push_back(std::move(p));
            continue;
        }
        std::vector<std::size_t> targets; // in the mapping's order
        for (auto it = first; it != last; ++it)
            targets.push_back(it->second);
        std::sort(targets.begin(), targets.end());
        for (std::size_t k : targets) {
            ssp_parameter copy = p;
            copy.variable = entries[k].target;
            copy.suppress_unit_conversion = entries[k].suppress_unit_conversion;
            mapped.push_back(std::move(copy));
            used[k] = true;
        }
    }
    std::string unused;
    std::size_t count = 0;
    for (std::size_t k = 0; k < entries.size(); ++k)
        if (!used[k] && ++count <= 5)
            unused += (unused.empty() ? "" : ", ") + entries[k].source;
    if (count > 0)
        f.note(mapping_node, std::to_string(count) + " mapping entr" + (count == 1 ? "y names" : "ies name") +
                                 " no parameter of the set and " + (count == 1 ? "is" : "are") +
                                 " ignored: " + unused + (count > 5 ? ", ..." : ""));
    binding.parameters = std::move(mapped);
}

} // namespace flm::master::detail
