#pragma once
// The fuzz entries: one function per input kind, shared by the libFuzzer targets (fuzz_main.cpp)
// and by the regression test that replays tests/fuzz/regressions/<target>/* in the normal trees.
//
// Each entry feeds the bytes through the project's real reader. A clean rejection
// (flm::master::error, or an fmi2 error status) returns normally; anything else is a finding: an
// exception of another type escapes (libFuzzer reports it as a crash), a broken invariant aborts.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace flm::fuzz {

using bytes = std::span<const std::uint8_t>;

/// parse_model_description_text on the bytes.
void model_description(bytes data);
/// extracted_archive on the bytes written as a .fmu; then the extracted tree is checked and its
/// modelDescription.xml parsed. Nothing may remain or appear outside the private scratch folder.
void archive(bytes data);
/// read_system_file on the bytes as a .ssd (or as a .ssp when they start with "PK"), then
/// build_system against built-in model descriptions.
void ssp(bytes data);
/// read_input_csv on the bytes, then input_schedule against a built-in model description with
/// inputs of every type, applied at every row's time.
void input_csv(bytes data);
/// fmi2DeSerializeFMUstate of the plant FMU's code with the bytes; on success fmi2SetFMUstate
/// and one fmi2DoStep, then everything freed.
void fmu_state(bytes data);

/// Entry by target name ("model_description", "archive", "ssp", "input_csv", "fmu_state").
using entry_fn = void (*)(bytes);
entry_fn entry_named(std::string_view name);

} // namespace flm::fuzz
