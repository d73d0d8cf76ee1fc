// Validates an XML file against an XSD with libxml2. Exit 0 valid, 1 invalid, 2 usage or
// unreadable schema. Used by the build (when ../shared is present) and by the tests.

#include <cstdio>

#include <libxml/parser.h>
#include <libxml/xmlschemas.h>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: flm_xsd_validate SCHEMA.xsd FILE.xml\n");
        return 2;
    }
    xmlSchemaParserCtxtPtr pctx = xmlSchemaNewParserCtxt(argv[1]);
    xmlSchemaPtr schema = pctx ? xmlSchemaParse(pctx) : nullptr;
    if (schema == nullptr) {
        std::fprintf(stderr, "flm_xsd_validate: cannot read schema %s\n", argv[1]);
        if (pctx)
            xmlSchemaFreeParserCtxt(pctx);
        return 2;
    }
    xmlSchemaValidCtxtPtr vctx = xmlSchemaNewValidCtxt(schema);
    const int rc = xmlSchemaValidateFile(vctx, argv[2], 0);
    xmlSchemaFreeValidCtxt(vctx);
    xmlSchemaFree(schema);
    xmlSchemaFreeParserCtxt(pctx);
    xmlCleanupParser();
    if (rc != 0) {
        std::fprintf(stderr, "flm_xsd_validate: %s is not valid against %s\n", argv[2], argv[1]);
        return 1;
    }
    return 0;
}
