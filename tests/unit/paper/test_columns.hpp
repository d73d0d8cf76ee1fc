#pragma once
// Owned columns of one run, viewed as the metrics' run_columns (the metric tests build them by hand).

#include <vector>

#include "flm/paper/metrics.hpp"

namespace flm::paper::test {

struct columns {
    std::vector<double> t, r, theta, alpha, V;
    run_columns view() const { return {t, r, theta, alpha, V}; }
};

} // namespace flm::paper::test
