#pragma once
// Small libxml2 helpers shared by the modelDescription tests: parse a document from memory,
// walk child elements by name, read attributes, and validate against the FMI 2.0 XSD.

#include <cstdarg>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlschemas.h>

namespace flm_test {

struct doc_deleter {
    void operator()(xmlDoc* d) const { xmlFreeDoc(d); }
};
using doc_ptr = std::unique_ptr<xmlDoc, doc_deleter>;

/// Parses XML text; nullptr if it is not well-formed. No network, no entity substitution.
inline doc_ptr parse_xml(std::string_view text) {
    return doc_ptr(xmlReadMemory(text.data(), static_cast<int>(text.size()), "modelDescription.xml", nullptr,
                                 XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
}

inline bool is_element(const xmlNode* n, std::string_view name) {
    return n != nullptr && n->type == XML_ELEMENT_NODE && name == reinterpret_cast<const char*>(n->name);
}

inline std::string element_name(const xmlNode* n) {
    return reinterpret_cast<const char*>(n->name);
}

/// Child elements of `parent` (all of them when `name` is empty).
inline std::vector<xmlNode*> children(const xmlNode* parent, std::string_view name = {}) {
    std::vector<xmlNode*> out;
    if (parent == nullptr)
        return out;
    for (xmlNode* c = parent->children; c != nullptr; c = c->next) {
        if (c->type != XML_ELEMENT_NODE)
            continue;
        if (name.empty() || is_element(c, name))
            out.push_back(c);
    }
    return out;
}

inline xmlNode* child(const xmlNode* parent, std::string_view name) {
    const auto all = children(parent, name);
    return all.empty() ? nullptr : all.front();
}

/// The attribute's value (entities decoded), or nothing when the attribute is absent.
inline std::optional<std::string> attr(const xmlNode* n, const char* name) {
    if (n == nullptr)
        return std::nullopt;
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (v == nullptr)
        return std::nullopt;
    std::string s(reinterpret_cast<const char*>(v));
    xmlFree(v);
    return s;
}

/// Names of all attributes of an element, in document order.
inline std::vector<std::string> attribute_names(const xmlNode* n) {
    std::vector<std::string> out;
    for (const xmlAttr* a = n->properties; a != nullptr; a = a->next) {
        out.emplace_back(reinterpret_cast<const char*>(a->name));
    }
    return out;
}

namespace detail {
inline void collect_error(void* ctx, const xmlError* e) {
    auto* out = static_cast<std::string*>(ctx);
    if (e != nullptr && e->message != nullptr) {
        *out += "line " + std::to_string(e->line) + ": " + e->message;
    }
}
} // namespace detail

/// Validates a parsed document against an XSD file. Returns the empty string when valid,
/// otherwise the validator's messages (or why the schema could not be read).
inline std::string xsd_errors(const std::string& schema_path, xmlDoc* doc) {
    std::string errors;
    xmlSchemaParserCtxtPtr pctx = xmlSchemaNewParserCtxt(schema_path.c_str());
    if (pctx == nullptr)
        return "cannot create a schema parser for " + schema_path;
    xmlSchemaSetParserStructuredErrors(
        pctx, [](void* ctx, xmlErrorPtr e) { detail::collect_error(ctx, e); }, &errors);
    xmlSchemaPtr schema = xmlSchemaParse(pctx);
    xmlSchemaFreeParserCtxt(pctx);
    if (schema == nullptr)
        return "cannot read schema " + schema_path + ": " + errors;
    xmlSchemaValidCtxtPtr vctx = xmlSchemaNewValidCtxt(schema);
    xmlSchemaSetValidStructuredErrors(
        vctx, [](void* ctx, xmlErrorPtr e) { detail::collect_error(ctx, e); }, &errors);
    const int rc = xmlSchemaValidateDoc(vctx, doc);
    xmlSchemaFreeValidCtxt(vctx);
    xmlSchemaFree(schema);
    if (rc != 0 && errors.empty())
        errors = "xmlSchemaValidateDoc returned " + std::to_string(rc);
    return rc == 0 ? std::string() : errors;
}

} // namespace flm_test
