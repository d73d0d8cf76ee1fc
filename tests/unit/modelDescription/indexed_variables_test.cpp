// The indexed declarations of flm::fmu::model (matrix_parameter, vector_parameter, matrix_variables,
// vector_variables): names, declaration order, bindings for column- and row-major storage, the group
// builder, and the refusals. No Eigen here: real_matrix_of accepts any type with Eigen's accessors.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/errors.hpp"
#include "flm/fmu/model.hpp"

namespace {

using flm::fmu::causality;
using flm::fmu::declared_as;
using flm::fmu::index_style;
using flm::fmu::real_matrix;

/// A dense rows x cols matrix with Eigen's accessors (data, rows, cols, rowStride, colStride).
template <bool RowMajor> struct dense {
    dense(std::size_t r, std::size_t c) : rows_(r), cols_(c), v(r * c) {}
    [[nodiscard]] double* data() { return v.data(); }
    [[nodiscard]] long rows() const { return static_cast<long>(rows_); }
    [[nodiscard]] long cols() const { return static_cast<long>(cols_); }
    [[nodiscard]] long rowStride() const { return RowMajor ? cols() : 1; }
    [[nodiscard]] long colStride() const { return RowMajor ? 1 : rows(); }
    double& operator()(std::size_t i, std::size_t j) {
        return RowMajor ? v[i * cols_ + j] : v[j * rows_ + i];
    }
    std::size_t rows_, cols_;
    std::vector<double> v;
};

class indexed_model final : public flm::fmu::model {
public:
    indexed_model() : model(flm::fmu::model_context{}) {}
    using model::matrix_parameter;
    using model::matrix_variables;
    using model::parameter;
    using model::vector_parameter;
    using model::vector_variables;
    void do_step(double, double) override {}

    [[nodiscard]] std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& v : variables().entries())
            out.push_back(v.spec.name);
        return out;
    }
    [[nodiscard]] double* bound(const std::string& name) const {
        return std::get<double*>(variables().entries().at(variables().find(name)).ref);
    }
};

TEST(IndexedVariables, MatrixEntriesAreNamedRowByRowAndBoundToTheirEntry) {
    for (const bool row_major : {false, true}) {
        indexed_model m;
        dense<false> col(2, 3);
        dense<true> row(2, 3);
        if (row_major)
            (void)m.matrix_parameter("A_k", row);
        else
            (void)m.matrix_parameter("A_k", col);
        const std::vector<std::string> expected = {"A_k[1,1]", "A_k[1,2]", "A_k[1,3]",
                                                   "A_k[2,1]", "A_k[2,2]", "A_k[2,3]"};
        EXPECT_EQ(m.names(), expected);
        for (std::size_t i = 0; i < 2; ++i)
            for (std::size_t j = 0; j < 3; ++j) {
                const std::string n = "A_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]";
                EXPECT_EQ(m.bound(n), row_major ? &row(i, j) : &col(i, j)) << n;
                const auto& spec = m.variables().entries()[m.variables().find(n)].spec;
                EXPECT_EQ(spec.value_reference, 3 * i + j); // declaration order
                EXPECT_EQ(spec.causality, causality::parameter);
            }
    }
}

TEST(IndexedVariables, VectorsOfEitherOrientationAndBothNamingStyles) {
    indexed_model m;
    dense<false> column(4, 1);
    dense<true> row(1, 3);
    std::array<double, 2> plain{};
    (void)m.vector_parameter("B_k", column);
    (void)m.vector_variables(declared_as::local, "x_k", row);
    (void)m.vector_variables(declared_as::calculated_parameter, "K", real_matrix{plain.data(), 2, 1, 1, 1},
                             index_style::subscript);
    const std::vector<std::string> expected = {"B_k[1]", "B_k[2]", "B_k[3]", "B_k[4]", "x_k[1]",
                                               "x_k[2]", "x_k[3]", "K_1",    "K_2"};
    EXPECT_EQ(m.names(), expected);
    EXPECT_EQ(m.bound("B_k[3]"), &column(2, 0));
    EXPECT_EQ(m.bound("x_k[2]"), &row(0, 1));
    EXPECT_EQ(m.bound("K_2"), &plain[1]);
    const auto& vars = m.variables();
    EXPECT_EQ(vars.entries()[vars.find("x_k[1]")].spec.causality, causality::local);
    EXPECT_EQ(vars.entries()[vars.find("K_1")].spec.causality, causality::calculated_parameter);
}

TEST(IndexedVariables, TheGroupBuilderAppliesToEveryMember) {
    indexed_model m;
    dense<false> a(2, 2);
    auto g = m.matrix_parameter("A", a);
    g.unit("rad").describe("gain").min(-1.0).max(2.0);
    EXPECT_EQ(g.size(), 4U);
    for (const auto& v : m.variables().entries()) {
        EXPECT_EQ(v.spec.unit, "rad") << v.spec.name;
        EXPECT_EQ(v.spec.description, "gain") << v.spec.name;
        EXPECT_EQ(v.spec.min, -1.0) << v.spec.name;
        EXPECT_EQ(v.spec.max, 2.0) << v.spec.name;
    }
    m.variables().validate();
}

TEST(IndexedVariables, EmptyMatricesNonVectorsAndDuplicatesAreRefused) {
    indexed_model m;
    dense<false> a(2, 2);
    EXPECT_THROW((void)m.vector_parameter("V", a), flm::fmu::declaration_error);
    EXPECT_THROW((void)m.matrix_variables(declared_as::parameter, "E", real_matrix{}),
                 flm::fmu::declaration_error);
    double x = 0.0;
    (void)m.parameter("A[1,1]", &x);
    EXPECT_THROW((void)m.matrix_parameter("A", a), flm::fmu::declaration_error);
}

} // namespace
