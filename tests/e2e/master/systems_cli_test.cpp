// End-to-end: SSP systems (nested, parameter files, transformations, units, step sources), input
// files for run and simulate, aliases, time usage errors and the messages about input files.

#include <cmath>
#include <numbers>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

class systems : public cli {
protected:
    /// Copies fixture FMUs next to the .ssd files written in the test folder.
    void copy_fmus(std::initializer_list<const char*> names) {
        for (const char* n : names)
            fs::copy_file(fixture(n), path(n), fs::copy_options::overwrite_existing);
    }
    /// An .ssd in the test folder with `components` and `connections`, step 0.1 to t = 1.
    void write_system(const std::string& name, const std::string& components,
                      const std::string& connections = "", const std::string& experiment_annotations = "") {
        write_file(path(name), "<?xml version=\"1.0\"?>\n"
                               "<ssd:SystemStructureDescription version=\"1.0\" name=\"t\" "
                               "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "
                               "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" "
                               "xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n"
                               "<ssd:System name=\"t\"><ssd:Elements>\n" +
                                   components + "</ssd:Elements><ssd:Connections>\n" + connections +
                                   "</ssd:Connections></ssd:System>\n"
                                   "<ssd:DefaultExperiment startTime=\"0\" stopTime=\"1\">" +
                                   experiment_annotations +
                                   "</ssd:DefaultExperiment></ssd:SystemStructureDescription>\n");
    }
    /// Column `name` of a CSV as numbers.
    std::vector<double> column(const std::string& file, const std::string& name) const {
        const auto rows = csv(file);
        std::vector<double> out;
        const auto it = std::find(rows.at(0).begin(), rows.at(0).end(), name);
        if (it == rows[0].end())
            return out;
        const auto c = static_cast<std::size_t>(it - rows[0].begin());
        for (std::size_t r = 1; r < rows.size(); ++r)
            out.push_back(std::stod(rows[r].at(c)));
        return out;
    }
};

TEST_F(systems, a_nested_system_runs_as_its_flattened_equal) {
    auto r = run("run " + fx("nested.ssd") + " --output-file n.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("n.csv");
    EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "integrator.x", "loop.gain.y", "loop.gain.active",
                                                 "loop.gain.count"}));
    ASSERT_EQ(rows.size(), 12u) << "the step 0.1 of OSP's baseStepSize";
    // The same loop as feedback.ssd, x(1) = 0.9^10 (k = -1 from the sub-system's binding gain.k).
    EXPECT_NEAR(std::stod(rows[11][1]), std::pow(0.9, 10), 1e-12);
    ASSERT_EQ(run("run " + fx("feedback.ssd") + " --output-file f.csv").code, 0);
    EXPECT_EQ(column("n.csv", "integrator.x"), column("f.csv", "integrator.x"));
    // Names of the flattened system in --set and --output-variables.
    r = run("run " + fx("nested.ssd") +
            " --set loop.gain.k=-2 --step-size 0.05 --output-variables integrator.x,loop.gain.k "
            "--output-file s.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NEAR(column("s.csv", "integrator.x").back(), std::pow(0.9, 20), 1e-12);
    EXPECT_EQ(column("s.csv", "loop.gain.k").back(), -2.0);
}

TEST_F(systems, parameter_files_transformations_and_unit_conversions) {
    const std::string vars =
        " --output-variables dst.r_out,dst.k_out,dst.d_out,dst.b_out,dst.i_out,dst.p_int,"
        "dst.p_deg,dst.p_bool,dst.p_string,src.d_in";
    auto r = run("run " + fx("units.ssd") + vars + " --output-file u.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("u.csv");
    ASSERT_EQ(rows.size(), 4u);
    const auto& last = rows[3];
    EXPECT_NEAR(std::stod(last[1]), std::numbers::pi / 2, 1e-15) << "90 deg -> rad by the factor pi/180";
    EXPECT_NEAR(std::stod(last[2]), 298.15, 1e-12) << "25 degC -> K by the offset 273.15";
    EXPECT_EQ(last[3], "2") << "2 * 0.5 + 1, unit conversion suppressed";
    EXPECT_EQ(last[4], "1") << "false mapped to true";
    EXPECT_EQ(last[5], "7") << "3 mapped to 7";
    EXPECT_EQ(last[6], "11") << "the system's binding over the component's";
    EXPECT_NEAR(std::stod(last[7]), 180.0, 1e-12) << "pi rad in the parameter set, the FMU's p_deg in deg";
    EXPECT_EQ(last[8], "1");
    EXPECT_EQ(last[9], "\"own\"");
    EXPECT_EQ(last[10], "90") << "src_override.ssv (renamed by the .ssm) after src_inputs.ssv";
    EXPECT_NE(r.err.find("1 parameter of this binding matches no variable of the system and is ignored"),
              std::string::npos)
        << r.err;
    // The same files inside an .ssp.
    r = run("run " + fx("units.ssp") + vars + " --output-file p.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(read_file(path("u.csv")), read_file(path("p.csv")));
}

TEST_F(systems, info_prints_the_step_and_where_it_comes_from) {
    auto r = run("info " + fx("nested.ssd"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("0.1 (from the OSP annotation (osp:FixedStepAlgorithm baseStepSize)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("loop.gain"), std::string::npos);
    r = run("info " + fx("feedback.ssd"));
    EXPECT_NE(r.out.find("0.1 (from the org.flm-fmu annotation (stepSize)"), std::string::npos) << r.out;
    r = run("info " + fx("algebraic_loop.ssd"));
    EXPECT_NE(r.out.find("0.1 (from the FMUs' DefaultExperiment stepSize (the 2 that give one agree))"),
              std::string::npos)
        << r.out;
    r = run("info " + fx("units.ssp"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("src.c_out -> dst.k_in  [y = 1*x + 273.15]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("units.ssp:resources/passthrough.fmu"), std::string::npos) << r.out;
}

TEST_F(systems, step_size_sources_in_their_order) {
    copy_fmus({"foreign_integrator.fmu"});
    const std::string one = "<ssd:Component name=\"i\" source=\"foreign_integrator.fmu\"/>\n";
    const std::string osp =
        "<ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm>"
        "<osp:FixedStepAlgorithm baseStepSize=\"0.25\"/></osp:Algorithm></ssc:Annotation>";
    const std::string ours =
        "<ssc:Annotation type=\"org.flm-fmu\"><flm:Experiment xmlns:flm=\"x\" stepSize=\"0.5\"/>"
        "</ssc:Annotation>";
    write_system("osp.ssd", one, "", osp + "</ssd:Annotations>");
    write_system("both.ssd", one, "", osp + ours + "</ssd:Annotations>");
    write_system("fmu.ssd", one);
    EXPECT_EQ(run("run fmu.ssd --output-file a.csv").code, 0);
    EXPECT_EQ(csv("a.csv").size(), 12u) << "the FMU's DefaultExperiment stepSize 0.1";
    EXPECT_EQ(run("run osp.ssd --output-file b.csv").code, 0);
    EXPECT_EQ(csv("b.csv").size(), 6u) << "OSP's baseStepSize 0.25 over the FMU's";
    EXPECT_EQ(run("run both.ssd --output-file c.csv").code, 0);
    EXPECT_EQ(csv("c.csv").size(), 4u) << "our annotation 0.5 over OSP's";
    EXPECT_EQ(run("run both.ssd --step-size 0.125 --output-file d.csv").code, 0);
    EXPECT_EQ(csv("d.csv").size(), 10u) << "--step-size over everything";
}

TEST_F(systems, an_osp_step_size_factor_above_one_is_refused) {
    copy_fmus({"foreign_integrator.fmu"});
    auto hinted = [](const char* value) {
        return std::string("<ssd:Component name=\"i\" source=\"foreign_integrator.fmu\"><ssd:Annotations>"
                           "<ssc:Annotation type=\"com.opensimulationplatform\"><osp:StepSizeHint value=\"") +
               value + "\"/></ssc:Annotation></ssd:Annotations></ssd:Component>\n";
    };
    write_system("hint.ssd", hinted("0.5"));
    auto r = run("run hint.ssd --output-file o.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("a step-size factor of 5 over the communication step 0.1"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("multi-rate stepping is not supported"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
    // A hint that rounds to the communication step asks for nothing else.
    write_system("same.ssd", hinted("0.1"));
    EXPECT_EQ(run("run same.ssd --output-file o.csv").code, 0);
}

TEST_F(systems, run_reads_an_input_file_with_linear_interpolation) {
    copy_fmus({"passthrough.fmu"});
    write_system("p.ssd", "<ssd:Component name=\"p\" source=\"passthrough.fmu\"/>\n");
    // A ramp up and down: u(t) = t on [0, 0.5], 1 - t on [0.5, 1]; i held.
    write_file(path("in.csv"), "time,p.r_in,p.i_in\n0,0,1\n0.5,0.5,2\n1,0,3\n");
    auto r = run("run p.ssd --input-file in.csv --output-variables p.r_out,p.i_out --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto u = column("o.csv", "p.r_out");
    const auto n = column("o.csv", "p.i_out");
    ASSERT_EQ(u.size(), 11u);
    for (std::size_t k = 0; k < u.size(); ++k) {
        const double t = static_cast<double>(k) / 10.0;
        EXPECT_NEAR(u[k], t <= 0.5 ? t : 1.0 - t, 1e-15) << "t=" << t;
        EXPECT_EQ(n[k], t < 0.5 ? 1.0 : (t < 1.0 ? 2.0 : 3.0)) << "t=" << t;
    }
    r = run("run p.ssd --input-file in.csv --input-interpolation hold --output-variables p.r_out "
            "--output-file h.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto h = column("h.csv", "p.r_out");
    EXPECT_EQ(h[4], 0.0);
    EXPECT_EQ(h[5], 0.5);
    EXPECT_EQ(h[9], 0.5);
    EXPECT_EQ(h[10], 0.0);
    // Columns must be inputs of the system's instances.
    write_file(path("bad.csv"), "time,r_in\n0,1\n");
    r = run("run p.ssd --input-file bad.csv --output-file x.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("column 'r_in': 'r_in' is not of the form <instance>.<variable>"), std::string::npos)
        << r.err;
    write_file(path("bad.csv"), "time,p.r_out\n0,1\n");
    r = run("run p.ssd --input-file bad.csv --output-file x.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("column 'p.r_out' is output, not an input"), std::string::npos) << r.err;
    EXPECT_EQ(run("run p.ssd --input-interpolation cubic --input-file in.csv").code, 2);
    EXPECT_EQ(run("run p.ssd --input-interpolation hold").code, 2);
}

TEST_F(systems, simulate_interpolates_a_staircase_and_a_ramp) {
    // The cross-check files' staircase (a change: two rows at one time) reads the same both ways.
    write_file(path("stairs.csv"), "\xEF\xBB\xBFtime,r_in\n0,1\n0.3,1\n0.3,2\n0.7,2\n0.7,-1\n1,-1\n");
    ASSERT_EQ(run("simulate " + fx("passthrough.fmu") + " --input-file stairs.csv --output-file a.csv").code,
              0);
    ASSERT_EQ(run("simulate " + fx("passthrough.fmu") +
                  " --input-file stairs.csv --input-interpolation hold --output-file b.csv")
                  .code,
              0);
    EXPECT_EQ(column("a.csv", "r_out"), column("b.csv", "r_out"));
    EXPECT_EQ(column("a.csv", "r_out"),
              (std::vector<double>{1, 1, 1, 2, 2, 2, 2, -1, -1, -1, -1})); // t = 0, 0.1, ..., 1
    write_file(path("ramp.csv"), "time,r_in\n0,0\n1,10\n");
    ASSERT_EQ(run("simulate " + fx("passthrough.fmu") + " --input-file ramp.csv --output-file c.csv").code,
              0);
    const auto ramp = column("c.csv", "r_out");
    ASSERT_EQ(ramp.size(), 11u);
    for (std::size_t k = 0; k < ramp.size(); ++k)
        EXPECT_NEAR(ramp[k], static_cast<double>(k), 1e-14);
}

TEST_F(systems, alias_outputs_are_recorded_under_every_name_unless_no_aliases) {
    write_file(path("in.csv"), "time,r_in\n0,3\n");
    ASSERT_EQ(run("simulate " + fx("passthrough.fmu") + " --input-file in.csv --output-file a.csv").code, 0);
    const auto header = csv("a.csv").at(0);
    EXPECT_NE(std::find(header.begin(), header.end(), "r_alias"), header.end());
    EXPECT_EQ(column("a.csv", "r_alias"), column("a.csv", "r_out"));
    EXPECT_EQ(column("a.csv", "r_alias").back(), 3.0);
    ASSERT_EQ(run("simulate " + fx("passthrough.fmu") + " --no-aliases --output-file b.csv").code, 0);
    const auto one = csv("b.csv").at(0);
    EXPECT_EQ(std::find(one.begin(), one.end(), "r_alias"), one.end());
    EXPECT_NE(std::find(one.begin(), one.end(), "r_out"), one.end());
    EXPECT_EQ(one.size() + 1, header.size());
}

TEST_F(systems, times_that_leave_nothing_to_record_or_cannot_be_stepped_are_usage_errors) {
    auto r = run("simulate " + fx("foreign_gain.fmu") + " --stop-time 1e-300 --output-file o.csv");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("the result would hold only t = start"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
    r = run("run " + fx("feedback.ssd") + " --stop-time 1e-300 --output-file o.csv");
    EXPECT_EQ(r.code, 2) << r.err;
    // A step larger than the interval: one shortened step for an FMU that can take it ...
    r = run("simulate " + fx("foreign_integrator.fmu") +
            " --set der_x=2 --step-size 1 --stop-time 0.25 --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(column("o.csv", "x"), (std::vector<double>{1.0, 1.5}));
    EXPECT_EQ(csv("o.csv").back()[0], "0.25");
    // ... a usage error for one that cannot.
    r = run("simulate " + fx("foreign_gain.fmu") + " --step-size 1 --stop-time 0.25 --output-file g.csv");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("the step size 1 is larger than the interval 0.25"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("canHandleVariableCommunicationStepSize=false"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("g.csv")));
}

TEST_F(systems, folders_and_fifos_given_as_inputs_get_their_own_message) {
    fs::create_directory(path("dir.fmu"));
    auto r = run("simulate dir.fmu");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("dir.fmu: is a folder, not an FMU file"), std::string::npos) << r.err;
    ASSERT_EQ(::mkfifo(path("pipe.fmu").c_str(), 0600), 0);
    r = run("simulate pipe.fmu"); // must not block on the FIFO
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("pipe.fmu: is a FIFO (named pipe), not an FMU file"), std::string::npos) << r.err;
    r = run("info pipe.fmu");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("is a FIFO"), std::string::npos) << r.err;
    fs::create_directory(path("dir.ssd"));
    r = run("run dir.ssd");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("dir.ssd: is a folder, not a system file"), std::string::npos) << r.err;
    ASSERT_EQ(::mkfifo(path("in.csv").c_str(), 0600), 0);
    r = run("simulate " + fx("foreign_gain.fmu") + " --input-file in.csv --output-file o.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("in.csv: is a FIFO (named pipe), not an input CSV file"), std::string::npos)
        << r.err;
    r = run("run nothing.ssd");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("nothing.ssd: no such file"), std::string::npos) << r.err;
}

TEST_F(systems, a_component_inside_an_ssp_is_named_within_the_ssp) {
    // An .ssp whose FMU is not a zip: the message names bad.ssp:resources/broken.fmu, not the
    // temporary folder it was extracted to (which is gone when the message is read).
    const std::string ssd = "<?xml version=\"1.0\"?>\n"
                            "<ssd:SystemStructureDescription version=\"1.0\" name=\"b\" "
                            "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\">\n"
                            "<ssd:System name=\"b\"><ssd:Elements>\n"
                            "<ssd:Component name=\"c\" source=\"resources/broken.fmu\"/>\n"
                            "</ssd:Elements></ssd:System></ssd:SystemStructureDescription>\n";
    write_zip(path("bad.ssp"), {{"SystemStructure.ssd", ssd}, {"resources/broken.fmu", "not a zip"}});
    const auto r = run("run bad.ssp --stop-time 1 --step-size 0.1");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("bad.ssp:resources/broken.fmu"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("component 'c'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("flm-cosim-"), std::string::npos) << "names a temporary folder: " << r.err;
    // An FMU that loads no further than its description: in-process when its description is read,
    // isolated when its child process loads it; named inside the .ssp both ways.
    write_zip(path("lib.ssp"), {{"SystemStructure.ssd",
                                 std::string(ssd).replace(ssd.find("broken.fmu"), 10, "missing_dostep.fmu")},
                                {"resources/missing_dostep.fmu", read_file(fixture("missing_dostep.fmu"))}});
    for (const char* isolate : {"", " --isolate"}) {
        const auto l = run(std::string("run lib.ssp --stop-time 1 --step-size 0.1") + isolate);
        EXPECT_EQ(l.code, 4) << isolate;
        EXPECT_NE(
            l.err.find("lib.ssp:resources/missing_dostep.fmu/binaries/linux64/missing_dostep.so: required "
                       "function fmi2DoStep is not exported"),
            std::string::npos)
            << isolate << ": " << l.err;
        EXPECT_EQ(l.err.find("flm-cosim-"), std::string::npos) << "names a temporary folder: " << l.err;
    }
}

} // namespace
