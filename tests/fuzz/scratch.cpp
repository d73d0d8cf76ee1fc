#include "scratch.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace flm::fuzz {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void die(const std::string& what) {
    std::fprintf(stderr, "flm fuzz: %s\n", what.c_str());
    std::abort();
}
} // namespace

scratch& scratch::get() {
    static scratch instance;
    return instance;
}

scratch::scratch() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/flm-fuzz-XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr)
        die("cannot create " + templ);
    root_ = buf.data();
    // Nested a few levels deep so that a write through "../../.." still lands inside root_.
    tmp_ = root_ / "a" / "b" / "c" / "tmp";
    fs::create_directories(tmp_);
    // Every temp_dir of the master is made under $TMPDIR.
    ::setenv("TMPDIR", tmp_.c_str(), 1);
}

scratch::~scratch() {
    std::error_code ec;
    fs::remove_all(root_, ec);
}

fs::path scratch::write(std::string_view name, bytes data) {
    const fs::path p = tmp_ / std::string(name);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
    if (!out)
        die("cannot write " + p.string());
    return p;
}

void scratch::check_clean() {
    std::error_code ec;
    std::vector<fs::path> inputs;
    for (const auto& e : fs::directory_iterator(tmp_, ec)) {
        if (e.path().filename().string().rfind("input.", 0) == 0 && e.is_regular_file())
            inputs.push_back(e.path());
        else
            die("left behind in the temporary folder: " + e.path().string());
    }
    for (const auto& p : inputs)
        fs::remove(p, ec);
    for (fs::path level = tmp_; level != root_; level = level.parent_path())
        for (const auto& e : fs::directory_iterator(level.parent_path(), ec))
            if (e.path() != level)
                die("written outside the temporary folder: " + e.path().string());
}

} // namespace flm::fuzz
