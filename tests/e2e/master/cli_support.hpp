#pragma once
// The e2e tests' harness: runs the built flm-cosim in a private temporary folder and reads back its
// exit code, stdout, stderr and CSV files.

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <gtest/gtest.h>

#include "../../unit/master/test_support.hpp"
#include "flm/master/fmu_archive.hpp"

namespace flm::master::test {

struct result {
    int code = -1;
    std::string out;
    std::string err;
};

class cli : public ::testing::Test {
protected:
    temp_dir dir_{"flm-cli-test-"};

    result run(const std::string& args) {
        const std::string cmd =
            "cd '" + dir_.path().string() + "' && '" FLM_COSIM "' " + args + " > stdout.txt 2> stderr.txt";
        const int status = std::system(cmd.c_str());
        result r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = read_file(dir_.path() / "stdout.txt");
        r.err = read_file(dir_.path() / "stderr.txt");
        std::filesystem::remove(dir_.path() / "stdout.txt");
        std::filesystem::remove(dir_.path() / "stderr.txt");
        return r;
    }
    static std::string fx(const std::string& name) { return "'" + fixture(name).string() + "'"; }
    std::filesystem::path path(const std::string& name) const { return dir_.path() / name; }

    // CSV as rows of fields.
    std::vector<std::vector<std::string>> csv(const std::string& name) const {
        std::vector<std::vector<std::string>> rows;
        std::istringstream in(read_file(path(name)));
        std::string line;
        while (std::getline(in, line)) {
            std::vector<std::string> fields;
            std::istringstream ls(line);
            std::string f;
            while (std::getline(ls, f, ','))
                fields.push_back(f);
            rows.push_back(fields);
        }
        return rows;
    }
};

} // namespace flm::master::test
