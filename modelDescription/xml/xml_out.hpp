#pragma once
// A small libxml2 text writer: indented UTF-8 elements and attributes into memory, no timestamps.

#include <memory>
#include <string>

#include <libxml/xmlwriter.h>

namespace flm::fmu {

class xml_out {
public:
    /// Starts the document (XML 1.0, UTF-8). @throws std::runtime_error if libxml2 fails.
    xml_out();
    void open(const char* name);
    void close();
    void attr(const char* name, const std::string& value);
    void attr(const char* name, bool value) { attr(name, std::string(value ? "true" : "false")); }
    void attr(const char* name, double value);
    /// Ends the document and returns its text.
    std::string finish();

private:
    struct buffer_deleter {
        void operator()(xmlBuffer* b) const { xmlBufferFree(b); }
    };
    struct writer_deleter {
        void operator()(xmlTextWriter* w) const { xmlFreeTextWriter(w); }
    };
    std::unique_ptr<xmlBuffer, buffer_deleter> buf_;
    std::unique_ptr<xmlTextWriter, writer_deleter> w_;
};

} // namespace flm::fmu
