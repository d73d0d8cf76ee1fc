// `flm-cosim paper` end to end. The CTest fixture e2e.flm_paper_e2e_run has written FLM_PAPER_RESULTS
// (all 24 runs in the release tree; one length, 0.75 m, in the sanitizer tree: FLM_PAPER_SUBSET).
// Expectations and their tolerances come from the issue; the paper's values from paper_values.csv.
#include <chrono>
#include <cmath>
#include <complex>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "flm/paper/csv.hpp"
#include "flm/paper/metrics.hpp"
#include "flm/paper/paper_values.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using flm::paper::paper_values;

const fs::path results = FLM_PAPER_RESULTS;
constexpr bool subset = FLM_PAPER_SUBSET != 0;

std::string slurp(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    std::string line;
    while (std::getline(in, line))
        out.push_back(line);
    return out;
}

// A CSV with a header as rows of name -> field.
using row = std::map<std::string, std::string>;
std::vector<row> read_table(const fs::path& f) {
    const auto lines = lines_of(slurp(f));
    std::vector<row> rows;
    if (lines.empty())
        return rows;
    const auto header = flm::paper::split_csv_line(lines.front());
    for (std::size_t i = 1; i < lines.size(); ++i) {
        if (lines[i].empty() || lines[i][0] == '#')
            continue;
        const auto fields = flm::paper::split_csv_line(lines[i]);
        row r;
        for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k)
            r[header[k]] = fields[k];
        rows.push_back(r);
    }
    return rows;
}

std::map<std::string, row> metrics_by_run(const fs::path& dir = results) {
    std::map<std::string, row> m;
    for (auto& r : read_table(dir / "metrics.csv"))
        m[r["run_id"]] = r;
    return m;
}

double number(const row& r, const std::string& column) {
    const auto it = r.find(column);
    if (it == r.end() || it->second.empty())
        return NAN;
    return std::stod(it->second); // "nan" parses as NaN
}

int run_command(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const paper_values& values() {
    static const paper_values v = paper_values::load(FLM_PAPER_VALUES_CSV);
    return v;
}

std::string run_id(const std::string& controller, const std::string& condition) {
    const std::string tag = condition.substr(0, 4);
    const bool dist = condition.size() > 4 && condition.substr(4) == "_dist";
    return controller + "_" + tag + (dist ? "_dist" : "_nodist");
}

// Checks ours against the paper's printed value for every entry of `tables` and `quantities`.
void expect_lqr_within(const std::vector<int>& tables, const std::vector<std::string>& quantities,
                       const std::vector<std::string>& conditions, double rel_tol) {
    const auto m = metrics_by_run();
    int checked = 0;
    for (const auto& e : values().entries()) {
        if (e.controller != "LQR" || !e.value)
            continue;
        if (std::find(tables.begin(), tables.end(), e.table) == tables.end() ||
            std::find(quantities.begin(), quantities.end(), e.quantity) == quantities.end())
            continue;
        if (!conditions.empty() &&
            std::find(conditions.begin(), conditions.end(), e.condition) == conditions.end())
            continue;
        const auto id = run_id(e.controller, e.condition);
        const auto it = m.find(id);
        if (it == m.end()) {
            ASSERT_TRUE(subset) << id << " missing from metrics.csv";
            continue;
        }
        const double ours = number(it->second, e.quantity);
        EXPECT_NEAR(ours, *e.value, rel_tol * std::abs(*e.value))
            << "Table " << e.table << " " << id << " " << e.quantity << ": ours " << ours << ", paper "
            << e.printed;
        ++checked;
    }
    EXPECT_GT(checked, 0);
}

TEST(PaperE2E, MetricsCsvHasTheExactHeaderAndOneRowPerRun) {
    const auto lines = lines_of(slurp(results / "metrics.csv"));
    ASSERT_FALSE(lines.empty()) << "no " << (results / "metrics.csv");
    EXPECT_EQ(lines.front(), std::string(flm::paper::metrics_csv_header));
    EXPECT_EQ(lines.size(), subset ? 9u : 25u);
    for (const auto& [id, r] : metrics_by_run()) {
        EXPECT_TRUE(fs::is_regular_file(results / (id + ".csv"))) << id;
        EXPECT_EQ(lines_of(slurp(results / (id + ".csv"))).front(),
                  "time,r,theta,alpha,theta_dot,alpha_dot,tip,V_m");
        EXPECT_EQ(lines_of(slurp(results / (id + ".csv"))).size(), 2502u) << id; // header + 2501 samples
    }
    EXPECT_FALSE(fs::exists(results / "metrics.partial.csv"));
}

// Tables 3, 5, 8 (Tr, Ts, OS) and 6, 9 (RMSE): within 1 % of the paper.
TEST(PaperE2E, LqrTransientAndRmseWithinOnePercent) {
    expect_lqr_within({3, 5, 8}, {"Tr_s", "Ts_s", "OS_pct"}, {}, 0.01);
    expect_lqr_within({6, 9}, {"RMSE_rad"}, {}, 0.01);
}

// Tables 15, 18: LQR RMSE with the disturbance at 75 and 100 cm within 0.5 % (docs/paper-notes.md: 50 cm
// does not match, Table 12).
TEST(PaperE2E, LqrDisturbanceRmseAt75And100WithinHalfAPercent) {
    expect_lqr_within({15, 18}, {"RMSE_rad"}, {"L075_dist", "L100_dist"}, 0.005);
}

std::vector<std::complex<double>> eigenvalues(const std::string& controller, const std::string& L) {
    std::vector<std::complex<double>> out;
    for (auto& r : read_table(results / "eigenvalues.csv"))
        if (r["controller"] == controller && r["L_m"] == L)
            out.emplace_back(std::stod(r["re"]), std::stod(r["im"]));
    return out;
}

const std::vector<std::string>& lengths() {
    static const std::vector<std::string> all{"0.50", "0.75", "1.00"};
    static const std::vector<std::string> one{"0.75"};
    return subset ? one : all;
}

TEST(PaperE2E, PdHinfIsStableAndFinite) {
    for (const auto& L : lengths()) {
        const auto ev = eigenvalues("PD-Hinf", L);
        ASSERT_EQ(ev.size(), 8u) << L; // 4 plant + 4 Eq. 16 states
        for (const auto& z : ev)
            EXPECT_LT(z.real(), 0.0) << "PD-Hinf at " << L << " m: " << z;
    }
    for (const auto& [id, r] : metrics_by_run()) {
        if (r.at("controller") != "PD-Hinf")
            continue;
        const auto lines = lines_of(slurp(results / (id + ".csv")));
        for (std::size_t i = 1; i < lines.size(); ++i)
            for (const auto& f : flm::paper::split_csv_line(lines[i]))
                ASSERT_TRUE(std::isfinite(std::stod(f))) << id << " line " << i + 1;
    }
}

// The controllers issue's acceptance of flm_hinf_designed, on the co-simulated runs.
TEST(PaperE2E, HinfDesignedAcceptance) {
    for (const auto& L : lengths()) {
        for (const auto& z : eigenvalues("Hinf-designed", L)) {
            EXPECT_LE(z.real(), -0.8) << L << " m: " << z;
            if (std::abs(z.imag()) > 1e-9) {
                EXPECT_GE(-z.real() / std::abs(z), 0.2) << L << " m: " << z;
            }
        }
    }
    const auto m = metrics_by_run();
    const std::map<std::string, double> lqr_p2p{{"L075", 0.680}, {"L100", 0.769}}; // Tables 7, 10
    for (const auto& [id, r] : m) {
        if (r.at("controller") != "Hinf-designed" || r.at("disturbance") != "0")
            continue;
        EXPECT_LE(number(r, "Ts_s"), 2.0) << id;
        EXPECT_LE(number(r, "OS_pct"), 10.0) << id;
        EXPECT_LE(std::abs(number(r, "ess_rad")), 1e-3) << id;
        EXPECT_LE(number(r, "V_peak_V"), 10.0) << id;
        const std::string tag = id.substr(id.find("_L") + 1, 4);
        if (lqr_p2p.count(tag)) {
            EXPECT_LT(number(r, "vib_p2p_rad"), lqr_p2p.at(tag)) << id;
        }
    }
}

// Coupling errors below their bounds (report.md states them): against the continuous-time loop h max|x'|
// per run (the hold of V_m acts like a delay of h/2; twice that estimate), against the exact sampled-data
// loop 1e-6 rad (the plant integrator's error).
TEST(PaperE2E, CouplingErrorsBelowTheirBounds) {
    const auto rows = read_table(results / "coupling.csv");
    EXPECT_EQ(rows.size(), subset ? 8u : 24u);
    for (auto r : rows) {
        EXPECT_LT(number(r, "coupling_continuous_rad"), number(r, "coupling_continuous_bound_rad"))
            << r["run_id"];
        EXPECT_GT(number(r, "coupling_continuous_rad"), 1e-6) << r["run_id"]; // the hold is visible at 0.1 ms
        EXPECT_EQ(number(r, "coupling_sampled_data_bound_rad"), 1e-6);
        EXPECT_LT(number(r, "coupling_sampled_data_rad"), 1e-6) << r["run_id"];
    }
}

// Every row against the committed golden metrics.csv. Tolerance: 1e-6 relative plus 1e-9 absolute. The
// runs are deterministic; this absorbs libm/compiler round-off between trees (sanitizer flags, another
// machine) in CVODE and in the interpolated crossing times, and catches any change in model or metrics.
// Regenerate only with: cmake --build build --target paper_golden_update
void expect_matches_golden(const fs::path& dir) {
    const auto golden = read_table(FLM_PAPER_GOLDEN_CSV);
    ASSERT_EQ(golden.size(), 24u) << FLM_PAPER_GOLDEN_CSV;
    const auto ours = metrics_by_run(dir);
    int compared = 0;
    for (const auto& g : golden) {
        const auto it = ours.find(g.at("run_id"));
        if (it == ours.end()) {
            EXPECT_TRUE(subset) << g.at("run_id") << " missing";
            continue;
        }
        ++compared;
        for (const auto& [col, text] : g) {
            const std::string& mine = it->second.at(col);
            if (col == "run_id" || col == "controller" || col == "L_m" || col == "disturbance" ||
                text.empty() || text == "nan" || col == "RI") {
                if (col == "RI" && subset)
                    continue; // RI's reference run may be absent in the subset
                EXPECT_EQ(mine, text) << g.at("run_id") << " " << col;
                continue;
            }
            const double a = std::stod(mine), b = std::stod(text);
            EXPECT_NEAR(a, b, 1e-6 * std::abs(b) + 1e-9) << g.at("run_id") << " " << col;
        }
    }
    EXPECT_EQ(compared, subset ? 8 : 24);
}

TEST(PaperE2E, MatchesTheGoldenMetrics) {
    expect_matches_golden(results);
}

// The same study with the plant's CVODE solver (flm-cosim paper --set plant.solver=cvode; the shipped
// default is exact_hold): it matches the golden metrics too (solver_agreement_test.cpp compares the two).
TEST(PaperE2E, CvodePlantMatchesTheGoldenMetrics) {
    expect_matches_golden(FLM_PAPER_CVODE_RESULTS);
}

TEST(PaperE2E, ReportHasEveryTableAndTheNotes) {
    const std::string report = slurp(results / "report.md");
    for (int t = 3; t <= 19; ++t)
        EXPECT_NE(report.find("### Table " + std::to_string(t) + ":"), std::string::npos) << t;
    EXPECT_NE(report.find("## Where we differ from the paper, and why"), std::string::npos);
    EXPECT_NE(report.find("## Closed-loop eigenvalues"), std::string::npos);
    EXPECT_NE(report.find("## Coupling error"), std::string::npos);
    EXPECT_NE(report.find("Hinf-designed"), std::string::npos);
}

TEST(PaperE2E, FiguresExistWithCi) {
    const char* ci = std::getenv("CI");
    const bool required = ci != nullptr && std::string(ci) == "true";
    int pngs = 0;
    if (fs::is_directory(results / "figures"))
        for (const auto& e : fs::directory_iterator(results / "figures"))
            pngs += e.path().extension() == ".png" && fs::file_size(e.path()) > 1000 ? 1 : 0;
    if (!required && pngs == 0)
        GTEST_SKIP() << "no figures (gnuplot missing?); required only with CI=true";
    EXPECT_EQ(pngs, subset ? 8 : 24); // Figs. 7-18 with the paper's controllers and with ours
}

// `flm-cosim run` on one of the generated systems reproduces that run's time series bit for bit.
TEST(PaperE2E, RunOnTheSspReproducesTheSeriesBitForBit) {
    const std::string id = "LQR_L075_nodist";
    const fs::path work = fs::path(FLM_E2E_WORK) / "bit_for_bit";
    fs::create_directories(work);
    const fs::path out = work / (id + ".csv");
    fs::remove(out);
    const std::string cmd = std::string("'") + FLM_COSIM + "' run '" + FLM_PAPER_SSP_DIR + "/" + id +
                            ".ssp' --output-interval 0.002 --output-file '" + out.string() +
                            "' --output-variables reference.r,plant.theta,plant.alpha,plant.theta_dot,"
                            "plant.alpha_dot,plant.tip,controller.V_m";
    ASSERT_EQ(run_command(cmd), 0) << cmd;
    const auto a = lines_of(slurp(out));
    const auto b = lines_of(slurp(results / (id + ".csv")));
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.front(), "time,reference.r,plant.theta,plant.alpha,plant.theta_dot,plant.alpha_dot,plant.tip,"
                         "controller.V_m");
    for (std::size_t i = 1; i < a.size(); ++i)
        ASSERT_EQ(a[i], b[i]) << "line " << i + 1;
}

// A failing run: metrics.partial.csv names it, no metrics.csv or report.md, exit code 4. The failing
// system is a generated one whose plant gets a non-physical L = -1 (the FMU refuses it).
TEST(PaperE2E, AFailedRunWritesOnlyThePartialMetricsAndExitsWith4) {
    const fs::path work = fs::path(FLM_E2E_WORK) / "partial";
    fs::remove_all(work);
    fs::create_directories(work / "ssp" / "unpack");
    const std::string ssp_dir = FLM_PAPER_SSP_DIR;
    fs::copy_file(ssp_dir + "/LQR_L050_nodist.ssp", work / "ssp" / "LQR_L050_nodist.ssp");
    fs::copy_file(ssp_dir + "/paper_values.csv", work / "ssp" / "paper_values.csv");
    const std::string cmake = FLM_CMAKE_COMMAND;
    const fs::path unpack = work / "ssp" / "unpack";
    ASSERT_EQ(run_command("cd '" + unpack.string() + "' && '" + cmake + "' -E tar xf '" + ssp_dir +
                          "/LQR_L050_dist.ssp'"),
              0);
    std::string ssd = slurp(unpack / "SystemStructure.ssd");
    const std::string from = "<ssv:Parameter name=\"L\"><ssv:Real value=\"0.50\"/>";
    const auto pos = ssd.find(from);
    ASSERT_NE(pos, std::string::npos);
    ssd.replace(pos, from.size(), "<ssv:Parameter name=\"L\"><ssv:Real value=\"-1\"/>");
    std::ofstream(unpack / "SystemStructure.ssd", std::ios::binary | std::ios::trunc) << ssd;
    ASSERT_EQ(run_command("cd '" + unpack.string() + "' && '" + cmake +
                          "' -E tar cf ../LQR_L050_dist.ssp --format=zip "
                          "SystemStructure.ssd resources"),
              0);
    const fs::path out = work / "results";
    const std::string cmd = std::string("'") + FLM_COSIM +
                            "' paper --controllers LQR --lengths 0.5 --no-figures " + "--jobs 2 --ssp-dir '" +
                            (work / "ssp").string() + "' --out '" + out.string() + "' 2>'" +
                            (work / "stderr.txt").string() + "'";
    EXPECT_EQ(run_command(cmd), 4) << slurp(work / "stderr.txt");
    EXPECT_FALSE(fs::exists(out / "metrics.csv"));
    EXPECT_FALSE(fs::exists(out / "report.md"));
    ASSERT_TRUE(fs::exists(out / "metrics.partial.csv"));
    const std::string partial = slurp(out / "metrics.partial.csv");
    EXPECT_NE(partial.find("# FAILED: LQR_L050_dist"), std::string::npos) << partial;
    EXPECT_NE(partial.find("\nLQR_L050_nodist,"), std::string::npos) << partial;
    EXPECT_FALSE(fs::exists(out / "LQR_L050_dist.csv"));
}

} // namespace

namespace {

std::string paper_command(const fs::path& out, const std::string& options, const fs::path& err) {
    return std::string("'") + FLM_COSIM + "' paper --no-figures --set plant.solver=exact_hold " + options +
           " --out '" + out.string() + "' 2>'" + err.string() + "'";
}

} // namespace

// A run that crosses a stability boundary is named in metrics.partial.csv with why; nothing is passed off as
// a result. Hinf-designed (designed at 0.65 m) on a 0.30 m link: V_m grows without bound; the paper study
// used to write its metrics (OS = 7e8 %) into metrics.csv and exit 0. The plant refuses a V_m beyond its
// admitted range (|V_m| <= 120 V) before the master's divergence bound (1e6) is reached.
TEST(PaperE2E, ADivergingRunIsNamedAndNotPassedOffAsAResult) {
    const fs::path work = fs::path(FLM_E2E_WORK) / "diverging";
    fs::remove_all(work);
    fs::create_directories(work);
    const fs::path out = work / "results";
    EXPECT_EQ(
        run_command(paper_command(out, "--jobs 2 --controllers Hinf-designed --lengths 0.5 --set plant.L=0.3",
                                  work / "stderr.txt")),
        4)
        << slurp(work / "stderr.txt");
    EXPECT_FALSE(fs::exists(out / "metrics.csv"));
    EXPECT_FALSE(fs::exists(out / "report.md"));
    const std::string partial = slurp(out / "metrics.partial.csv");
    EXPECT_NE(partial.find("# FAILED: Hinf-designed_L050_nodist: plant: fmi2SetReal at t="),
              std::string::npos)
        << partial;
    EXPECT_NE(partial.find("fmi2SetReal: 'V_m' = -120.3"), std::string::npos) << partial;
    EXPECT_NE(partial.find("is outside [-120, 120]"), std::string::npos) << partial;
    EXPECT_NE(partial.find("\n# INCOMPLETE: "), std::string::npos) << partial;
}

// The files of `paper` are written through temporaries with unpredictable names: a symlink planted where
// the old fixed temporary name was (coupling.csv.tmp) is not written through.
TEST(PaperE2E, APlantedTemporaryIsNotWrittenThrough) {
    const fs::path work = fs::path(FLM_E2E_WORK) / "planted";
    fs::remove_all(work);
    const fs::path out = work / "results";
    fs::create_directories(out);
    std::ofstream(work / "victim.txt") << "keep me\n";
    for (const char* name : {"coupling.csv.tmp", "metrics.csv.tmp", "report.md.tmp", "eigenvalues.csv.tmp"})
        fs::create_symlink(work / "victim.txt", out / name);
    ASSERT_EQ(
        run_command(paper_command(out, "--jobs 2 --controllers LQR --lengths 0.5", work / "stderr.txt")), 0)
        << slurp(work / "stderr.txt");
    EXPECT_EQ(slurp(work / "victim.txt"), "keep me\n");
    for (const char* name : {"coupling.csv", "metrics.csv", "report.md", "eigenvalues.csv"}) {
        EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / name))) << name;
        EXPECT_TRUE(fs::is_symlink(out / (std::string(name) + ".tmp"))) << name; // left as it was
    }
    EXPECT_NE(slurp(out / "report.md").find("Plant solver: `exact_hold`"), std::string::npos);
}

// SIGTERM (a scheduler's time limit) stops the study cleanly: the finished runs are kept in
// metrics.partial.csv, marked as interrupted, no temporary or extracted FMU is left, exit 128 + 15.
TEST(PaperE2E, ASignalStopsTheStudyCleanly) {
    const fs::path work = fs::path(FLM_E2E_WORK) / "interrupted";
    fs::remove_all(work);
    fs::create_directories(work / "tmp");
    const fs::path out = work / "results";
    const fs::path err = work / "stderr.txt";
    std::string cmd = "TMPDIR='"; // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
    cmd += (work / "tmp").string();
    cmd += "' exec ";
    cmd += paper_command(out, "--jobs 1", err);
    std::string sh = "/bin/sh";
    std::string c = "-c";
    char* argv[] = {sh.data(), c.data(), cmd.data(), nullptr};
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv, environ), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    int status = 0;
    bool ended = false; // before the signal: a failure of the test's set-up, reported below
    while (slurp(err).find("[2/24]") == std::string::npos && std::chrono::steady_clock::now() < deadline &&
           !(ended = ::waitpid(pid, &status, WNOHANG) == pid))
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_FALSE(ended) << "the study ended before the signal: " << slurp(err);
    ::kill(pid, SIGTERM);
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << slurp(err);
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << slurp(err);
    EXPECT_FALSE(fs::exists(out / "metrics.csv"));
    const std::string partial = slurp(out / "metrics.partial.csv");
    EXPECT_NE(partial.find("\nLQR_L050_nodist,"), std::string::npos) << partial; // the first runs
    EXPECT_NE(partial.find("# INCOMPLETE: interrupted by SIGTERM: "), std::string::npos) << partial;
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    EXPECT_TRUE(fs::is_empty(work / "tmp")) << "extracted FMUs or spill files left in TMPDIR";
}
