// fmuResourceLocation URIs to local paths, in both path styles (the win64 DLLs decode with the
// Windows one: file:///C:/x must become C:/x, not /C:/x).

#include <gtest/gtest.h>

#include "flm/fmu/file_uri.hpp"

namespace {

using flm::fmu::local_path_of_file_uri;
using flm::fmu::path_style;

TEST(file_uri, posix_paths) {
    EXPECT_EQ(local_path_of_file_uri("file:///tmp/res%20dir/", path_style::posix), "/tmp/res dir/");
    EXPECT_EQ(local_path_of_file_uri("file://localhost/tmp/x", path_style::posix), "/tmp/x");
    EXPECT_EQ(local_path_of_file_uri("file:/tmp", path_style::posix), "/tmp");
    EXPECT_EQ(local_path_of_file_uri("file:///C:/x", path_style::posix), "/C:/x"); // a POSIX folder named C:
    EXPECT_EQ(local_path_of_file_uri("file://server/share", path_style::posix), "");
}

TEST(file_uri, windows_drive_letters_lose_the_leading_slash) {
    EXPECT_EQ(local_path_of_file_uri("file:///C:/x", path_style::windows), "C:/x");
    EXPECT_EQ(local_path_of_file_uri("file:///c:/Program%20Files/fmu/resources", path_style::windows),
              "c:/Program Files/fmu/resources");
    EXPECT_EQ(local_path_of_file_uri("file://localhost/D:/r", path_style::windows), "D:/r");
    EXPECT_EQ(local_path_of_file_uri("file:/Z:/work", path_style::windows), "Z:/work");
    EXPECT_EQ(local_path_of_file_uri("file:///C|/x", path_style::windows), "C:/x");
    EXPECT_EQ(local_path_of_file_uri("file:///C%3A/x", path_style::windows), "C:/x");
    EXPECT_EQ(local_path_of_file_uri("file://server/share/r", path_style::windows), "//server/share/r");
}

TEST(file_uri, what_is_not_a_local_file_gives_an_empty_path) {
    for (const auto style : {path_style::posix, path_style::windows}) {
        EXPECT_EQ(local_path_of_file_uri(nullptr, style), "");
        EXPECT_EQ(local_path_of_file_uri("", style), "");
        EXPECT_EQ(local_path_of_file_uri("http://example.org/r", style), "");
        EXPECT_EQ(local_path_of_file_uri("C:/x", style), "");
    }
    // A broken escape stays as it is.
    EXPECT_EQ(local_path_of_file_uri("file:///a%2", path_style::posix), "/a%2");
    EXPECT_EQ(local_path_of_file_uri("file:///a%zz", path_style::posix), "/a%zz");
}

} // namespace
