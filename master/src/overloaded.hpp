#pragma once
// The usual visitor helper for std::visit over several lambdas.

namespace flm::master::detail {

template <class... F> struct overloaded : F... { using F::operator()...; };
// clang 14 has no aggregate deduction for this (P1816): the guide keeps both compilers happy.
template <class... F> overloaded(F...) -> overloaded<F...>;

} // namespace flm::master::detail
