#include "xml_document.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <fstream>
#include <memory>

#include <libxml/parser.h>
#include <libxml/parserInternals.h>
#include <libxml/xmlerror.h>

#include "flm/master/input_file.hpp"

namespace flm::master::detail {

namespace {

long line_at(std::string_view text, std::size_t offset) {
    return 1 + static_cast<long>(
                   std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

/// The checks before libxml2 sees the text; "line: problem" when it must not.
std::optional<xml_parse_error> refuse_before_parsing(std::string_view text) {
    // Any DTD is refused: no entity expansion, no external fetches, whatever libxml2's defaults.
    if (auto pos = text.find("<!DOCTYPE"); pos != std::string::npos)
        return xml_parse_error{line_at(text, pos), "DOCTYPE declarations are not allowed"};
    if (text.size() > max_xml_bytes)
        return xml_parse_error{0, std::to_string(text.size()) + " bytes is too large for an XML file"};
    return std::nullopt;
}

/// libxml2's last error as "line: message" (trailing blanks removed).
xml_parse_error last_error(xmlParserCtxt* ctxt) {
    const xmlError* e = xmlCtxtGetLastError(ctxt);
    std::string msg = e != nullptr && e->message != nullptr ? e->message : "not well-formed XML";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
        msg.pop_back();
    return {e != nullptr ? e->line : 0, msg};
}

} // namespace

std::optional<std::string> read_xml_file(const std::filesystem::path& file, std::string& text,
                                         std::size_t max_bytes) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec)
        return "cannot read: " + ec.message();
    if (size > max_bytes)
        return std::to_string(size) + " bytes is too large for an XML file";
    std::ifstream in(file, std::ios::binary);
    text.resize(static_cast<std::size_t>(size));
    if (!in.read(text.data(), static_cast<std::streamsize>(size)) ||
        in.peek() != std::char_traits<char>::eof())
        return std::string("cannot read (the file changed while it was read)");
    return std::nullopt;
}

// --- xml_document: libxml2's tree ---

xml_document::xml_document(const std::filesystem::path& file, errc code, const std::string& display)
    : file_(file), display_(display.empty() ? file.string() : display), code_(code) {
    parse(read_input_file(file, code, "an XML file", max_xml_bytes, display_), false);
}

xml_document::xml_document(std::string_view text, const std::filesystem::path& file, errc code,
                           const std::string& display, bool huge)
    : file_(file), display_(display.empty() ? file.string() : display), code_(code) {
    parse(text, huge);
}

void xml_document::parse(std::string_view text, bool huge) {
    const errc code = code_;
    if (auto refused = refuse_before_parsing(text))
        throw error(code, display_ + (refused->line > 0 ? ":" + std::to_string(refused->line) : "") + ": " +
                              refused->message);

    std::unique_ptr<xmlParserCtxt, decltype(&xmlFreeParserCtxt)> ctxt(xmlNewParserCtxt(), &xmlFreeParserCtxt);
    if (!ctxt)
        throw error(code, display_ + ": out of memory creating the XML parser");
    const int options = XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOERROR | XML_PARSE_NOWARNING |
                        (huge ? XML_PARSE_HUGE : 0);
    doc_ = xmlCtxtReadMemory(ctxt.get(), text.data(), static_cast<int>(text.size()), file_.c_str(), nullptr,
                             options);
    if (doc_ == nullptr || ctxt->wellFormed == 0) {
        const xml_parse_error e = last_error(ctxt.get());
        if (doc_ != nullptr) {
            xmlFreeDoc(doc_);
            doc_ = nullptr;
        }
        throw error(code, display_ + ":" + std::to_string(e.line) + ": " + e.message);
    }
    if (doc_->intSubset != nullptr || doc_->extSubset != nullptr) {
        xmlFreeDoc(doc_);
        doc_ = nullptr;
        throw error(code, display_ + ":1: DOCTYPE declarations are not allowed");
    }
    if (xmlDocGetRootElement(doc_) == nullptr) {
        xmlFreeDoc(doc_);
        doc_ = nullptr;
        throw error(code, display_ + ":1: no root element");
    }
}

xml_document::~xml_document() {
    if (doc_ != nullptr)
        xmlFreeDoc(doc_);
}

xmlNode* xml_document::root() const noexcept {
    return xmlDocGetRootElement(doc_);
}

std::string xml_document::where(const xmlNode* node) const {
    const long line = node != nullptr ? xmlGetLineNo(node) : 0;
    return display_ + ":" + std::to_string(line > 0 ? line : 0);
}

void xml_document::fail(const xmlNode* node, const std::string& problem) const {
    throw error(code_, where(node) + ": " + problem);
}

std::string name_of(const xmlNode* node) {
    return node != nullptr && node->name != nullptr ? reinterpret_cast<const char*>(node->name) : "";
}

std::vector<xmlNode*> children(const xmlNode* node) {
    std::vector<xmlNode*> out;
    for (xmlNode* c = node->children; c != nullptr; c = c->next)
        if (c->type == XML_ELEMENT_NODE)
            out.push_back(c);
    return out;
}

std::optional<std::string> attribute(const xmlNode* node, const char* name) {
    for (xmlAttr* a = node->properties; a != nullptr; a = a->next) {
        if (a->name == nullptr || std::string_view(reinterpret_cast<const char*>(a->name)) != name)
            continue;
        xmlChar* v = xmlNodeListGetString(node->doc, a->children, 1);
        std::string out = v != nullptr ? reinterpret_cast<const char*>(v) : "";
        xmlFree(v);
        return out;
    }
    return std::nullopt;
}

// --- xml_tree: a compact tree from SAX2 events ---

std::string_view xml_element::name() const noexcept {
    return tree_->text(tree_->elements_[index_].name);
}

long xml_element::line() const noexcept {
    return static_cast<long>(tree_->elements_[index_].line);
}

std::optional<std::string_view> xml_element::attribute(std::string_view name) const noexcept {
    const auto& e = tree_->elements_[index_];
    for (std::uint32_t k = 0; k < e.attribute_count; ++k) {
        const auto& a = tree_->attributes_[e.first_attribute + k];
        if (tree_->text(a.name) == name)
            return tree_->text(a.value);
    }
    return std::nullopt;
}

xml_element::iterator& xml_element::iterator::operator++() noexcept {
    index_ = tree_->elements_[index_].next_sibling;
    return *this;
}

xml_element::range xml_element::children() const noexcept {
    return {iterator(tree_, tree_->elements_[index_].first_child), iterator(tree_, xml_tree::none)};
}

std::size_t xml_element::child_count() const noexcept {
    return tree_->elements_[index_].child_count;
}

/// The SAX2 callbacks. They never throw into libxml2: a refusal stops the parser and is kept.
struct xml_tree_builder {
    xml_tree& tree;
    const xml_tree_limits& limits;
    xmlParserCtxt* ctxt = nullptr;
    struct open_element {
        std::uint32_t index, last_child;
    };
    std::vector<open_element> open;
    std::optional<xml_parse_error> refused;

    void refuse(std::string message) {
        if (!refused)
            refused = xml_parse_error{xmlSAX2GetLineNumber(ctxt), std::move(message)};
        xmlStopParser(ctxt);
    }

    xml_tree::text_ref store(const char* begin, std::size_t size) {
        const xml_tree::text_ref r{static_cast<std::uint32_t>(tree.arena_.size()),
                                   static_cast<std::uint32_t>(size)};
        tree.arena_.append(begin, size);
        return r;
    }

    void start(const xmlChar* localname, int nb_attributes, const xmlChar** attributes) {
        if (tree.elements_.size() >= limits.max_elements) {
            refuse("more than " + std::to_string(limits.max_elements) + " elements (the reader's limit)");
            return;
        }
        if (tree.attributes_.size() + static_cast<std::size_t>(std::max(nb_attributes, 0)) >
            limits.max_attributes) {
            refuse("more than " + std::to_string(limits.max_attributes) + " attributes (the reader's limit)");
            return;
        }
        const auto index = static_cast<std::uint32_t>(tree.elements_.size());
        xml_tree::element e;
        const char* name = reinterpret_cast<const char*>(localname);
        e.name = store(name, std::strlen(name));
        e.line = static_cast<std::uint32_t>(std::max(xmlSAX2GetLineNumber(ctxt), 0));
        e.first_attribute = static_cast<std::uint32_t>(tree.attributes_.size());
        for (int k = 0; k < nb_attributes; ++k) {
            const xmlChar** a = attributes + 5L * k; // localname, prefix, URI, value, end
            if (a[1] != nullptr)
                continue; // a namespaced attribute (xsi:..., a tool's own): not FMI's
            const char* aname = reinterpret_cast<const char*>(a[0]);
            const auto* value = reinterpret_cast<const char*>(a[3]);
            const auto* value_end = reinterpret_cast<const char*>(a[4]);
            xml_tree::attribute_entry entry;
            entry.name = store(aname, std::strlen(aname));
            entry.value = store(value, static_cast<std::size_t>(value_end - value));
            tree.attributes_.push_back(entry);
            ++e.attribute_count;
        }
        tree.elements_.push_back(e);
        if (!open.empty()) {
            auto& parent = open.back();
            if (parent.last_child == xml_tree::none)
                tree.elements_[parent.index].first_child = index;
            else
                tree.elements_[parent.last_child].next_sibling = index;
            parent.last_child = index;
            ++tree.elements_[parent.index].child_count;
        }
        open.push_back({index, xml_tree::none});
    }

    static xml_tree_builder& self(void* ctx) {
        auto* c = static_cast<xmlParserCtxt*>(ctx);
        return *static_cast<xml_tree_builder*>(c->_private);
    }
    static void on_start(void* ctx, const xmlChar* localname, const xmlChar*, const xmlChar*, int,
                         const xmlChar**, int nb_attributes, int, const xmlChar** attributes) {
        auto& b = self(ctx);
        try {
            b.start(localname, nb_attributes, attributes);
        } catch (...) {
            b.refuse("out of memory building the tree");
        }
    }
    static void on_end(void* ctx, const xmlChar*, const xmlChar*, const xmlChar*) {
        auto& b = self(ctx);
        if (!b.open.empty())
            b.open.pop_back();
    }
    static void on_doctype(void* ctx, const xmlChar*, const xmlChar*, const xmlChar*) {
        self(ctx).refuse("DOCTYPE declarations are not allowed");
    }
};

xml_tree::xml_tree(std::string_view text, bool huge, const xml_tree_limits& limits) {
    if (auto refused = refuse_before_parsing(text))
        throw *refused;
    std::unique_ptr<xmlParserCtxt, decltype(&xmlFreeParserCtxt)> ctxt(
        xmlCreateMemoryParserCtxt(text.data(), static_cast<int>(text.size())), &xmlFreeParserCtxt);
    if (!ctxt || ctxt->sax == nullptr)
        throw xml_parse_error{0, "out of memory creating the XML parser"};
    // Only our callbacks: no document, no DTD, no entities beyond the predefined ones.
    std::memset(ctxt->sax, 0, sizeof(xmlSAXHandler));
    ctxt->sax->initialized = XML_SAX2_MAGIC;
    ctxt->sax->startElementNs = &xml_tree_builder::on_start;
    ctxt->sax->endElementNs = &xml_tree_builder::on_end;
    ctxt->sax->internalSubset = &xml_tree_builder::on_doctype;
    ctxt->sax->externalSubset = &xml_tree_builder::on_doctype;
    xml_tree_builder builder{*this, limits, ctxt.get(), {}, {}};
    ctxt->_private = &builder;
    xmlCtxtUseOptions(ctxt.get(), XML_PARSE_NONET | XML_PARSE_NOENT | XML_PARSE_NOERROR |
                                      XML_PARSE_NOWARNING | (huge ? XML_PARSE_HUGE : 0));
    // Every element starts with '<' and every attribute has a '=': counting them (a fast scan)
    // bounds the tree, so that it is allocated once. Names and values fit in the text's size.
    const auto count = [&](char c) {
        return static_cast<std::size_t>(std::count(text.begin(), text.end(), c));
    };
    arena_.reserve(text.size());
    elements_.reserve(std::min(count('<'), limits.max_elements));
    attributes_.reserve(std::min(count('='), limits.max_attributes));
    xmlParseDocument(ctxt.get());
    if (ctxt->myDoc != nullptr) { // not made without a startDocument callback; never kept
        xmlFreeDoc(ctxt->myDoc);
        ctxt->myDoc = nullptr;
    }
    if (builder.refused)
        throw *builder.refused;
    if (ctxt->wellFormed == 0)
        throw last_error(ctxt.get());
    if (elements_.empty())
        throw xml_parse_error{1, "no root element"};
}

} // namespace flm::master::detail
