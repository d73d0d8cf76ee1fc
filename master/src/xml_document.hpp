#pragma once
// Internal: a libxml2 document read from an untrusted file, safely. Shared by the model
// description and SSP readers.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <libxml/tree.h>

#include "flm/master/errors.hpp"

namespace flm::master::detail {

/// Reads and parses `file` with XML_PARSE_NONET | XML_PARSE_BIG_LINES, no entity substitution and
/// no DTD loading; a DOCTYPE anywhere is refused before libxml2 sees the text. Errors are thrown
/// as error(code) with "file:line: problem".
class xml_document {
public:
    /// `display` is the name used in messages (defaults to `file`).
    xml_document(const std::filesystem::path& file, errc code, const std::string& display = {});
    /// Parses `text` held in memory with the same rules; `file` is only a name (messages, base URL).
    /// The file constructor reads the file and comes here, so both paths run the same code.
    xml_document(std::string_view text, const std::filesystem::path& file, errc code,
                 const std::string& display = {});
    ~xml_document();
    xml_document(const xml_document&) = delete;
    xml_document& operator=(const xml_document&) = delete;

    xmlNode* root() const noexcept;
    const std::filesystem::path& file() const noexcept { return file_; }
    const std::string& display() const noexcept { return display_; }

    /// "file:line: problem" as error(code).
    [[noreturn]] void fail(const xmlNode* node, const std::string& problem) const;
    std::string where(const xmlNode* node) const;

private:
    void parse(std::string_view text);

    std::filesystem::path file_;
    std::string display_;
    errc code_;
    xmlDoc* doc_ = nullptr;
};

/// Local name of an element ("ScalarVariable").
std::string name_of(const xmlNode* node);
/// Element children only.
std::vector<xmlNode*> children(const xmlNode* node);
/// Attribute value, if present (no namespace).
std::optional<std::string> attribute(const xmlNode* node, const char* name);

} // namespace flm::master::detail
