// flm_unpack_fmu FMU DIR: unpacks an FMU for the Windows build of the suites (which has neither
// libzip nor libxml2) and writes DIR/flat_description.txt from its modelDescription.xml with the
// harness's own reader.

#include <cstdio>
#include <exception>
#include <fstream>

#include "fmu_harness.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: flm_unpack_fmu FMU DIR\n");
        return 2;
    }
    try {
        flm::protocol::extract(argv[1], argv[2]);
        const auto md = flm::protocol::read_description(std::string(argv[2]) + "/modelDescription.xml");
        std::ofstream out(std::string(argv[2]) + "/flat_description.txt", std::ios::trunc);
        flm::protocol::write_flat_description(md, out);
        if (!out)
            throw std::runtime_error("cannot write the flat description into " + std::string(argv[2]));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "flm_unpack_fmu: %s: %s\n", argv[1], e.what());
        return 1;
    }
    return 0;
}
