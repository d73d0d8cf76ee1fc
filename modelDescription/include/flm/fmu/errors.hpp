#pragma once
// Exceptions a model or the framework throws; only the fmi2 entry points turn them into statuses.

#include <stdexcept>

namespace flm::fmu {

/// A bad call or a failure the instance cannot continue from: fmi2Error.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The model is corrupted beyond repair: fmi2Fatal.
class fatal_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The step could not be completed but the instance is intact: fmi2Discard.
class discard : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// An illegal variable declaration (a model author's mistake, caught by the build's tests).
class declaration_error : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

} // namespace flm::fmu
