#include "flm/master/ssp_reader.hpp"

#include <cctype>
#include <set>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "xml_document.hpp"

namespace flm::master {

using detail::attribute;
using detail::children;
using detail::name_of;
using detail::xml_document;

namespace {

class ssd_parser {
public:
    ssd_parser(const std::filesystem::path& ssd, const std::string& display,
               const std::filesystem::path& base, bool inside_archive, system_file& out)
        : doc_(ssd, errc::bad_system, display), base_(base), inside_archive_(inside_archive), out_(out) {}

    void run();

private:
    [[noreturn]] void fail(const xmlNode* n, const std::string& what) const { doc_.fail(n, what); }
    [[noreturn]] void outside(const xmlNode* n, const std::string& what) const {
        fail(n, "<" + qname(n) + "> (" + what + ") is outside the supported SSP 1.0 subset");
    }
    void notice(const xmlNode* n, const std::string& why) {
        const std::string key = qname(n);
        if (!noticed_.insert(key).second)
            return;
        out_.notices.push_back(doc_.where(n) + ": notice: ignoring <" + key + "> (" + why + ")");
    }
    static std::string qname(const xmlNode* n) {
        std::string prefix = n->ns != nullptr && n->ns->prefix != nullptr
                                 ? std::string(reinterpret_cast<const char*>(n->ns->prefix)) + ":"
                                 : "";
        return prefix + name_of(n);
    }
    std::string required(const xmlNode* n, const char* a) const {
        auto v = attribute(n, a);
        if (!v || v->empty())
            fail(n, "<" + qname(n) + "> lacks the required attribute '" + a + "'");
        return *v;
    }
    std::optional<double> real_attr(const xmlNode* n, const char* a) const {
        auto v = attribute(n, a);
        if (!v)
            return std::nullopt;
        auto x = parse_real(*v);
        if (!x)
            fail(n, std::string("attribute '") + a + "' is not a real number: '" + *v + "'");
        return x;
    }

    void annotations(const xmlNode* n);
    void system_element(const xmlNode* n);
    void component(const xmlNode* n);
    void parameter_bindings(const xmlNode* n, ssp_component& c);
    std::filesystem::path resolve_source(const xmlNode* n, const std::string& source) const;

    xml_document doc_;
    std::filesystem::path base_;
    bool inside_archive_;
    system_file& out_;
    std::set<std::string> noticed_;
};

void ssd_parser::annotations(const xmlNode* n) {
    for (const xmlNode* a : children(n)) {
        if (name_of(a) != "Annotation")
            fail(a, "unexpected <" + qname(a) + "> in <" + qname(n) + ">");
        const std::string type = required(a, "type");
        if (type != "org.flm-fmu") {
            notice(a, "annotation of type '" + type + "'");
            continue;
        }
        for (const xmlNode* e : children(a))
            if (auto h = real_attr(e, "stepSize")) {
                if (!(*h > 0))
                    fail(e, "stepSize must be positive");
                out_.step_size = h;
            }
    }
}

std::filesystem::path ssd_parser::resolve_source(const xmlNode* n, const std::string& source) const {
    if (source.empty())
        fail(n, "empty component source");
    const auto colon = source.find(':');
    if (colon != std::string::npos && source.find('/') > colon)
        fail(n, "component source '" + source + "' is a URI; only relative paths are supported");
    const std::filesystem::path p(source);
    if (p.is_absolute())
        fail(n, "component source '" + source + "' is absolute; it must be relative");
    if (inside_archive_)
        for (const auto& part : p)
            if (part == "..")
                fail(n, "component source '" + source + "' leaves the archive ('..')");
    return base_ / p;
}

void ssd_parser::parameter_bindings(const xmlNode* n, ssp_component& c) {
    for (const xmlNode* b : children(n)) {
        if (name_of(b) != "ParameterBinding")
            fail(b, "unexpected <" + qname(b) + "> in <" + qname(n) + ">");
        if (attribute(b, "source"))
            outside(b, "a binding with 'source', i.e. an external parameter file");
        const std::string prefix = attribute(b, "prefix").value_or("");
        for (const xmlNode* v : children(b)) {
            const std::string name = name_of(v);
            if (name == "ParameterMapping")
                outside(v, "parameter mapping");
            if (name == "Annotations") {
                annotations(v);
                continue;
            }
            if (name != "ParameterValues")
                fail(v, "unexpected <" + qname(v) + "> in <" + qname(b) + ">");
            for (const xmlNode* set : children(v)) {
                if (name_of(set) != "ParameterSet")
                    fail(set, "expected <ssv:ParameterSet> in <" + qname(v) + ">");
                for (const xmlNode* params : children(set)) {
                    if (name_of(params) == "Annotations") {
                        annotations(params);
                        continue;
                    }
                    if (name_of(params) != "Parameters")
                        fail(params, "unexpected <" + qname(params) + "> in <ssv:ParameterSet>");
                    for (const xmlNode* p : children(params)) {
                        if (name_of(p) != "Parameter")
                            fail(p, "unexpected <" + qname(p) + "> in <ssv:Parameters>");
                        ssp_parameter sp;
                        sp.variable = prefix + required(p, "name");
                        sp.line = xmlGetLineNo(p);
                        const xmlNode* typed = nullptr;
                        for (const xmlNode* t : children(p)) {
                            const std::string tn = name_of(t);
                            if (tn == "Real" || tn == "Integer" || tn == "Boolean" || tn == "String" ||
                                tn == "Enumeration") {
                                if (typed != nullptr)
                                    fail(t, "parameter '" + sp.variable + "' has two values");
                                typed = t;
                            } else if (tn == "Binary") {
                                outside(t, "binary parameter values");
                            } else if (tn != "Annotations") {
                                fail(t, "unexpected <" + qname(t) + "> in <ssv:Parameter>");
                            }
                        }
                        if (typed == nullptr)
                            fail(p, "parameter '" + sp.variable + "' has no value element");
                        sp.type = name_of(typed);
                        sp.text = required(typed, "value");
                        c.parameters.push_back(std::move(sp));
                    }
                }
            }
        }
    }
}

void ssd_parser::component(const xmlNode* n) {
    ssp_component c;
    c.line = xmlGetLineNo(n);
    c.name = required(n, "name");
    c.source = required(n, "source");
    if (auto type = attribute(n, "type"); type && *type != "application/x-fmu-sharedlibrary")
        outside(n, "a component of type '" + *type + "'; only FMUs are supported");
    if (auto impl = attribute(n, "implementation"); impl && *impl != "CoSimulation" && *impl != "any")
        outside(n, "implementation '" + *impl + "'; only CoSimulation is supported");
    c.path = resolve_source(n, c.source);
    for (const auto& other : out_.components)
        if (other.name == c.name)
            fail(n, "duplicate component name '" + c.name + "'");
    for (const xmlNode* e : children(n)) {
        const std::string name = name_of(e);
        if (name == "Connectors") {
            for (const xmlNode* k : children(e)) {
                if (name_of(k) != "Connector")
                    fail(k, "unexpected <" + qname(k) + "> in <" + qname(e) + ">");
                c.connectors.push_back(required(k, "name"));
                for (const xmlNode* kk : children(k))
                    if (name_of(kk) == "ConnectorGeometry")
                        notice(kk, "graphical element");
            }
        } else if (name == "ParameterBindings") {
            parameter_bindings(e, c);
        } else if (name == "ElementGeometry") {
            notice(e, "graphical element");
        } else if (name == "Annotations") {
            annotations(e);
        } else {
            fail(e, "unexpected <" + qname(e) + "> in <" + qname(n) + ">");
        }
    }
    out_.components.push_back(std::move(c));
}

void ssd_parser::system_element(const xmlNode* n) {
    out_.name = required(n, "name");
    std::set<std::string> system_connectors;
    for (const xmlNode* e : children(n)) {
        const std::string name = name_of(e);
        if (name == "Elements") {
            for (const xmlNode* el : children(e)) {
                const std::string en = name_of(el);
                if (en == "Component")
                    component(el);
                else if (en == "System")
                    outside(el, "nested systems");
                else if (en == "SignalDictionaryReference")
                    outside(el, "signal dictionaries");
                else
                    fail(el, "unexpected <" + qname(el) + "> in <" + qname(e) + ">");
            }
        } else if (name == "Connections") {
            for (const xmlNode* c : children(e)) {
                if (name_of(c) != "Connection")
                    fail(c, "unexpected <" + qname(c) + "> in <" + qname(e) + ">");
                ssp_connection conn;
                conn.line = xmlGetLineNo(c);
                const auto start = attribute(c, "startElement").value_or("");
                const auto end = attribute(c, "endElement").value_or("");
                if (start.empty() || end.empty())
                    outside(c, "a connection to a connector of the system itself");
                conn.start = {start, required(c, "startConnector")};
                conn.end = {end, required(c, "endConnector")};
                for (const xmlNode* t : children(c)) {
                    const std::string tn = name_of(t);
                    if (tn == "ConnectionGeometry")
                        notice(t, "graphical element");
                    else if (tn == "Annotations")
                        annotations(t);
                    else if (tn.find("Transformation") != std::string::npos)
                        outside(t, "connection transformations");
                    else
                        fail(t, "unexpected <" + qname(t) + "> in <" + qname(c) + ">");
                }
                out_.connections.push_back(std::move(conn));
            }
        } else if (name == "Connectors") {
            notice(e, "connectors of the top-level system; nothing outside it can connect to them");
        } else if (name == "ParameterBindings") {
            outside(e, "parameter bindings of the system itself");
        } else if (name == "SignalDictionaries") {
            outside(e, "signal dictionaries");
        } else if (name == "SystemGeometry" || name == "GraphicalElements" || name == "ElementGeometry") {
            notice(e, "graphical element");
        } else if (name == "Annotations") {
            annotations(e);
        } else {
            fail(e, "unexpected <" + qname(e) + "> in <" + qname(n) + ">");
        }
    }
}

void ssd_parser::run() {
    const xmlNode* root = doc_.root();
    if (name_of(root) != "SystemStructureDescription")
        fail(root, "root element is <" + qname(root) + ">, expected <ssd:SystemStructureDescription>");
    const std::string version = required(root, "version");
    if (version != "1.0")
        fail(root, "SSP version '" + version + "' is not supported (only 1.0)");
    required(root, "name");
    const xmlNode* sys = nullptr;
    for (const xmlNode* e : children(root)) {
        const std::string name = name_of(e);
        if (name == "System") {
            if (sys != nullptr)
                fail(e, "more than one <ssd:System>");
            sys = e;
            system_element(e);
        } else if (name == "DefaultExperiment") {
            out_.start_time = real_attr(e, "startTime");
            out_.stop_time = real_attr(e, "stopTime");
            for (const xmlNode* a : children(e))
                if (name_of(a) == "Annotations")
                    annotations(a);
                else
                    fail(a, "unexpected <" + qname(a) + "> in <" + qname(e) + ">");
        } else if (name == "Units") {
            notice(e, "unit definitions are not used for conversions");
        } else if (name == "Enumerations") {
            notice(e, "enumeration definitions; the FMUs' own are used");
        } else if (name == "Annotations") {
            annotations(e);
        } else if (name == "MetaData" || name == "Signature") {
            notice(e, "metadata");
        } else {
            fail(e, "unexpected <" + qname(e) + "> in <" + qname(root) + ">");
        }
    }
    if (sys == nullptr)
        fail(root, "no <ssd:System>");
}

bool has_extension(const std::filesystem::path& p, const char* ext) {
    std::string e = p.extension().string();
    for (char& ch : e)
        ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return e == ext;
}

} // namespace

system_file read_system_file(const std::filesystem::path& file) {
    system_file sf;
    sf.file = file;
    if (has_extension(file, ".ssp")) {
        sf.archive = std::make_unique<extracted_archive>(file, "SystemStructure.ssd");
        sf.display = file.string() + "/SystemStructure.ssd";
        ssd_parser(sf.archive->root() / "SystemStructure.ssd", sf.display, sf.archive->root(), true, sf)
            .run();
    } else if (has_extension(file, ".ssd")) {
        sf.display = file.string();
        ssd_parser(file, sf.display, file.parent_path(), false, sf).run();
    } else {
        throw error(errc::usage, file.string() + ": expected a .ssd or .ssp file");
    }
    return sf;
}

system_structure build_system(
    const system_file& sf,
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe) {
    system_structure sys;
    auto at = [&](long line, const error& e) {
        return error(e.code(), sf.display + ":" + std::to_string(line) + ": " + e.what());
    };
    for (const auto& c : sf.components) {
        std::shared_ptr<const model_description> md;
        try {
            md = describe(c.path);
        } catch (const error& e) {
            throw error(e.code(), sf.display + ":" + std::to_string(c.line) + ": component '" + c.name +
                                      "': " + e.what());
        }
        try {
            sys.add_instance(c.name, md);
            for (const auto& k : c.connectors)
                if (md->find(k) == nullptr)
                    throw error(errc::invalid_connection, "component '" + c.name +
                                                              "' declares the connector '" + k +
                                                              "', which its FMU does not have");
        } catch (const error& e) {
            throw at(c.line, e);
        }
        for (const auto& p : c.parameters) {
            try {
                const scalar_variable* v = md->find(p.variable);
                if (v == nullptr)
                    throw error(errc::invalid_connection,
                                "component '" + c.name + "' has no variable '" + p.variable + "' to bind");
                if (p.type != to_string(v->type) && !(p.type == "Integer" && v->type == var_type::real))
                    throw error(errc::invalid_connection, c.name + "." + p.variable + " is " +
                                                              to_string(v->type) +
                                                              ", the binding gives ssv:" + p.type);
                sys.set_parameter({c.name, p.variable},
                                  parse_value(*v, *md, p.text, c.name + "." + p.variable));
            } catch (const error& e) {
                throw at(p.line, error(errc::invalid_connection, e.what()));
            }
        }
    }
    for (const auto& conn : sf.connections) {
        try {
            sys.connect(conn.start, conn.end);
        } catch (const error& e) {
            throw at(conn.line, e);
        }
    }
    return sys;
}

} // namespace flm::master
