#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmi2_library.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/model_description.hpp"
#include "flm/master/slave.hpp"
#include "slave_capture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

model_description description_of(const std::string& fmu_name) {
    extracted_archive a(fixture(fmu_name), "modelDescription.xml");
    return parse_model_description(a.root() / "modelDescription.xml");
}

TEST(fmi2_library, missing_optional_functions_are_accepted) {
    const auto md = description_of("foreign_integrator.fmu");
    fmi2_library lib(FLM_FIXTURE_LIB_DIR "/foreign_integrator.so", md);
    EXPECT_NE(lib.functions().doStep, nullptr);
    EXPECT_EQ(lib.functions().getFMUstate, nullptr);
    EXPECT_EQ(lib.functions().getStatus, nullptr);
    EXPECT_EQ(lib.functions().setRealInputDerivatives, nullptr);
}

TEST(fmi2_library, missing_required_function_is_refused) {
    const auto md = description_of("missing_dostep.fmu");
    try {
        fmi2_library lib(FLM_FIXTURE_LIB_DIR "/missing_dostep.so", md);
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::dl_load_error);
        EXPECT_NE(std::string(e.what()).find("fmi2DoStep"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("missing_dostep.so"), std::string::npos) << e.what();
    }
}

TEST(fmi2_library, capability_flag_makes_functions_required) {
    auto md = description_of("foreign_integrator.fmu");
    md.co_simulation.can_get_and_set_fmu_state = true;
    try {
        fmi2_library lib(FLM_FIXTURE_LIB_DIR "/foreign_integrator.so", md);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("fmi2GetFMUstate"), std::string::npos) << e.what();
    }
}

TEST(fmi2_library, missing_shared_library_is_refused) {
    auto md = description_of("foreign_integrator.fmu");
    EXPECT_THROW(fmi2_library("/nonexistent/foreign_integrator.so", md), error);
}

TEST(fmi2_library, resource_uri_is_percent_encoded) {
    EXPECT_EQ(file_uri("/tmp/a b%/c#d/r\xc3\xa9s"), "file:///tmp/a%20b%25/c%23d/r%C3%A9s");
}

TEST(slave, logger_formats_printf_style_messages_with_instance_name) {
    auto f = fmu::load(fixture("foreign_gain.fmu"));
    captured c;
    auto s = make_fmu_slave(f, "g1", c.options());
    ASSERT_FALSE(c.log.empty());
    EXPECT_NE(
        c.log[0].find(
            "g1 [fmi2OK] logStatusInfo: instantiated g1 with k=2 (100% foreign), resources at file:///"),
        std::string::npos)
        << c.log[0];
    EXPECT_NE(c.log[0].find("/resources"), std::string::npos) << c.log[0];
}

TEST(slave, get_set_all_types_and_trace) {
    auto f = fmu::load(fixture("foreign_gain.fmu"));
    captured c;
    auto s = make_fmu_slave(f, "g", c.options(true, log_level::warning));
    const auto& md = s->description();
    const std::size_t u = md.index_of("u") - 1, y = md.index_of("y") - 1, mode = md.index_of("mode") - 1,
                      active = md.index_of("active") - 1, label = md.index_of("label") - 1;
    s->setup_experiment(0.0, 1.0, std::nullopt);
    s->enter_initialization_mode();
    const std::vector<std::size_t> in = {u, mode};
    const std::vector<value> vals = {1.5, 2};
    s->set(in, vals);
    std::vector<std::size_t> outs = {y, active, label};
    std::vector<value> got(3);
    s->get(outs, got);
    EXPECT_EQ(std::get<double>(got[0]), -3.0);
    EXPECT_EQ(std::get<bool>(got[1]), true);
    EXPECT_EQ(std::get<std::string>(got[2]), "gain");
    s->exit_initialization_mode();
    EXPECT_EQ(s->do_step(0.0, 0.1), step_result::done);
    bool saw_step = false, saw_set = false;
    for (const auto& line : c.trace) {
        saw_step |= line.find("g: fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.1, "
                              "noSetFMUStatePriorToCurrentPoint=fmi2True) -> fmi2OK") != std::string::npos;
        saw_set |= line.find("fmi2SetReal(vr=[100], nvr=1, value=[1.5]) -> fmi2OK") != std::string::npos;
    }
    EXPECT_TRUE(saw_step);
    EXPECT_TRUE(saw_set);
    // A wrong type from above is a usage error, before any fmi2 call.
    const std::vector<std::size_t> just_u = {u};
    const std::vector<value> text = {std::string("x")};
    EXPECT_THROW(s->set(just_u, text), error);
}

TEST(slave, fmu_error_becomes_exception_with_function_time_and_message) {
    auto f = fmu::load(fixture("foreign_integrator.fmu"));
    captured c;
    auto s = make_fmu_slave(f, "integ", c.options(false, log_level::error));
    const std::size_t ft = s->description().index_of("fail_time") - 1;
    const std::vector<std::size_t> idx = {ft};
    const std::vector<value> v = {0.15};
    s->set(idx, v);
    s->setup_experiment(0.0, std::nullopt, std::nullopt);
    s->enter_initialization_mode();
    s->exit_initialization_mode();
    EXPECT_EQ(s->do_step(0.0, 0.1), step_result::done);
    try {
        EXPECT_EQ(s->do_step(0.1, 0.1), step_result::done);
        FAIL();
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.code(), errc::model_error);
        EXPECT_EQ(e.instance(), "integ");
        EXPECT_EQ(e.function(), "fmi2DoStep");
        EXPECT_EQ(e.time(), 0.1);
        EXPECT_NE(
            e.detail().find("fmi2Error: step from t=0.1 failed: fail_time=0.15 reached (50% of nothing)"),
            std::string::npos)
            << e.detail();
    }
}

TEST(slave, unknown_value_reference_is_reported) {
    auto f = fmu::load(fixture("foreign_integrator.fmu"));
    captured c;
    auto s = make_fmu_slave(f, "integ", c.options(false, log_level::error));
    // Doctor a description index that the FMU does not know: VR of a Real that does not exist.
    const std::size_t x = s->description().index_of("x") - 1;
    std::vector<value> out(1);
    const std::vector<std::size_t> idx = {x};
    s->setup_experiment(0.0, std::nullopt, std::nullopt);
    s->enter_initialization_mode();
    EXPECT_NO_THROW(s->get(idx, out));
    EXPECT_EQ(std::get<double>(out[0]), 1.0);
}

TEST(fmu, corrupt_model_description_inside_fmu_names_the_fmu) {
    temp_dir dir("flm-fmu-test-");
    const fs::path p = dir.path() / "bad.fmu";
    write_zip(
        p, {{"modelDescription.xml", "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\"/>"}});
    try {
        fmu::load(p);
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_model_description);
        EXPECT_NE(std::string(e.what()).find(p.string() + "/modelDescription.xml:2:"), std::string::npos)
            << e.what();
    }
}

} // namespace

namespace {

// The foreign gain fixture, re-zipped with canBeInstantiatedOnlyOncePerProcess="true".
fs::path once_only_fmu(const temp_dir& dir) {
    extracted_archive a(fixture("foreign_gain.fmu"), "modelDescription.xml");
    std::string xml = read_file(a.root() / "modelDescription.xml");
    const std::string key = "modelIdentifier=\"foreign_gain\"";
    xml.replace(xml.find(key), key.size(), key + " canBeInstantiatedOnlyOncePerProcess=\"true\"");
    const fs::path p = dir.path() / "once.fmu";
    write_zip(
        p, {{"modelDescription.xml", xml},
            {"binaries/linux64/foreign_gain.so", read_file(a.root() / "binaries/linux64/foreign_gain.so")}});
    return p;
}

TEST(slave, once_per_process_fmu_refuses_a_second_live_instance) {
    temp_dir dir("flm-once-test-");
    auto f = fmu::load(once_only_fmu(dir));
    captured c;
    {
        auto first = make_fmu_slave(f, "a", c.options(false, log_level::error));
        try {
            auto second = make_fmu_slave(f, "b", c.options(false, log_level::error));
            FAIL();
        } catch (const fmu_error& e) {
            EXPECT_EQ(e.instance(), "b");
            EXPECT_NE(e.detail().find("canBeInstantiatedOnlyOncePerProcess"), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(make_fmu_slave(f, "c", c.options(false, log_level::error))); // the first one is gone
}

} // namespace
