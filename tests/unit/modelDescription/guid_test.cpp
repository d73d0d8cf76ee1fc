// GUID from the interface (STYLE 6.2.5): the same table gives the same GUID, any single changed
// attribute gives a different one, and the format is {8-4-4-4-12} lower-case hex.

#include <cmath>
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/guid.hpp"
#include "test_models.hpp"

namespace {

using flm::fmu::causality;
using flm::fmu::initial_kind;
using flm::fmu::var_type;
using flm::fmu::variability;
using flm_test::open_model;

// The reference interface. Every attribute the mutations below touch is present.
void declare(open_model& m) {
    m.r[0] = 0.1;
    m.r[1] = 2.0;
    m.r[5] = -1.5;
    m.i[0] = 3;
    m.b[0] = true;
    m.s[0] = "text";
    m.parameter("T", &m.r[0]).unit("s").min(1e-9).max(10.0).describe("Time constant");
    m.tunable_parameter("angle", &m.r[1]).unit("rad").display_unit("deg").describe("Angle");
    m.parameter("n", &m.i[0]).min(1).max(100).describe("Count");
    m.parameter("flag", &m.b[0]);
    m.parameter("label", &m.s[0]);
    m.input("u", &m.r[2]).describe("Input");
    m.input("w", &m.r[3]);
    m.output("y", &m.r[4]).describe("Output");
    m.output("e", &m.r[5]).initial(initial_kind::exact).depends_on({"u"});
}

std::string guid_of(const open_model& m, const flm::fmu::model_info& info) {
    return flm::fmu::interface_guid(info, m.variables());
}

std::string reference_guid() {
    open_model m;
    declare(m);
    return guid_of(m, flm_test::small_info());
}

flm::fmu::variable_spec& spec(open_model& m, const char* name) {
    return m.variables().entries().at(m.variables().find(name)).spec;
}

/// "{8-4-4-4-12}" with lower-case hex digits (checked by hand: std::regex trips GCC 12's
/// -Wmaybe-uninitialized in the sanitizer tree).
bool is_guid_format(const std::string& g) {
    const std::string shape = "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}";
    if (g.size() != shape.size())
        return false;
    for (std::size_t k = 0; k < g.size(); ++k) {
        const char c = g[k];
        const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
        if (shape[k] == 'x' ? !hex : c != shape[k])
            return false;
    }
    return true;
}

TEST(Guid, Format) {
    const std::string g = reference_guid();
    EXPECT_TRUE(is_guid_format(g)) << g;
    EXPECT_EQ(g.size(), 38U);
    EXPECT_FALSE(is_guid_format("{6E9CEC0F-977A-EFBB-0D14-5DE90EB5C468}")); // the checker itself
    EXPECT_FALSE(is_guid_format("6e9cec0f-977a-efbb-0d14-5de90eb5c468"));
}

TEST(Guid, SameTableSameGuid) {
    open_model a;
    declare(a);
    open_model b; // separately constructed, different addresses
    declare(b);
    const auto info = flm_test::small_info();
    EXPECT_EQ(guid_of(a, info), guid_of(b, info));
    EXPECT_EQ(flm::fmu::canonical_interface(info, a.variables()),
              flm::fmu::canonical_interface(info, b.variables()));
    EXPECT_EQ(guid_of(a, info), guid_of(a, info));
    EXPECT_EQ(guid_of(a, info), reference_guid());
}

TEST(Guid, EmptyTableHasAGuidToo) {
    open_model m;
    const std::string g = guid_of(m, flm_test::small_info());
    EXPECT_TRUE(is_guid_format(g)) << g;
    EXPECT_NE(g, reference_guid());
}

struct mutation {
    const char* what;
    std::function<void(open_model&, flm::fmu::model_info&)> apply;
};

// Each mutation changes exactly one attribute of the reference interface (the type is covered
// by TypeAloneChangesTheGuid, where the binding changes with it).
const std::vector<mutation>& mutations() {
    static const std::vector<mutation> all = {
        {"variable name",
         [](open_model& m, auto&) {
             spec(m, "T").name = "Tau";
         }},
        {"value reference",
         [](open_model& m, auto&) {
             spec(m, "y").value_reference = 42;
         }},
        {"declaration (vr) order: swap u and w",
         [](open_model& m, auto&) {
             auto& e = m.variables().entries();
             std::swap(e[5].spec.name, e[6].spec.name);
             std::swap(e[5].spec.description, e[6].spec.description);
         }},
        {"causality output -> local",
         [](open_model& m, auto&) {
             spec(m, "y").causality = causality::local;
         }},
        {"variability continuous -> discrete",
         [](open_model& m, auto&) {
             spec(m, "y").variability = variability::discrete;
         }},
        {"variability fixed -> tunable",
         [](open_model& m, auto&) {
             spec(m, "T").variability = variability::tunable;
         }},
        {"initial unspecified -> calculated",
         [](open_model& m, auto&) {
             spec(m, "y").initial = initial_kind::calculated;
         }},
        {"initial exact -> approx",
         [](open_model& m, auto&) {
             spec(m, "e").initial = initial_kind::approx;
         }},
        {"Real start value",
         [](open_model& m, auto&) {
             m.r[0] = std::nextafter(0.1, 1.0);
         }},
        {"Real start value -0.0 vs 0.0",
         [](open_model& m, auto&) {
             m.r[2] = -0.0;
         }},
        {"Integer start value",
         [](open_model& m, auto&) {
             m.i[0] = 4;
         }},
        {"Boolean start value",
         [](open_model& m, auto&) {
             m.b[0] = false;
         }},
        {"String start value",
         [](open_model& m, auto&) {
             m.s[0] = "text ";
         }},
        {"unit",
         [](open_model& m, auto&) {
             spec(m, "angle").unit = "rad/s";
         }},
        {"unit removed",
         [](open_model& m, auto&) {
             spec(m, "T").unit.clear();
         }},
        {"display unit",
         [](open_model& m, auto&) {
             spec(m, "angle").display_unit.clear();
         }},
        {"description",
         [](open_model& m, auto&) {
             spec(m, "u").description = "Input.";
         }},
        {"min",
         [](open_model& m, auto&) {
             spec(m, "T").min = 1e-10;
         }},
        {"min removed",
         [](open_model& m, auto&) {
             spec(m, "n").min.reset();
         }},
        {"max",
         [](open_model& m, auto&) {
             spec(m, "T").max = 11.0;
         }},
        {"max added",
         [](open_model& m, auto&) {
             spec(m, "angle").max = 3.0;
         }},
        {"dependency added",
         [](open_model& m, auto&) {
             spec(m, "y").dependencies = {"u"};
         }},
        {"dependency changed",
         [](open_model& m, auto&) {
             spec(m, "e").dependencies = {"w"};
         }},
        {"dependency removed",
         [](open_model& m, auto&) {
             spec(m, "e").dependencies.clear();
         }},
        {"dependency moved to the next variable",
         [](open_model& m, auto&) {
             // y has none and e has {u}: give y {u} and e none (same multiset of fields).
             spec(m, "y").dependencies = {"u"};
             spec(m, "e").dependencies.clear();
         }},
        {"model identifier",
         [](open_model&, flm::fmu::model_info& i) {
             i.model_identifier = "flm_unit_model2";
         }},
        {"model name",
         [](open_model&, flm::fmu::model_info& i) {
             i.model_name = "other";
         }},
        {"canHandleVariableCommunicationStepSize",
         [](open_model&, flm::fmu::model_info& i) {
             i.caps.can_handle_variable_step = false;
         }},
        {"canInterpolateInputs",
         [](open_model&, flm::fmu::model_info& i) {
             i.caps.can_interpolate_inputs = true;
         }},
        {"maxOutputDerivativeOrder",
         [](open_model&, flm::fmu::model_info& i) {
             i.caps.max_output_derivative_order = 1;
         }},
        {"canGetAndSetFMUstate",
         [](open_model&, flm::fmu::model_info& i) {
             i.caps.can_get_and_set_fmu_state = false;
         }},
        {"canSerializeFMUstate",
         [](open_model&, flm::fmu::model_info& i) {
             i.caps.can_serialize_fmu_state = false;
         }},
    };
    return all;
}

TEST(Guid, AnySingleChangedAttributeChangesTheGuid) {
    const std::string ref = reference_guid();
    std::set<std::string> seen{ref};
    for (const auto& mu : mutations()) {
        SCOPED_TRACE(mu.what);
        open_model m;
        declare(m);
        auto info = flm_test::small_info();
        mu.apply(m, info);
        const std::string g = guid_of(m, info);
        EXPECT_NE(g, ref);
        EXPECT_TRUE(is_guid_format(g)) << g;
        EXPECT_TRUE(seen.insert(g).second) << "two different mutations gave the same GUID " << g;
    }
}

TEST(Guid, TypeAloneChangesTheGuid) {
    // A Real 1.0 and an Integer 1 have the same start text "1": only the type differs.
    double real_one = 1.0;
    int int_one = 1;
    flm::fmu::variable_table a;
    a.add("k", &real_one, causality::parameter, variability::fixed);
    flm::fmu::variable_table b;
    b.add("k", &int_one, causality::parameter, variability::fixed);
    ASSERT_EQ(b.entries()[0].spec.type, var_type::integer);
    const auto info = flm_test::small_info();
    EXPECT_NE(flm::fmu::interface_guid(info, a), flm::fmu::interface_guid(info, b));
}

TEST(Guid, DeclarationOrderChangesTheGuid) {
    double x = 0.0, z = 0.0;
    flm::fmu::variable_table a;
    a.add("x", &x, causality::input, variability::continuous);
    a.add("z", &z, causality::input, variability::continuous);
    flm::fmu::variable_table b;
    b.add("z", &z, causality::input, variability::continuous);
    b.add("x", &x, causality::input, variability::continuous);
    const auto info = flm_test::small_info();
    EXPECT_NE(flm::fmu::interface_guid(info, a), flm::fmu::interface_guid(info, b));
}

TEST(Guid, FieldBoundariesDoNotCollide) {
    // "ab"+"c" and "a"+"bc" in adjacent fields must not give the same canonical text.
    double v = 0.0;
    flm::fmu::variable_table a;
    a.add("ab", &v, causality::local, variability::continuous).describe("c");
    flm::fmu::variable_table b;
    b.add("a", &v, causality::local, variability::continuous).describe("bc");
    const auto info = flm_test::small_info();
    EXPECT_NE(flm::fmu::canonical_interface(info, a), flm::fmu::canonical_interface(info, b));
    EXPECT_NE(flm::fmu::interface_guid(info, a), flm::fmu::interface_guid(info, b));
}

} // namespace

namespace {

using flm::fmu::fmi_standard;

// The FMI 3.0 instantiationToken follows the same scheme but differs from the FMI 2.0 GUID of the
// same table, so that an FMU state or an instance of one interface cannot pass for the other's.
TEST(Guid, EachStandardHasItsOwnToken) {
    open_model m;
    declare(m);
    const auto info = flm_test::small_info();
    const std::string v2 = flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi2);
    const std::string v3 = flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi3);
    EXPECT_TRUE(is_guid_format(v3)) << v3;
    EXPECT_NE(v2, v3);
    EXPECT_EQ(v2, reference_guid()) << "the FMI 2.0 GUID is the default and did not change";
    open_model other;
    declare(other);
    spec(other, "T").max = 11.0;
    EXPECT_NE(flm::fmu::interface_guid(info, other.variables(), fmi_standard::fmi3), v3);
}

TEST(Guid, InstanceTagsAreNonZeroAndFollowTheGuid) {
    open_model m;
    declare(m);
    const auto info = flm_test::small_info();
    const std::string v2 = flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi2);
    const std::string v3 = flm::fmu::interface_guid(info, m.variables(), fmi_standard::fmi3);
    EXPECT_NE(flm::fmu::instance_tag(v2), 0U);
    EXPECT_NE(flm::fmu::instance_tag(""), 0U);
    EXPECT_EQ(flm::fmu::instance_tag(v2), flm::fmu::instance_tag(std::string(v2)));
    EXPECT_NE(flm::fmu::instance_tag(v2), flm::fmu::instance_tag(v3));
    std::set<std::uint64_t> tags;
    for (int k = 0; k < 1000; ++k)
        tags.insert(flm::fmu::instance_tag("{guid-" + std::to_string(k) + "}"));
    EXPECT_EQ(tags.size(), 1000U) << "instance tags of different GUIDs collide";
}

} // namespace
