#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/system.hpp"
#include "mock_slave.hpp"
#include "test_support.hpp"

using namespace flm::master;
using namespace flm::master::test;

namespace {

// plant: u (input, 1), x (output, 2, no feedthrough); controller: x (input, 1), u (output, 2,
// depends on x).
system_structure plant_and_controller(bool controller_feedthrough = true, bool plant_feedthrough = false) {
    system_structure s;
    s.add_instance("plant",
                   mock_description("plant", {{"u", causality::input, {}},
                                              {"x", causality::output,
                                               plant_feedthrough ? std::nullopt
                                                                 : std::optional<std::vector<std::size_t>>(
                                                                       std::vector<std::size_t>{})},
                                              {"p", causality::parameter, {}}}));
    s.add_instance(
        "ctrl", mock_description(
                    "ctrl", {{"x", causality::input, {}},
                             {"u", causality::output,
                              controller_feedthrough
                                  ? std::optional<std::vector<std::size_t>>(std::vector<std::size_t>{1})
                                  : std::optional<std::vector<std::size_t>>(std::vector<std::size_t>{})}}));
    return s;
}

void expect_refused(system_structure& s, const std::string& from, const std::string& to,
                    const std::string& fragment) {
    try {
        s.connect(variable_id::parse(from), variable_id::parse(to));
        FAIL() << "accepted " << from << " -> " << to;
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_connection);
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(from + " -> " + to), std::string::npos) << e.what();
    }
}

TEST(system_structure, connection_checks_give_reasons) {
    auto s = plant_and_controller();
    expect_refused(s, "nope.x", "ctrl.x", "no instance named 'nope'");
    expect_refused(s, "plant.zz", "ctrl.x", "has no variable 'zz'");
    expect_refused(s, "plant.u", "ctrl.x", "the source is input, not an output");
    expect_refused(s, "plant.x", "ctrl.u", "the target is output, not an input");
    expect_refused(s, "plant.p", "ctrl.x", "the source is parameter");
    s.connect(variable_id::parse("plant.x"), variable_id::parse("ctrl.x"));
    s.add_instance("other", mock_description("other", {{"y", causality::output, {}}}));
    expect_refused(s, "other.y", "ctrl.x", "already has the source plant.x");
}

TEST(system_structure, types_must_be_equal) {
    auto s = plant_and_controller();
    auto md = mock_description("int", {{"n", causality::output, {}}});
    md->variables[0].type = var_type::integer;
    s.add_instance("counter", md);
    expect_refused(s, "counter.n", "ctrl.x", "types differ (Integer -> Real)");
}

TEST(system_structure, instance_names_are_checked) {
    system_structure s;
    auto md = mock_description("m", {});
    s.add_instance("a", md);
    EXPECT_THROW(s.add_instance("a", md), error);
    EXPECT_THROW(s.add_instance("", md), error);
    EXPECT_THROW(s.add_instance("x..y", md), error);
    EXPECT_THROW(s.add_instance("x.", md), error);
    // "a" and "a.b" would make "a.b.x" ambiguous: refused in either order.
    EXPECT_THROW(s.add_instance("a.b", md), error);
    s.add_instance("sub.c", md); // a flattened sub-system's instance
    try {
        s.add_instance("sub", md);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("'sub.<variable>' would be ambiguous"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(s.add_instance("sub.c.d", md), error);
    s.add_instance("sub.d", md);
    EXPECT_EQ(s.instance_index("sub.d"), 2u);
}

TEST(system_structure, dotted_names_resolve_after_the_instance) {
    system_structure s;
    s.add_instance("sub.inner.c",
                   mock_description("m", {{"x.y", causality::output, {}}, {"u", causality::input, {}}}));
    // variable_id::parse splits at the first '.', resolve finds the instance whose name begins the text.
    const auto r = s.resolve(variable_id::parse("sub.inner.c.x.y"));
    EXPECT_EQ(r.instance, 0u);
    EXPECT_EQ(r.variable, 0u);
    EXPECT_EQ(s.name_of(r), "sub.inner.c.x.y");
    EXPECT_EQ(s.resolve({"sub.inner.c", "u"}).variable, 1u);
    try {
        (void)s.resolve(variable_id::parse("sub.other.u"));
        FAIL();
    } catch (const error& e) {
        EXPECT_STREQ(e.what(), "no instance named 'sub'");
    }
    EXPECT_THROW((void)s.resolve(variable_id::parse("sub.inner.c.nope")), error);
}

TEST(system_structure, transforms_must_fit_the_connection_type) {
    auto s = plant_and_controller();
    s.connect({"plant", "x"}, {"ctrl", "x"}, value_transform::linear({2.0, 0.0}));
    EXPECT_EQ(s.connections().back().transform.type(), value_transform::kind::affine);
    auto t = plant_and_controller();
    try {
        t.connect({"plant", "x"}, {"ctrl", "x"}, value_transform::booleans({{true, false}}));
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(
            std::string(e.what()).find("the transformation {true->false} does not apply to Real values"),
            std::string::npos)
            << e.what();
    }
}

TEST(system_structure, a_long_chain_is_ordered_source_before_target) {
    // 2000 instances, each output feeding the next one's input, added in reverse: the Gauss-Seidel
    // order must still read each output before setting the input it feeds, and read each once.
    system_structure s;
    constexpr std::size_t n = 2000;
    auto md = mock_description(
        "m", {{"u", causality::input, {}}, {"y", causality::output, std::vector<std::size_t>{1}}});
    for (std::size_t i = 0; i < n; ++i)
        s.add_instance(numbered("c", i), md);
    for (std::size_t i = n - 1; i > 0; --i)
        s.connect({numbered("c", i - 1), "y"}, {numbered("c", i), "u"});
    const auto order = s.gauss_seidel_order();
    ASSERT_EQ(order.size(), 2 * (n - 1));
    std::vector<std::size_t> position(n, 0); // position of get c_i.y
    for (std::size_t k = 0; k < order.size(); ++k)
        if (order[k].kind == transfer_op::get)
            position[order[k].var.instance] = k;
    for (std::size_t k = 0; k < order.size(); ++k)
        if (order[k].kind == transfer_op::set) {
            const std::size_t target = order[k].var.instance;
            EXPECT_LT(position[target - 1], k)
                << "c" << target - 1 << ".y must be read before c" << target << ".u is set";
            if (target + 1 < n) { // c_target.y depends on c_target.u: read after it is set
                EXPECT_GT(position[target], k);
            }
        }
}

TEST(system_structure, once_per_process_conflict_is_refused) {
    system_structure s;
    auto md = mock_description("single", {});
    md->co_simulation.can_be_instantiated_only_once_per_process = true;
    s.add_instance("a", md);
    try {
        s.add_instance("b", md);
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("canBeInstantiatedOnlyOncePerProcess"), std::string::npos);
    }
}

TEST(system_structure, parameters_are_checked) {
    auto s = plant_and_controller();
    s.set_parameter(variable_id::parse("plant.p"), 3); // an int is fine for a Real
    EXPECT_EQ(std::get<double>(s.parameters().at(0).v), 3.0);
    s.set_parameter(variable_id::parse("plant.p"), 4.5); // replaces
    EXPECT_EQ(s.parameters().size(), 1u);
    EXPECT_THROW(s.set_parameter(variable_id::parse("plant.x"), 1.0), error); // an output
    EXPECT_THROW(s.set_parameter(variable_id::parse("plant.p"), std::string("a")), error);
    EXPECT_THROW(s.set_parameter(variable_id::parse("plant.nope"), 1.0), error);
}

TEST(system_structure, gauss_seidel_order_follows_dependencies) {
    auto s = plant_and_controller();
    s.connect(variable_id::parse("ctrl.u"), variable_id::parse("plant.u")); // added first on purpose
    s.connect(variable_id::parse("plant.x"), variable_id::parse("ctrl.x"));
    std::vector<std::string> ops;
    for (const auto& op : s.gauss_seidel_order())
        ops.push_back((op.kind == transfer_op::get ? "get " : "set ") + s.name_of(op.var));
    EXPECT_EQ(ops, (std::vector<std::string>{"get plant.x", "set ctrl.x", "get ctrl.u", "set plant.u"}));
}

TEST(system_structure, direct_feedthrough_cycle_is_an_algebraic_loop) {
    auto s = plant_and_controller(true, true);
    s.connect(variable_id::parse("plant.x"), variable_id::parse("ctrl.x"));
    s.connect(variable_id::parse("ctrl.u"), variable_id::parse("plant.u"));
    try {
        s.gauss_seidel_order();
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::algebraic_loop);
        const std::string msg = e.what();
        for (const char* n : {"plant.x", "ctrl.x", "ctrl.u", "plant.u", "--jacobi"})
            EXPECT_NE(msg.find(n), std::string::npos) << msg;
    }
    EXPECT_EQ(s.jacobi_order().size(), 4u); // Jacobi breaks it
}

TEST(system_structure, value_parsing_by_type) {
    model_description md;
    type_definition t;
    t.name = "Mode";
    t.type = var_type::enumeration;
    t.items = {{"off", 0, ""}, {"on", 5, ""}};
    md.types.push_back(t);
    scalar_variable e;
    e.type = var_type::enumeration;
    e.declared_type = "Mode";
    EXPECT_EQ(std::get<int>(parse_value(e, md, "on", "e")), 5);
    EXPECT_EQ(std::get<int>(parse_value(e, md, "2", "e")), 2);
    EXPECT_THROW(parse_value(e, md, "maybe", "e"), error);
    scalar_variable b;
    b.type = var_type::boolean;
    EXPECT_EQ(std::get<bool>(parse_value(b, md, "true", "b")), true);
    EXPECT_THROW(parse_value(b, md, "yes", "b"), error);
    scalar_variable r;
    EXPECT_EQ(std::get<double>(parse_value(r, md, "1e-3", "r")), 1e-3);
    EXPECT_THROW(parse_value(r, md, "1.0x", "r"), error);
}

} // namespace
