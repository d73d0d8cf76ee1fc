#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

class archive_test : public ::testing::Test {
protected:
    temp_dir dir_{"flm-archive-test-"};
    fs::path zip(const std::vector<zip_entry>& entries) {
        const fs::path p = dir_.path() / "x.fmu";
        write_zip(p, entries);
        return p;
    }
    // Expects a bad_archive error whose message contains every fragment.
    void expect_refused(const fs::path& p, std::initializer_list<std::string> fragments) {
        try {
            extracted_archive a(p, "modelDescription.xml");
            FAIL() << "accepted " << p;
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_archive);
            const std::string msg = e.what();
            EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
            for (const auto& f : fragments)
                EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
        }
    }
};

TEST_F(archive_test, good_archive_is_extracted_and_removed_afterwards) {
    const auto p = zip({{"modelDescription.xml", "<x/>"},
                        {"binaries/", "", 040755},
                        {"binaries/linux64/m.so", "ELF"},
                        {"resources/data.txt", "hello"}});
    fs::path root;
    {
        extracted_archive a(p, "modelDescription.xml");
        root = a.root();
        EXPECT_EQ(read_file(root / "modelDescription.xml"), "<x/>");
        EXPECT_EQ(read_file(root / "binaries/linux64/m.so"), "ELF");
        EXPECT_EQ(read_file(root / "resources/data.txt"), "hello");
        EXPECT_EQ(fs::status(root).permissions() & fs::perms::others_all, fs::perms::none);
    }
    EXPECT_FALSE(fs::exists(root));
}

// The extraction folder is made in a TMPDIR of the test's own: counting the entries of the shared
// /tmp raced with the other tests that ctest runs at the same time.
TEST_F(archive_test, temp_dir_is_removed_when_extraction_fails) {
    const fs::path p =
        zip({{"modelDescription.xml", "<x/>"}, {"a.txt", "abc", 0100644, 0, 0xFFFFFFFFu, true}});
    const fs::path private_tmp = dir_.path() / "tmp";
    fs::create_directory(private_tmp);
    const char* old = std::getenv("TMPDIR");
    const std::string saved = old != nullptr ? old : "";
    ::setenv("TMPDIR", private_tmp.c_str(), 1);
    expect_refused(p, {"'a.txt'", "corrupt"});
    if (old != nullptr)
        ::setenv("TMPDIR", saved.c_str(), 1);
    else
        ::unsetenv("TMPDIR");
    EXPECT_TRUE(fs::is_empty(private_tmp)) << "left behind in " << private_tmp;
}

TEST_F(archive_test, corrupt_file_is_refused) {
    const fs::path p = dir_.path() / "corrupt.fmu";
    write_file(p, "this is not a zip file at all, just text pretending");
    expect_refused(p, {"not a readable zip"});
}

TEST_F(archive_test, truncated_zip_is_refused) {
    const auto p = zip({{"modelDescription.xml", "<x/>"}});
    std::string bytes = read_file(p);
    write_file(p, bytes.substr(0, bytes.size() - 10));
    expect_refused(p, {});
}

TEST_F(archive_test, path_traversal_is_refused) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"../evil.txt", "x"}}),
                   {"'../evil.txt'", "traversal"});
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"resources/../../evil", "x"}}), {"traversal"});
}

TEST_F(archive_test, absolute_path_is_refused) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"/etc/evil", "x"}}), {"'/etc/evil'", "absolute"});
}

TEST_F(archive_test, symlink_is_refused) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"resources/link", "/etc/passwd", 0120777}}),
                   {"'resources/link'", "symbolic link"});
}

TEST_F(archive_test, duplicate_entry_is_refused) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"modelDescription.xml", "<y/>"}}),
                   {"'modelDescription.xml'", "duplicate"});
}

TEST_F(archive_test, oversized_declared_size_is_refused_before_extraction) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"big.bin", "tiny", 0100644, 0, 0xFFFFFFF0u}}),
                   {"'big.bin'", "exceeds the limit"});
}

TEST_F(archive_test, total_size_limit) {
    const auto p =
        zip({{"modelDescription.xml", "<x/>"}, {"a", std::string(600, 'a')}, {"b", std::string(600, 'b')}});
    archive_limits limits;
    limits.max_total_size = 1000;
    EXPECT_THROW(extracted_archive(p, "modelDescription.xml", limits), error);
    limits.max_total_size = 2000;
    EXPECT_NO_THROW(extracted_archive(p, "modelDescription.xml", limits));
}

TEST_F(archive_test, encrypted_entry_is_refused) {
    expect_refused(zip({{"modelDescription.xml", "<x/>"}, {"secret", "xxxxxxxxxxxxxx", 0100644, 1}}),
                   {"'secret'", "encrypted"});
}

TEST_F(archive_test, missing_model_description_is_refused) {
    expect_refused(zip({{"binaries/linux64/m.so", "ELF"}}), {"missing modelDescription.xml"});
}

TEST_F(archive_test, real_fixture_fmu_extracts) {
    extracted_archive a(fixture("foreign_gain.fmu"), "modelDescription.xml");
    EXPECT_TRUE(fs::exists(a.root() / "binaries/linux64/foreign_gain.so"));
}

} // namespace
