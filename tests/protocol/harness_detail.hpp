#pragma once
// What the host's FMI 2.0 and FMI 3.0 loaders of the test harness share: libxml2 attribute
// reading, the <CoSimulation> and <DefaultExperiment> elements (alike in both standards), bounds.

#include <cstring>
#include <string>

#include <libxml/tree.h>

#include "fmu_harness.hpp"

namespace flm::protocol::detail {

inline std::string attr(xmlNode* n, const char* name) {
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (v == nullptr)
        return {};
    std::string s(reinterpret_cast<char*>(v));
    xmlFree(v);
    return s;
}

inline bool has_attr(xmlNode* n, const char* name) {
    return xmlHasProp(n, reinterpret_cast<const xmlChar*>(name)) != nullptr;
}

inline bool is(xmlNode* n, const char* name) {
    return n->type == XML_ELEMENT_NODE && std::strcmp(reinterpret_cast<const char*>(n->name), name) == 0;
}

/// Reads <CoSimulation> and <DefaultExperiment>; returns false for any other element.
inline bool read_common_element(xmlNode* n, description& md) {
    if (is(n, "CoSimulation")) {
        for (xmlAttr* a = n->properties; a; a = a->next)
            md.cosim[reinterpret_cast<const char*>(a->name)] =
                attr(n, reinterpret_cast<const char*>(a->name));
        md.model_identifier = md.cosim["modelIdentifier"];
        return true;
    }
    if (is(n, "DefaultExperiment")) {
        if (has_attr(n, "stepSize"))
            md.default_step = parse_double(attr(n, "stepSize"));
        if (has_attr(n, "stopTime"))
            md.default_stop = parse_double(attr(n, "stopTime"));
        return true;
    }
    return false;
}

/// min and max of a Real/Float64 or Integer/Int32 element.
inline void read_bounds(xmlNode* n, scalar& s) {
    if (has_attr(n, "min"))
        s.min = attr(n, "min");
    if (has_attr(n, "max"))
        s.max = attr(n, "max");
}

} // namespace flm::protocol::detail
