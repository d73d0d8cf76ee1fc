// FMI 2.0 section 2.2.7 rules (STYLE 6.2.3, 6.7): the causality x variability table cell by cell,
// the `initial` table for every legal cell, start-value rules, and the other declaration rules of
// validate_declaration / variable_table::validate.

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "flm/fmu/errors.hpp"
#include "flm/fmu/rules.hpp"
#include "flm/fmu/variable.hpp"
#include "flm/fmu/variable_table.hpp"

namespace {

using flm::fmu::causality;
using flm::fmu::declaration_error;
using flm::fmu::initial_kind;
using flm::fmu::var_type;
using flm::fmu::variability;

constexpr std::array all_causalities = {causality::parameter, causality::calculated_parameter,
                                        causality::input,     causality::output,
                                        causality::local,     causality::independent};
constexpr std::array all_variabilities = {variability::constant, variability::fixed, variability::tunable,
                                          variability::discrete, variability::continuous};
constexpr std::array all_initials = {initial_kind::unspecified, initial_kind::exact, initial_kind::approx,
                                     initial_kind::calculated};

// ---------------------------------------------------------------------------------------------
// Expectation, transcribed from the FMI 2.0 standard, section 2.2.7 (not derived from rules.cpp).
//
// Table "combinations of variability/causality", rows = variability, columns = causality:
//
//               parameter  calculatedParameter  input  output  local  independent
//   constant       --            --              --     (A)     (A)       --
//   fixed          (B)           (C)             --     --      (C)       --
//   tunable        (B)           (C)             --     --      (C)       --
//   discrete       --            --              (D)    (E)     (E)       --
//   continuous     --            --              (D)    (E)     (E)       (F)
//
// Table of `initial` per cell:      default        allowed values
//   (A)                             exact          exact
//   (B)                             exact          exact
//   (C)                             calculated     approx, calculated
//   (D)                             --             -- (initial must not be given)
//   (E)                             calculated     exact, approx, calculated
//   (F)                             --             -- (initial must not be given)
//
// Start value: required if initial = exact or approx, or causality = input; not allowed if
// initial = calculated or causality = independent.
// ---------------------------------------------------------------------------------------------
enum class cell { x, A, B, C, D, E, F }; // x = illegal

constexpr cell expected_cell[5][6] = {
    //                parameter calcParam input    output   local    independent
    /* constant   */ {cell::x, cell::x, cell::x, cell::A, cell::A, cell::x},
    /* fixed      */ {cell::B, cell::C, cell::x, cell::x, cell::C, cell::x},
    /* tunable    */ {cell::B, cell::C, cell::x, cell::x, cell::C, cell::x},
    /* discrete   */ {cell::x, cell::x, cell::D, cell::E, cell::E, cell::x},
    /* continuous */ {cell::x, cell::x, cell::D, cell::E, cell::E, cell::F},
};

cell cell_of(causality c, variability v) {
    return expected_cell[static_cast<int>(v)][static_cast<int>(c)];
}

initial_kind expected_default(cell k) {
    switch (k) {
    case cell::A:
    case cell::B:
        return initial_kind::exact;
    case cell::C:
    case cell::E:
        return initial_kind::calculated;
    default:
        return initial_kind::unspecified;
    }
}

// Explicitly given `initial` values the standard allows (unspecified = attribute absent, always
// allowed in a legal cell because it means "the default").
bool expected_allowed(cell k, initial_kind i) {
    if (k == cell::x)
        return false;
    if (i == initial_kind::unspecified)
        return true;
    switch (k) {
    case cell::A:
    case cell::B:
        return i == initial_kind::exact;
    case cell::C:
        return i == initial_kind::approx || i == initial_kind::calculated;
    case cell::E:
        return true;
    default:
        return false; // D, F
    }
}

bool expected_start_required(cell k, causality c, initial_kind i) {
    if (c == causality::input)
        return true;
    if (c == causality::independent)
        return false;
    const initial_kind e = i == initial_kind::unspecified ? expected_default(k) : i;
    return e == initial_kind::exact || e == initial_kind::approx;
}

std::string cell_name(causality c, variability v, initial_kind i) {
    return std::string(to_string(c)) + "/" + std::string(to_string(v)) +
           "/initial=" + (i == initial_kind::unspecified ? std::string("(none)") : std::string(to_string(i)));
}

flm::fmu::variable_spec spec_for(causality c, variability v, initial_kind i, std::string name = "x.cell[1]") {
    flm::fmu::variable_spec s;
    s.name = std::move(name);
    s.type = var_type::real;
    s.causality = c;
    s.variability = v;
    s.initial = i;
    return s;
}

// The transcription itself: 15 legal cells (A x2, B x2, C x4, D x2, E x4, F x1), the rest illegal.
TEST(Rules, ExpectationTableHasFifteenLegalCells) {
    int count[7] = {};
    for (const auto& row : expected_cell) {
        for (const cell k : row)
            ++count[static_cast<int>(k)];
    }
    EXPECT_EQ(count[static_cast<int>(cell::x)], 30 - 15);
    EXPECT_EQ(count[static_cast<int>(cell::A)], 2);
    EXPECT_EQ(count[static_cast<int>(cell::B)], 2);
    EXPECT_EQ(count[static_cast<int>(cell::C)], 4);
    EXPECT_EQ(count[static_cast<int>(cell::D)], 2);
    EXPECT_EQ(count[static_cast<int>(cell::E)], 4);
    EXPECT_EQ(count[static_cast<int>(cell::F)], 1);
}

TEST(Rules, EveryCausalityVariabilityCellMatchesTheStandard) {
    for (const auto c : all_causalities) {
        for (const auto v : all_variabilities) {
            const cell k = cell_of(c, v);
            SCOPED_TRACE(cell_name(c, v, initial_kind::unspecified));
            EXPECT_EQ(flm::fmu::is_legal_combination(c, v), k != cell::x);
            EXPECT_EQ(flm::fmu::default_initial(c, v), expected_default(k));
        }
    }
}

TEST(Rules, EveryInitialValueOfEveryCellMatchesTheStandard) {
    for (const auto c : all_causalities) {
        for (const auto v : all_variabilities) {
            const cell k = cell_of(c, v);
            for (const auto i : all_initials) {
                SCOPED_TRACE(cell_name(c, v, i));
                EXPECT_EQ(flm::fmu::is_allowed_initial(c, v, i), expected_allowed(k, i));
                if (k == cell::x || !expected_allowed(k, i))
                    continue;
                const initial_kind eff = i == initial_kind::unspecified ? expected_default(k) : i;
                EXPECT_EQ(flm::fmu::effective_initial(c, v, i), eff);
                EXPECT_EQ(flm::fmu::start_required(c, v, i), expected_start_required(k, c, i));
            }
        }
    }
}

TEST(Rules, StartRequiredSpotChecks) {
    // Written out by hand for the cells the framework's declaration helpers produce.
    EXPECT_TRUE(
        flm::fmu::start_required(causality::parameter, variability::fixed, initial_kind::unspecified));
    EXPECT_TRUE(flm::fmu::start_required(causality::parameter, variability::tunable, initial_kind::exact));
    EXPECT_FALSE(flm::fmu::start_required(causality::calculated_parameter, variability::fixed,
                                          initial_kind::unspecified));
    EXPECT_TRUE(
        flm::fmu::start_required(causality::calculated_parameter, variability::fixed, initial_kind::approx));
    EXPECT_TRUE(
        flm::fmu::start_required(causality::input, variability::continuous, initial_kind::unspecified));
    EXPECT_FALSE(
        flm::fmu::start_required(causality::output, variability::continuous, initial_kind::unspecified));
    EXPECT_TRUE(flm::fmu::start_required(causality::output, variability::continuous, initial_kind::exact));
    EXPECT_TRUE(flm::fmu::start_required(causality::output, variability::discrete, initial_kind::approx));
    EXPECT_TRUE(flm::fmu::start_required(causality::local, variability::constant, initial_kind::unspecified));
    EXPECT_FALSE(
        flm::fmu::start_required(causality::local, variability::continuous, initial_kind::calculated));
    EXPECT_FALSE(
        flm::fmu::start_required(causality::independent, variability::continuous, initial_kind::unspecified));
}

TEST(Rules, ValidateDeclarationAcceptsLegalAndRejectsIllegalCellsNamingTheVariable) {
    int accepted = 0;
    int rejected = 0;
    for (const auto c : all_causalities) {
        for (const auto v : all_variabilities) {
            for (const auto i : all_initials) {
                const cell k = cell_of(c, v);
                const std::string name = "pkg.v_" + cell_name(c, v, i);
                const auto s = spec_for(c, v, i, name);
                SCOPED_TRACE(name);
                if (expected_allowed(k, i)) {
                    EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
                    ++accepted;
                } else {
                    try {
                        flm::fmu::validate_declaration(s);
                        ADD_FAILURE() << "no declaration_error";
                    } catch (const declaration_error& e) {
                        EXPECT_NE(std::string(e.what()).find("'" + name + "'"), std::string::npos)
                            << e.what();
                    }
                    ++rejected;
                }
            }
        }
    }
    // A, B: 2 cells x (none, exact); C: 4 x (none, approx, calculated); D: 2 x none; E: 4 x all four; F:
    // none.
    EXPECT_EQ(accepted, 2 * 2 + 2 * 2 + 4 * 3 + 2 * 1 + 4 * 4 + 1 * 1);
    EXPECT_EQ(accepted + rejected, 6 * 5 * 4);
}

TEST(Rules, IllegalCombinationMessageNamesCausalityAndVariability) {
    try {
        flm::fmu::validate_declaration(
            spec_for(causality::input, variability::fixed, initial_kind::unspecified, "u"));
        FAIL() << "no declaration_error";
    } catch (const declaration_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'u'"), std::string::npos) << m;
        EXPECT_NE(m.find("input"), std::string::npos) << m;
        EXPECT_NE(m.find("fixed"), std::string::npos) << m;
    }
}

// Expects validate_declaration(s) to throw declaration_error with a message naming s.name and
// containing `fragment`.
void expect_rejected(const flm::fmu::variable_spec& s, const std::string& fragment) {
    try {
        flm::fmu::validate_declaration(s);
        ADD_FAILURE() << "no declaration_error for '" << s.name << "' (" << fragment << ")";
    } catch (const declaration_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'" + s.name + "'"), std::string::npos) << m;
        EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
}

TEST(Rules, OnlyRealVariablesCanBeContinuous) {
    for (const auto t : {var_type::integer, var_type::boolean, var_type::string}) {
        auto s = spec_for(causality::local, variability::continuous, initial_kind::unspecified, "n");
        s.type = t;
        SCOPED_TRACE(std::string(to_string(t)));
        expect_rejected(s, "continuous");
        s.variability = variability::discrete; // the same variable as discrete is fine
        EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
    }
}

TEST(Rules, IndependentVariableMustBeReal) {
    auto s = spec_for(causality::independent, variability::continuous, initial_kind::unspecified, "time");
    EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
    s.type = var_type::integer;
    expect_rejected(s, "Real");
}

TEST(Rules, UnitsOnlyOnRealVariables) {
    for (const auto t : {var_type::integer, var_type::boolean, var_type::string}) {
        SCOPED_TRACE(std::string(to_string(t)));
        auto s = spec_for(causality::parameter, variability::fixed, initial_kind::unspecified, "n");
        s.type = t;
        EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
        // std::string(...) moves in: GCC 12 reports a false -Wrestrict on assigning a literal here.
        s.unit = std::string("s");
        expect_rejected(s, "unit");
        s.unit.clear();
        s.display_unit = std::string("deg");
        expect_rejected(s, "unit");
    }
}

TEST(Rules, DisplayUnitNeedsAUnit) {
    auto s = spec_for(causality::parameter, variability::fixed, initial_kind::unspecified, "angle");
    s.display_unit = "deg";
    expect_rejected(s, "displayUnit");
    s.unit = "rad";
    EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
}

TEST(Rules, MinGreaterThanMaxIsRejected) {
    auto s = spec_for(causality::parameter, variability::fixed, initial_kind::unspecified, "k");
    s.min = 2.0;
    s.max = 1.0;
    expect_rejected(s, "min");
    s.max = 2.0; // min == max is a legal (if odd) range
    EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
    s.max.reset(); // only one bound
    EXPECT_NO_THROW(flm::fmu::validate_declaration(s));
}

TEST(Rules, OnlyOutputsDeclareDependencies) {
    for (const auto c :
         {causality::parameter, causality::calculated_parameter, causality::input, causality::local}) {
        const auto v =
            c == causality::input || c == causality::local ? variability::continuous : variability::fixed;
        auto s = spec_for(c, v, initial_kind::unspecified, "w");
        s.dependencies = {"u"};
        SCOPED_TRACE(std::string(to_string(c)));
        expect_rejected(s, "dependencies");
    }
    auto out = spec_for(causality::output, variability::continuous, initial_kind::unspecified, "y");
    out.dependencies = {"u"};
    EXPECT_NO_THROW(flm::fmu::validate_declaration(out));
}

// ----- variable_table: rules that need the whole table ---------------------------------------

void expect_table_rejected(const flm::fmu::variable_table& t, const std::string& name,
                           const std::string& fragment) {
    try {
        t.validate();
        ADD_FAILURE() << "no declaration_error (" << fragment << ")";
    } catch (const declaration_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'" + name + "'"), std::string::npos) << m;
        EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
}

struct members {
    double u = 0.0, u2 = 0.0, p = 1.0, y = 0.0, y2 = 0.0;
    int n = 1;
};

TEST(VariableTable, ValueReferencesFollowDeclarationOrder) {
    members m;
    flm::fmu::variable_table t;
    t.add("p", &m.p, causality::parameter, variability::fixed);
    t.add("n", &m.n, causality::parameter, variability::fixed);
    t.add("u", &m.u, causality::input, variability::continuous);
    ASSERT_EQ(t.entries().size(), 3U);
    for (unsigned i = 0; i < 3; ++i) {
        EXPECT_EQ(t.entries()[i].spec.value_reference, i);
        EXPECT_EQ(t.find(i), i);
    }
    EXPECT_EQ(t.find("n"), 1U);
    EXPECT_EQ(t.entries()[1].spec.type, var_type::integer);
    EXPECT_EQ(t.find("nope"), flm::fmu::variable_table::npos);
    EXPECT_EQ(t.find(3U), flm::fmu::variable_table::npos);
    EXPECT_NO_THROW(t.validate());
}

TEST(VariableTable, DuplicateAndEmptyNamesAreRejected) {
    members m;
    flm::fmu::variable_table t;
    t.add("p", &m.p, causality::parameter, variability::fixed);
    try {
        t.add("p", &m.y, causality::output, variability::continuous);
        ADD_FAILURE() << "duplicate name accepted";
    } catch (const declaration_error& e) {
        EXPECT_NE(std::string(e.what()).find("'p'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(t.add("", &m.y, causality::output, variability::continuous), declaration_error);
    EXPECT_EQ(t.entries().size(), 1U);
}

TEST(VariableTable, ValidateRunsTheDeclarationRules) {
    members m;
    flm::fmu::variable_table t;
    t.add("p", &m.p, causality::parameter, variability::fixed).variability(variability::continuous);
    expect_table_rejected(t, "p", "parameter");
}

TEST(VariableTable, NonRealContinuousIsRejected) {
    members m;
    flm::fmu::variable_table t;
    t.add("n", &m.n, causality::local, variability::continuous);
    expect_table_rejected(t, "n", "continuous");
}

TEST(VariableTable, UnknownUnitIsRejected) {
    members m;
    flm::fmu::variable_table t;
    t.add("p", &m.p, causality::parameter, variability::fixed).unit("furlong");
    expect_table_rejected(t, "p", "furlong");
}

TEST(VariableTable, UnknownDisplayUnitIsRejected) {
    members m;
    flm::fmu::variable_table t;
    t.add("p", &m.p, causality::parameter, variability::fixed).unit("rad").display_unit("grad");
    expect_table_rejected(t, "p", "grad");
    t.entries()[0].spec.display_unit = "deg"; // defined for rad
    EXPECT_NO_THROW(t.validate());
    t.entries()[0].spec.display_unit = "cm"; // defined, but for m
    expect_table_rejected(t, "p", "cm");
}

TEST(VariableTable, DependencyMustNameAnInput) {
    members m;
    flm::fmu::variable_table t;
    t.add("u", &m.u, causality::input, variability::continuous);
    t.add("p", &m.p, causality::parameter, variability::fixed);
    t.add("y2", &m.y2, causality::output, variability::continuous);
    auto y = t.add("y", &m.y, causality::output, variability::continuous);
    y.depends_on({"u"});
    EXPECT_NO_THROW(t.validate());
    for (const char* bad : {"p", "y2", "nobody", "y"}) {
        SCOPED_TRACE(bad);
        t.entries()[3].spec.dependencies = {"u", bad};
        expect_table_rejected(t, "y", std::string("'") + bad + "'");
    }
}

TEST(VariableTable, DependencyDeclaredBeforeItsInputIsFine) {
    members m;
    flm::fmu::variable_table t;
    t.add("y", &m.y, causality::output, variability::continuous).depends_on({"u"});
    t.add("u", &m.u, causality::input, variability::continuous);
    EXPECT_NO_THROW(t.validate());
}

TEST(VariableTable, NonFiniteStartIsRejectedWhereAStartIsWritten) {
    members m;
    m.u = std::numeric_limits<double>::quiet_NaN();
    m.y = std::numeric_limits<double>::infinity(); // calculated output: no start, so no check
    flm::fmu::variable_table t;
    t.add("y", &m.y, causality::output, variability::continuous);
    EXPECT_NO_THROW(t.validate());
    t.add("u", &m.u, causality::input, variability::continuous);
    expect_table_rejected(t, "u", "finite");
}

// A start value outside [min, max] could not be set, nor restored from an FMU state.
TEST(VariableTable, StartOutsideMinMaxIsRejectedWhereAStartIsWritten) {
    members m;
    m.u = 2.0;
    m.y = 5.0; // calculated output: no start, so no check
    flm::fmu::variable_table t;
    t.add("y", &m.y, causality::output, variability::continuous).max(1.0);
    EXPECT_NO_THROW(t.validate());
    t.add("u", &m.u, causality::input, variability::continuous).min(-1.0).max(1.0);
    expect_table_rejected(t, "u", "outside");
    m.u = 1.0;
    EXPECT_NO_THROW(t.validate()) << "the bounds themselves are inside";
    m.n = 0;
    t.add("n", &m.n, causality::parameter, variability::fixed).min(1);
    expect_table_rejected(t, "n", "outside");
}

TEST(VariableTable, EveryDeclarationRuleIsCheckedByValidate) {
    // Every illegal cell of the table must also be caught at the table level.
    for (const auto c : all_causalities) {
        for (const auto v : all_variabilities) {
            if (cell_of(c, v) != cell::x)
                continue;
            members m;
            flm::fmu::variable_table t;
            t.add("bad", &m.p, c, v);
            SCOPED_TRACE(cell_name(c, v, initial_kind::unspecified));
            EXPECT_THROW(t.validate(), declaration_error);
        }
    }
}

TEST(Variable, EnumSpellingsAreTheXmlOnes) {
    EXPECT_EQ(to_string(var_type::real), "Real");
    EXPECT_EQ(to_string(var_type::integer), "Integer");
    EXPECT_EQ(to_string(var_type::boolean), "Boolean");
    EXPECT_EQ(to_string(var_type::string), "String");
    EXPECT_EQ(to_string(causality::parameter), "parameter");
    EXPECT_EQ(to_string(causality::calculated_parameter), "calculatedParameter");
    EXPECT_EQ(to_string(causality::input), "input");
    EXPECT_EQ(to_string(causality::output), "output");
    EXPECT_EQ(to_string(causality::local), "local");
    EXPECT_EQ(to_string(causality::independent), "independent");
    EXPECT_EQ(to_string(variability::constant), "constant");
    EXPECT_EQ(to_string(variability::fixed), "fixed");
    EXPECT_EQ(to_string(variability::tunable), "tunable");
    EXPECT_EQ(to_string(variability::discrete), "discrete");
    EXPECT_EQ(to_string(variability::continuous), "continuous");
    EXPECT_EQ(to_string(initial_kind::unspecified), "");
    EXPECT_EQ(to_string(initial_kind::exact), "exact");
    EXPECT_EQ(to_string(initial_kind::approx), "approx");
    EXPECT_EQ(to_string(initial_kind::calculated), "calculated");
}

} // namespace
