#include "xml_document.hpp"

#include <algorithm>
#include <memory>

#include <libxml/parser.h>
#include <libxml/xmlerror.h>

#include "flm/master/input_file.hpp"

namespace flm::master::detail {

namespace {
constexpr std::size_t max_xml_bytes = std::size_t{256} << 20; // 256 MiB is far beyond any real file

long line_at(std::string_view text, std::size_t offset) {
    return 1 + static_cast<long>(
                   std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}
} // namespace

xml_document::xml_document(const std::filesystem::path& file, errc code, const std::string& display)
    : file_(file), display_(display.empty() ? file.string() : display), code_(code) {
    parse(read_input_file(file, code, "an XML file", max_xml_bytes, display_));
}

xml_document::xml_document(std::string_view text, const std::filesystem::path& file, errc code,
                           const std::string& display)
    : file_(file), display_(display.empty() ? file.string() : display), code_(code) {
    if (text.size() > max_xml_bytes)
        throw error(code,
                    display_ + ": " + std::to_string(text.size()) + " bytes is too large for an XML file");
    parse(text);
}

void xml_document::parse(std::string_view text) {
    const errc code = code_;
    // Any DTD is refused: no entity expansion, no external fetches, whatever libxml2's defaults.
    if (auto pos = text.find("<!DOCTYPE"); pos != std::string::npos)
        throw error(code, display_ + ":" + std::to_string(line_at(text, pos)) +
                              ": DOCTYPE declarations are not allowed");
    if (text.size() > static_cast<std::size_t>(INT32_MAX))
        throw error(code, display_ + ": too large");

    std::unique_ptr<xmlParserCtxt, decltype(&xmlFreeParserCtxt)> ctxt(xmlNewParserCtxt(), &xmlFreeParserCtxt);
    if (!ctxt)
        throw error(code, display_ + ": out of memory creating the XML parser");
    const int options = XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
    doc_ = xmlCtxtReadMemory(ctxt.get(), text.data(), static_cast<int>(text.size()), file_.c_str(), nullptr,
                             options);
    if (doc_ == nullptr || ctxt->wellFormed == 0) {
        const xmlError* e = xmlCtxtGetLastError(ctxt.get());
        std::string msg = e != nullptr && e->message != nullptr ? e->message : "not well-formed XML";
        while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
            msg.pop_back();
        const int line = e != nullptr ? e->line : 0;
        if (doc_ != nullptr) {
            xmlFreeDoc(doc_);
            doc_ = nullptr;
        }
        throw error(code, display_ + ":" + std::to_string(line) + ": " + msg);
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

} // namespace flm::master::detail
