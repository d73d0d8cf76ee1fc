#pragma once
// Findings of a reader (rule id, severity, line, message) and the sink they go to. The
// model-description reader reports every violation it sees; its callers decide what to do: the
// master stops at the first finding that makes the description unusable, `flm-cosim check` lists
// them all.

#include <span>
#include <string>
#include <string_view>

namespace flm::master {

enum class severity { warning, error };
/// "WARNING", "ERROR".
const char* to_string(severity s) noexcept;

/// One rule of a catalogue. The id is stable: tools and tests rely on it.
struct rule {
    const char* id;       ///< "MD-012": two letters for the stage, a dash, three digits
    severity level;       ///< the severity of its findings
    const char* title;    ///< one line: what must hold
    const char* standard; ///< one line: the section of the standard it comes from
};

struct diagnostic {
    const rule* violated = nullptr; ///< never null when reported
    long line = 0;                  ///< line in the file, 0 for the file as a whole
    std::string message;            ///< names the variable or element
    /// The description cannot be used as read (the master refuses it). Other findings are
    /// violations an importer can live with, which only `check` reports.
    bool fatal = false;
    /// A valid FMI 3.0 feature the master does not import (clocks, Model Exchange only, ...): fatal
    /// for the master, but no violation of the standard (`check` reports it apart).
    bool not_imported = false;

    const char* rule_id() const noexcept { return violated->id; }
    severity level() const noexcept { return violated->level; }
};

/// Receives the findings in document order. May throw to stop the reader (the master does).
class diagnostics_sink {
public:
    virtual ~diagnostics_sink() = default;
    virtual void report(const diagnostic& d) = 0;
};

/// The rules the model-description reader checks (XS-, MD-, MS- and CS-001), in catalogue order.
std::span<const rule> model_description_rules() noexcept;

} // namespace flm::master
