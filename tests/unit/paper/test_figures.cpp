// gnuplot figures: a PNG from a small CSV (skipped without gnuplot unless CI=true), and the error paths.
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/paper/figures.hpp"
#include "temp_dir.hpp"

namespace flm::paper {
namespace {

bool on_path(const std::string& exe) {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (!dir.empty() && ::access((std::filesystem::path(dir) / exe).c_str(), X_OK) == 0) {
            return true;
        }
    }
    return false;
}

bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci != nullptr && std::string(ci) == "true";
}

std::filesystem::path write_series(const std::filesystem::path& dir) {
    const auto file = dir / "run.csv";
    std::ofstream out(file);
    out << "time,theta,alpha\n";
    for (int i = 0; i <= 100; ++i) {
        const double t = 0.01 * i;
        out << t << ',' << 1.0 - std::exp(-t / 0.1) << ',' << 0.1 * std::exp(-3.0 * t) * std::sin(30.0 * t)
            << '\n';
    }
    return file;
}

figure_spec spec_for(const std::filesystem::path& data) {
    figure_spec spec;
    spec.title = "Position tracking, 50 cm (it's a_test^2)";
    spec.x_label = "time (s)";
    spec.y_label = "angle (rad)";
    spec.series = {{data, "theta", "theta, LQR"}, {data, "alpha", "alpha 'deflection'"}};
    return spec;
}

TEST(Figures, DrawsPng) {
    if (!on_path("gnuplot")) {
        if (in_ci()) {
            FAIL() << "gnuplot is not installed (Debian: gnuplot-nox) and CI=true";
        }
        GTEST_SKIP() << "gnuplot not on PATH";
    }
    const test::temp_dir dir("dir with 'quote' and space");
    const auto data = write_series(dir.path());
    const auto png = dir.path() / "fig 1.png";
    draw_figure(spec_for(data), png);
    std::ifstream in(png, std::ios::binary);
    std::array<unsigned char, 8> sig{};
    in.read(reinterpret_cast<char*>(sig.data()), sig.size());
    const std::array<unsigned char, 8> png_sig{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_EQ(sig, png_sig);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "fig 1.gp")); // the script is kept next to the PNG
}

TEST(Figures, ErrorsAreClear) {
    const test::temp_dir dir("errors");
    const auto data = write_series(dir.path());
    const auto png = dir.path() / "fig.png";

    gnuplot_options missing;
    missing.executable = (dir.path() / "no-such-gnuplot").string();
    try {
        draw_figure(spec_for(data), png, missing);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot run"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
    }

    gnuplot_options failing;
    failing.executable = "false"; // exits 1 like a failing gnuplot
    if (on_path("false")) {
        try {
            draw_figure(spec_for(data), png, failing);
            FAIL() << "expected std::runtime_error";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("exited with status 1"), std::string::npos) << e.what();
        }
    }

    auto bad_column = spec_for(data);
    bad_column.series[1].column = "omega";
    try {
        draw_figure(bad_column, png);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("column 'omega' not found"), std::string::npos) << e.what();
    }

    auto no_file = spec_for(dir.path() / "absent.csv");
    EXPECT_THROW(draw_figure(no_file, png), std::runtime_error);
    auto newline = spec_for(data);
    newline.title = "two\nlines";
    EXPECT_THROW(draw_figure(newline, png), std::invalid_argument);
    auto empty = spec_for(data);
    empty.series.clear();
    EXPECT_THROW(draw_figure(empty, png), std::invalid_argument);
}

// gnuplot reporting an error (unwritable output directory) becomes a runtime_error with its message.
TEST(Figures, GnuplotFailureCarriesItsOutput) {
    if (!on_path("gnuplot")) {
        if (in_ci()) {
            FAIL() << "gnuplot is not installed (Debian: gnuplot-nox) and CI=true";
        }
        GTEST_SKIP() << "gnuplot not on PATH";
    }
    const test::temp_dir dir("fail");
    // No data rows at all: gnuplot stops with "x range is invalid", exit status 1.
    const auto empty = dir.path() / "header-only.csv";
    std::ofstream(empty) << "time,theta,alpha\n";
    const auto spec = spec_for(empty);
    try {
        draw_figure(spec, dir.path() / "fig.png");
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("exited with status"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("x range is invalid"), std::string::npos)
            << e.what(); // gnuplot's own words
    }
}

} // namespace
} // namespace flm::paper
