#include "flm/master/ssp_reader.hpp"

#include <cctype>
#include <set>
#include <tuple>

#include "flm/master/errors.hpp"
#include "flm/master/input_file.hpp"
#include "flm/master/number_format.hpp"
#include "ssp_xml.hpp"

namespace flm::master {

using detail::attribute;
using detail::children;
using detail::name_of;
using detail::qname;
using detail::ssp_base;
using detail::ssp_file;

namespace {

constexpr std::size_t max_system_depth = 32; // nested ssd:System levels; far beyond any real file

std::string qualify(const std::string& system, const std::string& name) {
    return system.empty() ? name : system + "." + name;
}

class ssd_parser {
public:
    ssd_parser(const std::filesystem::path& ssd, const std::string& display, ssp_base base, system_file& out)
        : file_(ssd, display, out.notices, noticed_), base_(std::move(base)), out_(out) {}

    void run();

private:
    void annotations(const xmlNode* n, ssp_component* component, bool experiment);
    void osp_annotation(const xmlNode* a, ssp_component* component, bool experiment);
    void system_element(const xmlNode* n, const std::string& name, std::size_t depth);
    void connectors(const xmlNode* n, std::vector<ssp_connector>& out);
    void component(const xmlNode* n, const std::string& system, std::set<std::string>& names);
    void parameter_bindings(const xmlNode* n, std::vector<ssp_binding>& out);
    void connection(const xmlNode* c, const std::string& system, const std::set<std::string>& names);
    ssp_transformation transformation(const xmlNode* t);
    void element_name(const xmlNode* n, const std::string& name, std::set<std::string>& names);
    /// A file the .ssd refers to must be a regular file; the error names the referring element.
    void referenced_file(const xmlNode* n, const std::filesystem::path& path, const std::string& what,
                         const char* kind) const {
        try {
            check_input_file(path, errc::bad_system, kind);
        } catch (const error& e) {
            file_.fail(n, what + ": " + e.what());
        }
    }

    std::set<std::string> noticed_; // before file_: shared with every file this system refers to
    ssp_file file_;
    ssp_base base_;
    system_file& out_;
};

void ssd_parser::annotations(const xmlNode* n, ssp_component* component, bool experiment) {
    for (const xmlNode* a : children(n)) {
        if (name_of(a) != "Annotation")
            file_.unexpected(a, n);
        const std::string type = file_.required(a, "type");
        if (type == "com.opensimulationplatform") {
            osp_annotation(a, component, experiment);
            continue;
        }
        if (type != "org.flm-fmu") {
            file_.notice(a, "annotation of type '" + type + "'");
            continue;
        }
        for (const xmlNode* e : children(a))
            if (auto h = file_.real_attr(e, "stepSize")) {
                if (!(*h > 0))
                    file_.fail(e, "stepSize must be positive");
                out_.step_size = h;
            }
    }
}

// OSP's annotations (libcosim): the base step of its fixed-step algorithm in the DefaultExperiment, a
// step size hint per component (from which libcosim derives a per-component step-size factor).
void ssd_parser::osp_annotation(const xmlNode* a, ssp_component* component, bool experiment) {
    for (const xmlNode* e : children(a)) {
        const std::string en = name_of(e);
        if (experiment && en == "Algorithm") {
            for (const xmlNode* alg : children(e)) {
                if (name_of(alg) != "FixedStepAlgorithm")
                    file_.outside(alg, "an OSP co-simulation algorithm other than osp:FixedStepAlgorithm");
                const auto h = file_.real_attr(alg, "baseStepSize");
                if (!h)
                    file_.fail(alg, "<" + qname(alg) + "> lacks the required attribute 'baseStepSize'");
                if (!(*h > 0))
                    file_.fail(alg, "baseStepSize must be positive");
                out_.osp_step_size = h;
            }
        } else if (component != nullptr && en == "StepSizeHint") {
            const auto h = file_.real_attr(e, "value");
            if (!h || !(*h > 0))
                file_.fail(e, "<" + qname(e) + "> needs a positive 'value'");
            component->osp_step_size_hint = h;
        } else {
            file_.notice(e, "OSP annotation content other than osp:Algorithm and osp:StepSizeHint");
        }
    }
}

void ssd_parser::element_name(const xmlNode* n, const std::string& name, std::set<std::string>& names) {
    if (name.find('.') != std::string::npos)
        file_.fail(n, "element name '" + name +
                          "' contains '.', which separates the levels of flattened names (sub.comp.var)");
    if (!names.insert(name).second)
        file_.fail(n, "duplicate element name '" + name + "'");
}

void ssd_parser::connectors(const xmlNode* n, std::vector<ssp_connector>& out) {
    for (const xmlNode* k : children(n)) {
        if (name_of(k) != "Connector")
            file_.unexpected(k, n);
        ssp_connector c;
        c.name = file_.required(k, "name");
        c.kind = attribute(k, "kind").value_or("");
        c.line = xmlGetLineNo(k);
        for (const xmlNode* t : children(k)) {
            const std::string tn = name_of(t);
            // ssc:Binary: an FMI 3.0 Binary variable's (its mime-type is not checked).
            if (tn == "Real" || tn == "Integer" || tn == "Boolean" || tn == "String" || tn == "Enumeration" ||
                tn == "Binary") {
                if (!c.type.empty())
                    file_.fail(t, "connector '" + c.name + "' has two types");
                c.type = tn;
                if (tn == "Real")
                    c.unit = attribute(t, "unit").value_or("");
            } else if (tn == "ConnectorGeometry") {
                file_.notice(t, "graphical element");
            } else if (tn != "Annotations") {
                file_.unexpected(t, k);
            }
        }
        out.push_back(std::move(c));
    }
}

void ssd_parser::parameter_bindings(const xmlNode* n, std::vector<ssp_binding>& out) {
    for (const xmlNode* b : children(n)) {
        if (name_of(b) != "ParameterBinding")
            file_.unexpected(b, n);
        if (auto type = attribute(b, "type"); type && *type != "application/x-ssp-parameter-set")
            file_.outside(b, "a parameter source of type '" + *type + "'");
        if (auto base = attribute(b, "sourceBase"); base && *base != "SSD")
            file_.outside(b, "sourceBase=\"" + *base + "\"; only sources relative to the .ssd are supported");
        const std::string prefix = attribute(b, "prefix").value_or("");
        ssp_binding binding;
        binding.file = file_.display();
        binding.line = xmlGetLineNo(b);
        // The values first (from `source` or inline), then the mapping that renames them.
        if (auto source = attribute(b, "source")) {
            for (const xmlNode* v : children(b))
                if (name_of(v) == "ParameterValues")
                    file_.fail(v, "a binding with 'source' may not also give <ssd:ParameterValues>");
            const auto [path, display] = base_.resolve(file_, b, *source, "parameter source");
            referenced_file(b, path, "parameter source '" + *source + "'", "a parameter set file (.ssv)");
            out_.parameter_files.push_back(path);
            ssp_file ssv(path, display, out_.notices, noticed_);
            detail::read_parameter_set(ssv, ssv.root(), prefix, binding);
            binding.source = *source;
        }
        for (const xmlNode* v : children(b)) {
            if (name_of(v) != "ParameterValues")
                continue;
            for (const xmlNode* set : children(v))
                detail::read_parameter_set(file_, set, prefix, binding);
        }
        for (const xmlNode* v : children(b)) {
            const std::string vn = name_of(v);
            if (vn == "ParameterValues")
                continue;
            if (vn == "Annotations") {
                annotations(v, nullptr, false);
                continue;
            }
            if (vn == "MetaData" || vn == "Signature") {
                file_.notice(v, "metadata");
                continue;
            }
            if (vn != "ParameterMapping")
                file_.unexpected(v, b);
            if (auto type = attribute(v, "type"); type && *type != "application/x-ssp-parameter-mapping")
                file_.outside(v, "a parameter mapping of type '" + *type + "'");
            if (auto base = attribute(v, "sourceBase"); base && *base != "SSD")
                file_.outside(v, "sourceBase=\"" + *base +
                                     "\"; only sources relative to the .ssd are supported");
            if (auto source = attribute(v, "source")) {
                const auto [path, display] = base_.resolve(file_, v, *source, "parameter mapping source");
                referenced_file(v, path, "parameter mapping source '" + *source + "'",
                                "a parameter mapping file (.ssm)");
                out_.parameter_files.push_back(path);
                ssp_file ssm(path, display, out_.notices, noticed_);
                detail::apply_mapping(ssm, ssm.root(), detail::read_parameter_mapping(ssm, ssm.root()),
                                      binding);
            } else {
                for (const xmlNode* m : children(v))
                    detail::apply_mapping(file_, m, detail::read_parameter_mapping(file_, m), binding);
            }
        }
        out.push_back(std::move(binding));
    }
}

void ssd_parser::component(const xmlNode* n, const std::string& system, std::set<std::string>& names) {
    ssp_component c;
    c.line = xmlGetLineNo(n);
    const std::string local = file_.required(n, "name");
    element_name(n, local, names);
    c.name = qualify(system, local);
    c.system = system;
    if (auto type = attribute(n, "type"); type && *type != "application/x-fmu-sharedlibrary")
        file_.outside(n, "a component of type '" + *type + "'; only FMUs are supported");
    if (auto impl = attribute(n, "implementation"); impl && *impl != "CoSimulation" && *impl != "any")
        file_.outside(n, "implementation '" + *impl + "'; only CoSimulation is supported");
    c.source = file_.required(n, "source");
    std::tie(c.path, c.display) = base_.resolve(file_, n, c.source, "component source");
    for (const xmlNode* e : children(n)) {
        const std::string name = name_of(e);
        if (name == "Connectors")
            connectors(e, c.connectors);
        else if (name == "ParameterBindings")
            parameter_bindings(e, c.bindings);
        else if (name == "ElementGeometry")
            file_.notice(e, "graphical element");
        else if (name == "Annotations")
            annotations(e, &c, false);
        else if (name == "MetaData" || name == "Signature")
            file_.notice(e, "metadata");
        else
            file_.unexpected(e, n);
    }
    out_.components.push_back(std::move(c));
}

ssp_transformation ssd_parser::transformation(const xmlNode* t) {
    ssp_transformation x;
    x.line = xmlGetLineNo(t);
    const std::string tn = name_of(t);
    if (tn == "LinearTransformation") {
        x.type = ssp_transformation::kind::linear;
        x.factor = file_.real_attr(t, "factor").value_or(1.0);
        x.offset = file_.real_attr(t, "offset").value_or(0.0);
        return x;
    }
    x.type = tn == "BooleanMappingTransformation" ? ssp_transformation::kind::boolean_map
                                                  : ssp_transformation::kind::integer_map;
    for (const xmlNode* e : children(t)) {
        if (name_of(e) == "Annotations")
            continue;
        if (name_of(e) != "MapEntry")
            file_.unexpected(e, t);
        if (!attribute(e, "source") || !attribute(e, "target"))
            file_.fail(e, "<" + qname(e) + "> needs 'source' and 'target'");
        if (x.type == ssp_transformation::kind::boolean_map)
            x.booleans.emplace_back(*file_.bool_attr(e, "source"), *file_.bool_attr(e, "target"));
        else
            x.integers.emplace_back(*file_.int_attr(e, "source"), *file_.int_attr(e, "target"));
    }
    if (x.booleans.empty() && x.integers.empty())
        file_.fail(t, "<" + qname(t) + "> has no <ssc:MapEntry>");
    return x;
}

void ssd_parser::connection(const xmlNode* c, const std::string& system, const std::set<std::string>& names) {
    ssp_connection conn;
    conn.system = system;
    conn.line = xmlGetLineNo(c);
    auto endpoint = [&](const char* element_attr, const char* connector_attr) {
        ssp_endpoint e;
        const auto element = attribute(c, element_attr);
        if (element && names.count(*element) == 0)
            file_.fail(c, std::string(element_attr) + " '" + *element + "' is no element of system '" +
                              (system.empty() ? out_.name : system) + "'");
        e.element = element ? qualify(system, *element) : system;
        e.connector = file_.required(c, connector_attr);
        return e;
    };
    conn.start = endpoint("startElement", "startConnector");
    conn.end = endpoint("endElement", "endConnector");
    conn.suppress_unit_conversion = file_.bool_attr(c, "suppressUnitConversion").value_or(false);
    for (const xmlNode* t : children(c)) {
        const std::string tn = name_of(t);
        if (tn == "LinearTransformation" || tn == "BooleanMappingTransformation" ||
            tn == "IntegerMappingTransformation") {
            if (conn.transformation.type != ssp_transformation::kind::none)
                file_.fail(t, "a connection has at most one transformation");
            conn.transformation = transformation(t);
        } else if (tn == "EnumerationMappingTransformation") {
            file_.outside(t, "enumeration mapping transformations");
        } else if (tn.find("Transformation") != std::string::npos) {
            file_.outside(t, "an unknown connection transformation");
        } else if (tn == "ConnectionGeometry") {
            file_.notice(t, "graphical element");
        } else if (tn == "Annotations") {
            annotations(t, nullptr, false);
        } else {
            file_.unexpected(t, c);
        }
    }
    out_.connections.push_back(std::move(conn));
}

void ssd_parser::system_element(const xmlNode* n, const std::string& name, std::size_t depth) {
    if (depth > max_system_depth)
        file_.fail(n, "systems nested more than " + std::to_string(max_system_depth) + " levels deep");
    const std::size_t index = out_.systems.size(); // out_.systems grows during the recursion: use indices
    out_.systems.push_back({name, depth, {}, {}, xmlGetLineNo(n)});
    std::set<std::string> names;
    std::vector<const xmlNode*> connections;
    for (const xmlNode* e : children(n)) {
        const std::string en = name_of(e);
        if (en == "Elements") {
            for (const xmlNode* el : children(e)) {
                const std::string kind = name_of(el);
                if (kind == "Component") {
                    component(el, name, names);
                } else if (kind == "System") {
                    const std::string local = file_.required(el, "name");
                    element_name(el, local, names);
                    system_element(el, qualify(name, local), depth + 1);
                } else if (kind == "SignalDictionaryReference") {
                    file_.outside(el, "signal dictionaries");
                } else {
                    file_.unexpected(el, e);
                }
            }
        } else if (en == "Connections") {
            for (const xmlNode* c : children(e))
                if (name_of(c) == "Connection")
                    connections.push_back(c);
                else
                    file_.unexpected(c, e);
        } else if (en == "Connectors") {
            std::vector<ssp_connector> list;
            connectors(e, list);
            out_.systems[index].connectors = std::move(list);
        } else if (en == "ParameterBindings") {
            std::vector<ssp_binding> list;
            parameter_bindings(e, list);
            out_.systems[index].bindings = std::move(list);
        } else if (en == "SignalDictionaries") {
            file_.outside(e, "signal dictionaries");
        } else if (en == "SystemGeometry" || en == "GraphicalElements" || en == "ElementGeometry") {
            file_.notice(e, "graphical element");
        } else if (en == "Annotations") {
            annotations(e, nullptr, false);
        } else if (en == "MetaData" || en == "Signature") {
            file_.notice(e, "metadata");
        } else {
            file_.unexpected(e, n);
        }
    }
    for (const xmlNode* c : connections)
        connection(c, name, names);
}

void ssd_parser::run() {
    const xmlNode* root = file_.root();
    if (name_of(root) != "SystemStructureDescription")
        file_.fail(root, "root element is <" + qname(root) + ">, expected <ssd:SystemStructureDescription>");
    const std::string version = file_.required(root, "version");
    if (version != "1.0")
        file_.fail(root, "SSP version '" + version + "' is not supported (only 1.0)");
    file_.required(root, "name");
    const xmlNode* sys = nullptr;
    for (const xmlNode* e : children(root)) {
        const std::string name = name_of(e);
        if (name == "System") {
            if (sys != nullptr)
                file_.fail(e, "more than one <ssd:System>");
            sys = e;
            out_.name = file_.required(e, "name");
            system_element(e, "", 0);
        } else if (name == "DefaultExperiment") {
            out_.start_time = file_.real_attr(e, "startTime");
            out_.stop_time = file_.real_attr(e, "stopTime");
            for (const xmlNode* a : children(e))
                if (name_of(a) == "Annotations")
                    annotations(a, nullptr, true);
                else
                    file_.unexpected(a, e);
        } else if (name == "Units") {
            for (const xmlNode* u : children(e))
                if (name_of(u) == "Unit")
                    out_.units.push_back(detail::read_unit(file_, u));
                else
                    file_.unexpected(u, e);
        } else if (name == "Enumerations") {
            file_.notice(e, "enumeration definitions; the FMUs' own are used");
        } else if (name == "Annotations") {
            annotations(e, nullptr, false);
        } else if (name == "MetaData" || name == "Signature") {
            file_.notice(e, "metadata");
        } else {
            file_.unexpected(e, root);
        }
    }
    if (sys == nullptr)
        file_.fail(root, "no <ssd:System>");
}

bool has_extension(const std::filesystem::path& p, const char* ext) {
    std::string e = p.extension().string();
    for (char& ch : e)
        ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return e == ext;
}

} // namespace

std::string system_file::with_display_names(std::string message) const {
    if (!archive)
        return message; // outside an archive, the path is the name
    for (const auto& c : components) {
        const std::string from = c.path.string();
        for (auto pos = message.find(from); pos != std::string::npos;
             pos = message.find(from, pos + c.display.size()))
            message.replace(pos, from.size(), c.display);
    }
    // Anything else under the extracted folder: name it inside the .ssp too.
    const std::string root = archive->root().string() + "/";
    for (auto pos = message.find(root); pos != std::string::npos; pos = message.find(root, pos))
        message.replace(pos, root.size(), file.string() + ":");
    return message;
}

system_file read_system_file(const std::filesystem::path& file) {
    system_file sf;
    sf.file = file;
    const bool ssp = has_extension(file, ".ssp");
    if (!ssp && !has_extension(file, ".ssd"))
        throw error(errc::usage, file.string() + ": expected a .ssd or .ssp file");
    check_input_file(file, errc::bad_system, ssp ? "a system package (.ssp)" : "a system file (.ssd)");
    if (ssp) {
        sf.archive = std::make_unique<extracted_archive>(file, "SystemStructure.ssd");
        sf.display = file.string() + "/SystemStructure.ssd";
        ssd_parser(sf.archive->root() / "SystemStructure.ssd", sf.display,
                   ssp_base{sf.archive->root(), true, file.string() + ":"}, sf)
            .run();
    } else {
        sf.display = file.string();
        ssd_parser(file, sf.display, ssp_base{file.parent_path(), false, ""}, sf).run();
    }
    return sf;
}

} // namespace flm::master
