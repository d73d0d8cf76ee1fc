#pragma once
// Exceptions of flm::design. Nothing in this library aborts: it runs inside FMUs, where only the FMI
// boundary may turn a failure into fmi2Error (STYLE.md 6.1, 6.5).

#include <stdexcept>
#include <string>

namespace flm::design {

/// A design problem that is well formed but cannot be solved (not stabilisable, no stabilising Riccati
/// solution, gamma infeasible, ...). The message names what failed and what to check.
class design_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {
/// Throws std::invalid_argument "flm::design::<function>: precondition '<condition>' failed: <hint>".
[[noreturn]] void throw_precondition_failed(const char* function, const char* condition,
                                            const std::string& hint);
} // namespace detail

} // namespace flm::design

/// DRAKE_THROW_UNLESS-style precondition check that throws std::invalid_argument naming the failed
/// condition (never eigen_assert / abort). Use it BEFORE any dynamic-size Eigen operation on the operands.
#define FLM_DESIGN_THROW_UNLESS(condition, hint)                                                             \
    do {                                                                                                     \
        if (!(condition)) {                                                                                  \
            ::flm::design::detail::throw_precondition_failed(__func__, #condition, (hint));                  \
        }                                                                                                    \
    } while (false)
