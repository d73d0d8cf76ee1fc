#pragma once
// A fresh directory under the system temp dir, removed with its contents at scope exit.

#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace flm::paper::test {

class temp_dir {
public:
    explicit temp_dir(const std::string& name) {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                ("flm-paper-" + std::to_string(::getpid()) + "-" + info->name() + "-" + name);
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~temp_dir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    temp_dir(const temp_dir&) = delete;
    temp_dir& operator=(const temp_dir&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

} // namespace flm::paper::test
