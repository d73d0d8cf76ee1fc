// The cross-check folders that the `crosscheck` target writes (examples/crosscheck), checked against
// the public FMI cross-check rules and replayed INDEPENDENTLY of flm-cosim, which made them: the
// .fmu in the folder is loaded by the test harness (its own unzip, dlopen and XML reading), the
// inputs of <id>_in.csv are applied under the rules' reading (linear interpolation, the later row
// at a repeated time), the FMU is stepped with StepSize and sampled at the <id>_ref.csv times.
// For the plant the reference itself is also checked against the exact held-input solution.
//
// Replay tolerance, per variable: |y - y_ref| <= RelTol max(1, max |y_ref|), RelTol from
// <id>_ref.opt. The cross-check tools compare in a band of 10 % of the signal's range (FMPy's
// validate_signal) or a relative tolerance; ours is that relative tolerance on the signal's
// magnitude, with RelTol as the floor for signals near zero. The replay runs the same binary with
// the same inputs on the same grid, so anything above round-off means the master and the rules
// read the files differently (or the reference is stale). Measured: controllers 0 (bit-identical);
// plant <= 4.3e-13 against tolerances of 1e-11 to 2.2e-11. The plant's residue is the grid: the
// replay steps from t0 + k h, flm-cosim from t0 + k / N (h = 1/N), which differ by an ulp and send
// CVODE along a slightly different path (with k / N the replay is bit-identical too).

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crosscheck_files.hpp"
#include "flm/design/zoh.hpp"
#include "flm/plant/plant_parameters.hpp"
#include "flm/plant/state_space.hpp"
#include "fmu_harness.hpp"

namespace flm::crosscheck {
namespace {

namespace fs = std::filesystem;

const fs::path exporter_dir = FLM_CROSSCHECK_DIR;
const fs::path built_fmu_dir = FLM_FMU_OUTPUT_DIR;

std::vector<std::string> models() {
    std::vector<std::string> out;
    std::istringstream in(FLM_CROSSCHECK_MODELS);
    for (std::string id; std::getline(in, id, ',');)
        out.push_back(id);
    return out;
}

fs::path file_of(const std::string& id, const std::string& suffix) {
    return exporter_dir / id / (id + suffix);
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_with(const protocol::description& md, const std::string& causality) {
    std::vector<std::string> out;
    for (const auto& v : md.variables)
        if (v.causality == causality)
            out.push_back(v.name);
    return out;
}

bool same_set(std::vector<std::string> a, std::vector<std::string> b) {
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return a == b;
}

bool on_grid(double t, double t0, double h) {
    const double k = (t - t0) / h;
    return std::fabs(k - std::round(k)) <= 1e-9 * std::max(1.0, std::fabs(k));
}

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v)
        m = std::max(m, std::fabs(x));
    return m;
}

struct files {
    std::string id;
    protocol::loaded_fmu& fmu;
    std::map<std::string, double> opt;
    csv_table ref;
    std::optional<csv_table> in;

    explicit files(const std::string& model)
        : id(model),
          fmu(protocol::load(protocol::fmu_under_test{model, file_of(model, ".fmu").string(), {}})),
          opt(read_ref_opt(file_of(model, "_ref.opt"))), ref(read_csv(file_of(model, "_ref.csv"))) {
        if (fs::exists(file_of(model, "_in.csv")))
            in = read_csv(file_of(model, "_in.csv"));
    }
    [[nodiscard]] long steps() const {
        return std::lround((opt.at("StopTime") - opt.at("StartTime")) / opt.at("StepSize"));
    }
    [[nodiscard]] double t(long k) const {
        return opt.at("StartTime") + static_cast<double>(k) * opt.at("StepSize");
    }
};

class crosscheck_model : public ::testing::TestWithParam<std::string> {};

TEST_P(crosscheck_model, FolderFollowsTheLayoutAndHoldsExactlyTheRequiredFiles) {
    const std::string id = GetParam();
    EXPECT_EQ(
        exporter_dir.generic_string().substr(exporter_dir.generic_string().size() -
                                             std::string("fmus/2.0/cs/linux64/flm-fmu/" FLM_VERSION).size()),
        "fmus/2.0/cs/linux64/flm-fmu/" FLM_VERSION);
    files f(id);
    const bool has_inputs = !names_with(f.fmu.md(), "input").empty();
    std::set<std::string> expected{id + ".fmu", id + "_ref.csv", id + "_ref.opt", "ReadMe.txt"};
    if (has_inputs)
        expected.insert(id + "_in.csv");
    std::set<std::string> present;
    for (const auto& e : fs::directory_iterator(exporter_dir / id))
        present.insert(e.path().filename().string());
    EXPECT_EQ(present, expected) << "the rules' file set: _in.csv exactly when the FMU has inputs";
    EXPECT_EQ(f.fmu.md().model_identifier, id);
    EXPECT_FALSE(f.fmu.md().cosim.empty()) << "a cs folder needs a co-simulation FMU";
}

TEST_P(crosscheck_model, FmuIsByteIdenticalToTheBuiltArtifact) {
    const std::string id = GetParam();
    const std::string copy = slurp(file_of(id, ".fmu"));
    ASSERT_FALSE(copy.empty());
    EXPECT_TRUE(copy == slurp(built_fmu_dir / (id + ".fmu"))) << "stale copy of build/fmus/" << id << ".fmu";
#ifndef FLM_CROSSCHECK_SANITIZED // sanitizer trees' FMUs carry ASan and debug info (~35 MB): not submitted
    EXPECT_LT(copy.size(), 4000000u) << "FMPy's validator refuses FMUs over 4 MB";
#endif
}

TEST_P(crosscheck_model, CsvFilesAndOptionsFollowTheRules) {
    const std::string id = GetParam();
    files f(id); // read_csv and read_ref_opt enforce Appendix B and 9.1.4
    const double start = f.opt.at("StartTime"), stop = f.opt.at("StopTime"), h = f.opt.at("StepSize");
    EXPECT_GT(h, 0.0) << "a fixed-step co-simulation reference";
    EXPECT_TRUE(on_grid(stop, start, h)) << "StopTime on the StepSize grid";
    EXPECT_GT(f.opt.at("RelTol"), 0.0);

    // The reference: every output of the FMU (FMPy's cross-check wants them all), nothing else,
    // at most the recommended 10 variables, covering exactly [StartTime, StopTime].
    EXPECT_TRUE(same_set(f.ref.names, names_with(f.fmu.md(), "output")));
    EXPECT_LE(f.ref.names.size(), 10u);
    EXPECT_DOUBLE_EQ(f.ref.time.front(), start);
    EXPECT_DOUBLE_EQ(f.ref.time.back(), stop);
    for (double t : f.ref.time)
        EXPECT_TRUE(on_grid(t, start, h)) << "reference time " << t << " is not a communication point";

    if (!f.in)
        return;
    // The inputs: every input of the FMU, nothing else, covering [StartTime, StopTime], and
    // piecewise constant with every change on the StepSize grid, so that linear interpolation
    // (the rules, flm-cosim by default) and a zero-order hold (--input-interpolation hold) read the
    // same signal.
    EXPECT_TRUE(same_set(f.in->names, names_with(f.fmu.md(), "input")));
    EXPECT_LE(f.in->time.front(), start);
    EXPECT_GE(f.in->time.back(), stop);
    for (std::size_t r = 0; r + 1 < f.in->time.size(); ++r) {
        if (f.in->time[r + 1] == f.in->time[r]) {
            EXPECT_TRUE(on_grid(f.in->time[r], start, h)) << "change at " << f.in->time[r] << " off the grid";
            continue;
        }
        for (std::size_t c = 0; c < f.in->names.size(); ++c)
            EXPECT_EQ(f.in->columns[c][r], f.in->columns[c][r + 1])
                << f.in->names[c] << " ramps between rows " << r + 2 << " and " << r + 3;
    }
}

TEST_P(crosscheck_model, ReadMeDescribesTheFmuAndSaysNoComplianceCheckerLog) {
    const std::string id = GetParam();
    std::string text = slurp(exporter_dir / id / "ReadMe.txt");
    // Compare with whitespace collapsed: the ReadMe is wrapped for reading.
    std::string flat;
    for (char c : text)
        if (!(std::isspace(static_cast<unsigned char>(c)) && !flat.empty() && flat.back() == ' '))
            flat += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
    EXPECT_NE(
        flat.find("The FMI Compliance Checker log that the cross-check rules (section 9.1.2) ask for is not "
                  "produced here"),
        std::string::npos);
    EXPECT_NE(flat.find("flm-fmu " FLM_VERSION), std::string::npos);
    EXPECT_NE(flat.find("linux64"), std::string::npos);
    EXPECT_NE(flat.find("flm-cosim simulate " + id + ".fmu"), std::string::npos);
}

// Frees the instance on every path out of a replay, failed assertions included.
struct instance_guard {
    const protocol::api& fmi;
    fmi2Component c;
    ~instance_guard() {
        if (c != nullptr)
            fmi.FreeInstance(c);
    }
};

// Replays <id>_in.csv through the harness and compares with <id>_ref.csv. With pass_reltol the
// replay hands RelTol to fmi2SetupExperiment, as an importer may do (the plant then integrates
// with rtol = RelTol, which _ref.opt says is the rtol of the reference run).
void replay_and_compare(const std::string& id, bool pass_reltol) {
    files f(id);
    const auto& fmi = f.fmu.fmi();
    const auto& md = f.fmu.md();
    protocol::log_sink sink;
    const fmi2CallbackFunctions cb = protocol::callbacks(&sink);
    const instance_guard guard{fmi, fmi.Instantiate("replay", fmi2CoSimulation, md.guid.c_str(),
                                                    f.fmu.resource_uri().c_str(), &cb, fmi2False, fmi2False)};
    const fmi2Component c = guard.c;
    ASSERT_NE(c, nullptr);
    std::vector<fmi2ValueReference> in_vr, out_vr;
    if (f.in)
        for (const auto& n : f.in->names)
            in_vr.push_back(md.find(n)->vr);
    for (const auto& n : f.ref.names)
        out_vr.push_back(md.find(n)->vr);
    std::vector<double> u(in_vr.size()), y(out_vr.size());
    auto set_inputs = [&](double t) {
        for (std::size_t i = 0; i < in_vr.size(); ++i)
            u[i] = input_at(*f.in, i, t);
        return in_vr.empty() ? fmi2OK : fmi.SetReal(c, in_vr.data(), in_vr.size(), u.data());
    };

    const double start = f.opt.at("StartTime"), stop = f.opt.at("StopTime"), h = f.opt.at("StepSize");
    const double rel_tol = f.opt.at("RelTol");
    ASSERT_EQ(fmi.SetupExperiment(c, pass_reltol ? fmi2True : fmi2False, pass_reltol ? rel_tol : 0.0, start,
                                  fmi2True, stop),
              fmi2OK);
    ASSERT_EQ(fmi.EnterInitializationMode(c), fmi2OK);
    ASSERT_EQ(set_inputs(start), fmi2OK);
    ASSERT_EQ(fmi.ExitInitializationMode(c), fmi2OK);

    std::vector<double> worst(out_vr.size(), 0.0);
    std::size_t row = 0;
    for (long k = 0; k <= f.steps(); ++k) {
        const double t = f.t(k);
        ASSERT_EQ(set_inputs(t), fmi2OK) << "t = " << t;
        if (row < f.ref.time.size() && std::fabs(f.ref.time[row] - t) <= 1e-9 * std::max(1.0, std::fabs(t))) {
            ASSERT_EQ(fmi.GetReal(c, out_vr.data(), out_vr.size(), y.data()), fmi2OK);
            for (std::size_t v = 0; v < y.size(); ++v)
                worst[v] = std::max(worst[v], std::fabs(y[v] - f.ref.columns[v][row]));
            ++row;
        }
        if (k < f.steps()) {
            ASSERT_EQ(fmi.DoStep(c, t, h, fmi2True), fmi2OK) << "t = " << t;
        }
    }
    EXPECT_EQ(row, f.ref.time.size()) << "every reference row is a communication point";
    EXPECT_EQ(fmi.Terminate(c), fmi2OK);

    for (std::size_t v = 0; v < worst.size(); ++v) {
        const double tol = rel_tol * std::max(1.0, max_abs(f.ref.columns[v]));
        std::cout << "[ replay" << (pass_reltol ? "+RelTol" : "") << " ] " << id << "." << f.ref.names[v]
                  << ": max |y - y_ref| = " << worst[v] << " (tolerance " << tol << ")\n";
        EXPECT_LE(worst[v], tol) << f.ref.names[v];
        ::testing::Test::RecordProperty(f.ref.names[v] + "_max_deviation", std::to_string(worst[v]));
    }
}

TEST_P(crosscheck_model, ReplayOutsideTheMasterReproducesTheReference) {
    replay_and_compare(GetParam(), false);
}

TEST_P(crosscheck_model, ReplayWithRelTolPassedToTheFmuReproducesTheReference) {
    replay_and_compare(GetParam(), true);
}

INSTANTIATE_TEST_SUITE_P(fmus, crosscheck_model, ::testing::ValuesIn(models()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The plant's reference against the exact solution of Eq. 1 with the inputs held over each step
// (x_{k+1} = Phi x_k + Gamma u_k, Phi and Gamma from the matrix exponential): this checks the
// reference itself, not only that the master and the replay agree.
TEST(crosscheck_plant, ReferenceMatchesTheExactHeldInputSolution) {
    if (!fs::exists(exporter_dir / "flm_plant"))
        GTEST_SKIP() << "no flm_plant in this build";
    files f("flm_plant");
    ASSERT_TRUE(f.in.has_value());
    const auto& md = f.fmu.md();
    // The exact model uses plant_parameters{}: it must be the FMU's start values, and the paper's
    // disturbance and the saturation must be off, or the exact solution is not this plant's.
    const plant::plant_parameters p;
    const std::pair<const char*, double> params[] = {{"B_eq", p.B_eq},
                                                     {"J_eq", p.J_eq},
                                                     {"eta_m", p.eta_m},
                                                     {"eta_g", p.eta_g},
                                                     {"K_m", p.K_m},
                                                     {"K_g", p.K_g},
                                                     {"K_t", p.K_t},
                                                     {"R_m", p.R_m},
                                                     {"M", p.M},
                                                     {"K_s", p.K_s},
                                                     {"L", p.L},
                                                     {"theta_0", 0.0},
                                                     {"alpha_0", 0.0},
                                                     {"theta_dot_0", 0.0},
                                                     {"alpha_dot_0", 0.0},
                                                     {"V_max", 0.0},
                                                     {"disturbance_angle", 0.0}};
    for (const auto& [name, value] : params) {
        const auto* v = md.find(name);
        ASSERT_TRUE(v != nullptr && v->start.has_value()) << name;
        EXPECT_EQ(protocol::parse_double(*v->start), value) << name;
    }
    // ReadMe.txt (models.cmake) describes the exact held-input solution: the default solver.
    if (const auto* solver = md.find("solver")) {
        EXPECT_EQ(solver->start.value_or(""), "exact_hold");
    }

    const auto ss = plant::state_space(p);
    Eigen::Matrix<double, 4, 2> BE;
    BE << ss.B, ss.E;
    const double h = f.opt.at("StepSize");
    const auto z = design::zoh_discretise(ss.A, BE, h);
    const auto column = [&](const std::string& name) {
        return static_cast<std::size_t>(std::find(f.in->names.begin(), f.in->names.end(), name) -
                                        f.in->names.begin());
    };
    const std::size_t cV = column("V_m"), cTau = column("tau_d");
    ASSERT_LT(cV, f.in->names.size());
    ASSERT_LT(cTau, f.in->names.size());

    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    std::vector<double> worst(f.ref.names.size(), 0.0);
    std::size_t row = 0;
    for (long k = 0; k <= f.steps(); ++k) {
        const double t = f.t(k);
        if (row < f.ref.time.size() && std::fabs(f.ref.time[row] - t) <= 1e-9 * std::max(1.0, std::fabs(t))) {
            for (std::size_t v = 0; v < f.ref.names.size(); ++v) {
                const std::string& n = f.ref.names[v];
                const double exact = n == "theta"       ? x[0]
                                     : n == "alpha"     ? x[1]
                                     : n == "theta_dot" ? x[2]
                                     : n == "alpha_dot" ? x[3]
                                                        : (ss.C * x)(0);
                worst[v] = std::max(worst[v], std::fabs(exact - f.ref.columns[v][row]));
            }
            ++row;
        }
        Eigen::Vector2d u(input_at(*f.in, cV, t), input_at(*f.in, cTau, t));
        x = z.Phi * x + z.Gamma * u;
    }
    EXPECT_EQ(row, f.ref.time.size());
    // CVODE at the FMU's rtol 1e-11, restarted every step: the plant's own tests bound the open-loop
    // error by 3.4e-10 rad; 1e-8 per unit of the signal's magnitude leaves room for 5000 restarts.
    for (std::size_t v = 0; v < worst.size(); ++v) {
        const double tol = 1e-8 * std::max(1.0, max_abs(f.ref.columns[v]));
        std::cout << "[ exact  ] flm_plant." << f.ref.names[v] << ": max |y_ref - y_exact| = " << worst[v]
                  << " (tolerance " << tol << ")\n";
        EXPECT_LE(worst[v], tol) << f.ref.names[v];
    }
}

} // namespace
} // namespace flm::crosscheck
