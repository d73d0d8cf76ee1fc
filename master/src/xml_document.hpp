#pragma once
// Internal: XML from untrusted files, read safely. Two forms share the same rules (no DTD, no
// network, a DOCTYPE anywhere refused, a size limit): `xml_document`, libxml2's own tree (the SSP
// reader, and the XSD validation, which needs it), and `xml_tree`, a compact read-only tree built
// from libxml2's SAX2 events (the model-description reader: several times faster and smaller
// than libxml2's tree on descriptions with 10^5 variables).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <libxml/tree.h>

#include "flm/master/errors.hpp"

namespace flm::master::detail {

/// The largest XML file either form reads.
inline constexpr std::size_t max_xml_bytes = std::size_t{256} << 20; // 256 MiB: far beyond real files

/// Reads `file` whole into `text`, refusing more than `max_bytes`; the problem ("cannot read: ...",
/// "N bytes is too large for an XML file") when it cannot.
std::optional<std::string> read_xml_file(const std::filesystem::path& file, std::string& text,
                                         std::size_t max_bytes = max_xml_bytes);

/// Reads and parses `file` with XML_PARSE_NONET | XML_PARSE_BIG_LINES, no entity substitution and
/// no DTD loading; a DOCTYPE anywhere is refused before libxml2 sees the text. Errors are thrown
/// as error(code) with "file:line: problem".
class xml_document {
public:
    /// `display` is the name used in messages (defaults to `file`).
    xml_document(const std::filesystem::path& file, errc code, const std::string& display = {});
    /// Parses `text` held in memory with the same rules; `file` is only a name (messages, base URL).
    /// The file constructor reads the file and comes here, so both paths run the same code.
    /// `huge` lifts libxml2's limits on the length of one attribute or text (10 MB) with
    /// XML_PARSE_HUGE: only for text already within max_xml_bytes.
    xml_document(std::string_view text, const std::filesystem::path& file, errc code,
                 const std::string& display = {}, bool huge = false);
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
    void parse(std::string_view text, bool huge);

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

/// What xml_tree refuses to build, beyond max_xml_bytes (a tree of these sizes takes about
/// 40 bytes per element and 16 per attribute).
struct xml_tree_limits {
    std::size_t max_elements = 8'000'000;    ///< about 2.5 million ScalarVariables
    std::size_t max_attributes = 32'000'000; ///< 4 per element on average
};

/// Why a text is not a tree: the line libxml2 (or the limit) names, 0 for the file as a whole.
struct xml_parse_error {
    long line = 0;
    std::string message;
};

class xml_tree;

/// An element of an xml_tree: a cheap handle, valid while the tree lives.
class xml_element {
public:
    xml_element() = default;
    explicit operator bool() const noexcept { return tree_ != nullptr; }
    /// Local name ("ScalarVariable"), whatever the namespace prefix.
    std::string_view name() const noexcept;
    /// Line of the start tag's end (as libxml2 numbers nodes), from 1.
    long line() const noexcept;
    /// Value of the attribute `name` without a namespace prefix, entities and character references
    /// decoded; nullopt when absent.
    std::optional<std::string_view> attribute(std::string_view name) const noexcept;

    /// Element children, in document order.
    class iterator {
    public:
        using difference_type = std::ptrdiff_t;
        using value_type = xml_element;
        xml_element operator*() const noexcept { return {tree_, index_}; }
        iterator& operator++() noexcept;
        bool operator==(const iterator& other) const noexcept { return index_ == other.index_; }
        bool operator!=(const iterator& other) const noexcept { return index_ != other.index_; }

    private:
        friend class xml_element;
        iterator(const xml_tree* tree, std::uint32_t index) : tree_(tree), index_(index) {}
        const xml_tree* tree_;
        std::uint32_t index_;
    };
    struct range {
        iterator b, e;
        iterator begin() const noexcept { return b; }
        iterator end() const noexcept { return e; }
    };
    range children() const noexcept;
    /// Number of element children.
    std::size_t child_count() const noexcept;

private:
    friend class xml_tree;
    xml_element(const xml_tree* tree, std::uint32_t index) : tree_(tree), index_(index) {}
    const xml_tree* tree_ = nullptr;
    std::uint32_t index_ = 0;
};

/// A read-only element tree (names, attributes, lines; no text, comments or processing
/// instructions) built from libxml2's SAX2 parser with XML_PARSE_NONET, XML_PARSE_NOENT (only the
/// predefined entities and character references exist: a DOCTYPE is refused before the text is
/// parsed, and again when libxml2 meets one, before its internal subset is read) and, with `huge`,
/// XML_PARSE_HUGE. Throws xml_parse_error.
class xml_tree {
public:
    xml_tree(std::string_view text, bool huge, const xml_tree_limits& limits = {});

    xml_element root() const noexcept { return {this, 0}; }
    std::size_t element_count() const noexcept { return elements_.size(); }

private:
    friend class xml_element;
    friend struct xml_tree_builder;
    static constexpr std::uint32_t none = 0xFFFFFFFFu;
    struct text_ref {
        std::uint32_t offset = 0, size = 0;
    };
    struct element {
        text_ref name;
        std::uint32_t line = 0;
        std::uint32_t first_attribute = 0, attribute_count = 0;
        std::uint32_t first_child = none, next_sibling = none, child_count = 0;
    };
    struct attribute_entry {
        text_ref name, value;
    };
    std::string_view text(text_ref r) const noexcept {
        return std::string_view(arena_).substr(r.offset, r.size);
    }

    std::string arena_; ///< every name and value, back to back
    std::vector<element> elements_;
    std::vector<attribute_entry> attributes_;
};

} // namespace flm::master::detail
