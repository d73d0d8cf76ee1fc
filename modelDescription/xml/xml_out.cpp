#include "xml_out.hpp"

#include <stdexcept>

#include "flm/fmu/number_format.hpp"

namespace flm::fmu {
namespace {

const xmlChar* x(const char* s) {
    return reinterpret_cast<const xmlChar*>(s);
}

void check(int rc) {
    if (rc < 0)
        throw std::runtime_error("libxml2 writer failed");
}

} // namespace

xml_out::xml_out() : buf_(xmlBufferCreate()) {
    if (!buf_)
        throw std::runtime_error("libxml2: cannot create a buffer");
    w_.reset(xmlNewTextWriterMemory(buf_.get(), 0));
    if (!w_)
        throw std::runtime_error("libxml2: cannot create a writer");
    check(xmlTextWriterSetIndent(w_.get(), 1));
    check(xmlTextWriterSetIndentString(w_.get(), x("  ")));
    check(xmlTextWriterStartDocument(w_.get(), "1.0", "UTF-8", nullptr));
}

void xml_out::open(const char* name) {
    check(xmlTextWriterStartElement(w_.get(), x(name)));
}

void xml_out::close() {
    check(xmlTextWriterEndElement(w_.get()));
}

void xml_out::attr(const char* name, const std::string& value) {
    check(xmlTextWriterWriteAttribute(w_.get(), x(name), x(value.c_str())));
}

void xml_out::attr(const char* name, double value) {
    attr(name, format_double(value));
}

std::string xml_out::finish() {
    check(xmlTextWriterEndDocument(w_.get()));
    w_.reset(); // flushes into the buffer
    return std::string(reinterpret_cast<const char*>(xmlBufferContent(buf_.get())),
                       static_cast<std::size_t>(xmlBufferLength(buf_.get())));
}

} // namespace flm::fmu
