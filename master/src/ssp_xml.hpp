#pragma once
// Internal: reading the XML files of SSP 1.0 (.ssd, .ssv, .ssm) with messages "file:line: problem",
// resolving their relative references, and the parts the formats share (units, parameter sets,
// parameter mappings).

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "flm/master/ssp_reader.hpp"
#include "xml_document.hpp"

namespace flm::master::detail {

/// "ssd:Component": the element's name with its namespace prefix as written.
std::string qname(const xmlNode* n);

/// Where relative references of an .ssd resolve: its folder on disk, and how messages name it.
struct ssp_base {
    std::filesystem::path folder; ///< the .ssd's folder, or the .ssp's extracted root
    bool inside_archive = false;  ///< references may not leave it ('..')
    std::string display_prefix;   ///< "x.ssp:" inside an archive, else empty (paths are shown as they are)

    /// Resolves a reference (a component source, a .ssv or .ssm): relative paths only, no URI, no
    /// absolute path, no '..' inside an archive. `what` names it in messages ("component source").
    /// Returns the path and how messages name it.
    std::pair<std::filesystem::path, std::string> resolve(const class ssp_file& f, const xmlNode* n,
                                                          const std::string& reference,
                                                          const std::string& what) const;
};

/// One SSP XML file being read: its document, messages naming it, one notice per ignored kind
/// (shared by all files of a system, so a kind is noticed once).
class ssp_file {
public:
    ssp_file(const std::filesystem::path& path, const std::string& display, std::vector<std::string>& notices,
             std::set<std::string>& noticed);

    const xmlNode* root() const noexcept { return doc_.root(); }
    const std::string& display() const noexcept { return doc_.display(); }
    std::string where(const xmlNode* n) const { return doc_.where(n); }

    [[noreturn]] void fail(const xmlNode* n, const std::string& what) const { doc_.fail(n, what); }
    /// "<x:Y> (what) is outside the supported SSP 1.0 subset".
    [[noreturn]] void outside(const xmlNode* n, const std::string& what) const;
    /// "file:line: notice: ignoring <x:Y> (why)", once per element kind.
    void notice(const xmlNode* n, const std::string& why);
    /// A notice that is not about an element kind (always added).
    void note(const xmlNode* n, const std::string& text);
    [[noreturn]] void unexpected(const xmlNode* child, const xmlNode* parent) const;

    std::string required(const xmlNode* n, const char* attr) const;
    std::optional<double> real_attr(const xmlNode* n, const char* attr) const;
    std::optional<int> int_attr(const xmlNode* n, const char* attr) const;
    std::optional<bool> bool_attr(const xmlNode* n, const char* attr) const; ///< xs:boolean

private:
    xml_document doc_;
    std::vector<std::string>& notices_;
    std::set<std::string>& noticed_;
};

/// An ssc:Unit element (of ssd:Units or ssv:Units).
unit read_unit(const ssp_file& f, const xmlNode* n);

/// An ssv:ParameterSet element (inline or the root of an .ssv) into `out` (parameters and units);
/// names get `prefix` in front.
void read_parameter_set(ssp_file& f, const xmlNode* set, const std::string& prefix, ssp_binding& out);

/// One ssm:MappingEntry that renames.
struct mapping_entry {
    std::string source;
    std::string target;
    bool suppress_unit_conversion = false;
    long line = 0;
};

/// An ssm:ParameterMapping element (inline or the root of an .ssm). Entries that transform values
/// are refused (only renaming is supported).
std::vector<mapping_entry> read_parameter_mapping(ssp_file& f, const xmlNode* mapping);

/// Applies a mapping to a binding's parameters: a parameter named by entries' `source` becomes one
/// parameter per entry, named `target`; others keep their names. Entries whose source names no
/// parameter get one notice.
void apply_mapping(ssp_file& f, const xmlNode* mapping_node, const std::vector<mapping_entry>& entries,
                   ssp_binding& binding);

} // namespace flm::master::detail
