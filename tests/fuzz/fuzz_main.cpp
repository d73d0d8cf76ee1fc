// The libFuzzer target of one entry; FLM_FUZZ_ENTRY names it (set per target in CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    flm::fuzz::FLM_FUZZ_ENTRY(flm::fuzz::bytes(data, size));
    return 0;
}
