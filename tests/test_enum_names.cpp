// The enums' name tables (include/mesotherm/enum_names.hpp): every value has one name that
// round-trips name -> value -> name through the public parse and to_string functions, aliases
// parse to their value, unknown names are refused listing the known ones, the case schema offers
// exactly the table's names, and every method has one integrator back end.
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "integrators/backends.hpp"
#include "io/case_option_builders.hpp"
#include "io/case_schema.hpp"
#include "io/h5md_names.hpp"
#include "mesotherm/box.hpp"
#include "mesotherm/enum_names.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/ode_problem.hpp"

namespace mesotherm {
namespace {

// The message of the Error @p parse throws for @p name, or "" when it throws none.
template <class Parse>
std::string refusal(Parse parse, const std::string& name) {
    try {
        parse(name);
    } catch (const Error& error) {
        return error.what();
    }
    return "";
}

// @p table names each value 0 .. last exactly once; each name and alias parses to its value
// through @p parse and the value's to_string is its name; an unknown name is refused as
// "unknown <what> '<name>' (known: <names>)".
template <class Enum, std::size_t N, class Parse>
void expect_round_trip(const EnumName<Enum> (&table)[N], Enum last, Parse parse, const std::string& what) {
    std::set<int> named;
    std::set<std::string> spellings;
    std::string known;
    for (const EnumName<Enum>& entry : table) {
        SCOPED_TRACE(entry.name);
        EXPECT_TRUE(spellings.insert(entry.name).second) << "spelled twice";
        EXPECT_EQ(parse(entry.name), entry.value);
        if (entry.spelling == Spelling::Alias) continue;
        EXPECT_TRUE(named.insert(static_cast<int>(entry.value)).second) << "a second name for one value";
        EXPECT_EQ(to_string(entry.value), entry.name);
        EXPECT_EQ(to_string(parse(entry.name)), entry.name);
        known += (known.empty() ? "" : ", ") + std::string(entry.name);
    }
    std::set<int> every;
    for (int value = 0; value <= static_cast<int>(last); ++value) every.insert(value);
    EXPECT_EQ(named, every) << "not every value of the enum has a name";
    EXPECT_EQ(refusal(parse, "no-such-name"), "unknown " + what + " 'no-such-name' (known: " + known + ")");
}

TEST(EnumNames, EveryValueRoundTripsThroughItsName) {
    expect_round_trip(method_names, Method::Verlet, parse_method, "method");
    expect_round_trip(linear_solver_names, LinearSolver::Gmres, parse_linear_solver, "linear solver");
    expect_round_trip(preconditioner_side_names, PreconditionerSide::Left, parse_preconditioner_side,
                      "preconditioner side");
    expect_round_trip(verlet_scheme_names, VerletScheme::GrootWarren, parse_verlet_scheme, "verlet scheme");
    expect_round_trip(block_solver_names, BlockSolver::Amg, parse_block_solver, "preconditioner");
    expect_round_trip(velocity_block_names, VelocityBlock::Exact, parse_velocity_block, "velocity block");
    expect_round_trip(pair_form_names, PairForm::Ostermeyer, parse_pair_form, "pair form");
    expect_round_trip(exponents_names, ManyBodyExponents::Paper, parse_exponents, "many-body exponents");
    expect_round_trip(mixing_mode_names, MixingMode::FirstOrder, parse_mixing_mode, "mixing mode");
    expect_round_trip(dissipation_weight_names, DissipationWeight::Unit, parse_dissipation_weight,
                      "dissipation weight");
    expect_round_trip(heating_mode_names, HeatingMode::Paper, parse_heating_mode, "heating mode");
    expect_round_trip(heat_closure_names, HeatClosure::Consistent, parse_heat_closure, "heat closure");
    expect_round_trip(lattice_kind_names, LatticeKind::SimpleCubic, parse_lattice_kind, "lattice");
    expect_round_trip(boundary_names, Boundary::Periodic, parse_boundary, "boundary");
    expect_round_trip(rhs_part_names, RhsPart::Implicit, parse_rhs_part, "part");
}

TEST(EnumNames, AliasesParseToTheirValue) {
    EXPECT_EQ(parse_pair_form("lennard-jones"), PairForm::LennardJones);
    EXPECT_EQ(parse_pair_form("lennard_jones"), PairForm::LennardJones);
    EXPECT_EQ(parse_mixing_mode("first_order"), MixingMode::FirstOrder);
    EXPECT_EQ(parse_dissipation_weight("potential-share"), DissipationWeight::PotentialShare);
    EXPECT_EQ(parse_lattice_kind("simple_cubic"), LatticeKind::SimpleCubic);
    EXPECT_EQ(to_string(PairForm::LennardJones), "lj");
    EXPECT_EQ(enum_names(pair_form_names), (std::vector<std::string>{"lj", "ostermeyer"}));
}

TEST(EnumNames, H5mdBoundariesHaveTheirOwnSpelling) {
    EXPECT_EQ(std::string(name_of(h5md_boundary_names, Boundary::Free)), "none");
    EXPECT_EQ(std::string(name_of(h5md_boundary_names, Boundary::Periodic)), "periodic");
    for (const EnumName<Boundary>& entry : h5md_boundary_names)
        EXPECT_EQ(parse_enum(h5md_boundary_names, entry.name, "box boundary"), entry.value);
    EXPECT_EQ(refusal([](const std::string& name) { return parse_enum(h5md_boundary_names, name, "box boundary"); },
                      "free"),
              "unknown box boundary 'free' (known: periodic, none)");
}

// The schema's allowed values of `section.key` are the table's names, in its order, and its
// default is one of them.
template <class Enum, std::size_t N>
void expect_schema_lists(const std::string& section, const std::string& key, const EnumName<Enum> (&table)[N]) {
    SCOPED_TRACE(section + "." + key);
    const OptionSpec* option = find_option(section, key);
    ASSERT_NE(option, nullptr);
    EXPECT_EQ(option->range_text, doc_choices(enum_names(table)));
    bool default_named = false;
    for (const std::string& name : enum_names(table)) default_named |= option->default_text == "`\"" + name + "\"`";
    EXPECT_TRUE(default_named) << option->default_text;
}

TEST(EnumNames, TheSchemaOffersExactlyTheTablesNames) {
    expect_schema_lists("integrator", "method", method_names);
    expect_schema_lists("integrator", "linear_solver", linear_solver_names);
    expect_schema_lists("integrator", "verlet_scheme", verlet_scheme_names);
    expect_schema_lists("integrator", "preconditioner_side", preconditioner_side_names);
    expect_schema_lists("integrator", "preconditioner", block_solver_names);
    expect_schema_lists("integrator", "velocity_block", velocity_block_names);
    expect_schema_lists("potential", "pair", pair_form_names);
    expect_schema_lists("potential", "exponents", exponents_names);
    expect_schema_lists("potential", "mixing", mixing_mode_names);
    expect_schema_lists("dissipation", "weight", dissipation_weight_names);
    expect_schema_lists("heat", "heating", heating_mode_names);
    expect_schema_lists("heat", "closure", heat_closure_names);
    // Lattices are listed per dimension and boundaries per axis, in table order.
    const OptionSpec* lattice = find_option("system", "lattice");
    ASSERT_NE(lattice, nullptr);
    EXPECT_EQ(lattice->range_text, "`\"hex\"`, `\"square\"` (2D); `\"fcc\"`, `\"sc\"` (3D)");
    const std::vector<std::string> lattices = enum_names(lattice_kind_names);
    EXPECT_EQ(lattices, (std::vector<std::string>{"hex", "square", "fcc", "sc"}));
    const OptionSpec* boundary = find_option("system", "boundary");
    ASSERT_NE(boundary, nullptr);
    EXPECT_EQ(boundary->range_text, "each `\"" + enum_names(boundary_names).at(0) + "\"` or `\"" +
                                        enum_names(boundary_names).at(1) + "\"`");
    EXPECT_EQ(enum_names(boundary_names).size(), 2u);
}

TEST(IntegratorBackends, EveryMethodHasExactlyOneBackEnd) {
    for (const EnumName<Method>& entry : method_names) {
        SCOPED_TRACE(entry.name);
        int count = 0;
        for (const IntegratorBackend& backend : integrator_backends()) count += backend.method == entry.value;
        EXPECT_EQ(count, 1);
        EXPECT_NE(integrator_backend(entry.value).create, nullptr);
    }
    EXPECT_EQ(integrator_backends().size(), std::size(method_names));
    EXPECT_EQ(&integrator_backends(), &integrator_backends()) << "one table, built once";
}

TEST(IntegratorBackends, TheTableAgreesWithValidate) {
    for (const IntegratorBackend& backend : integrator_backends()) {
        SCOPED_TRACE(to_string(backend.method));
        IntegratorOptions options;
        options.method = backend.method;
        options.dt = backend.step_control == StepControl::Fixed ? 0.01 : 0.0;
        EXPECT_NO_THROW(options.validate());
        options.linear_solver = LinearSolver::Dense;
        if (backend.implicit)
            EXPECT_NO_THROW(options.validate());
        else
            EXPECT_THROW(options.validate(), Error);
        options.linear_solver = LinearSolver::Automatic;
        options.implicit_is_linear = true;
        if (backend.linear_implicit_part)
            EXPECT_NO_THROW(options.validate());
        else
            EXPECT_THROW(options.validate(), Error);
        options.implicit_is_linear = false;
        options.dt = backend.step_control == StepControl::Adaptive ? 0.01 : 0.0;
        if (backend.step_control == StepControl::AdaptiveOrFixed)
            EXPECT_NO_THROW(options.validate());
        else
            EXPECT_THROW(options.validate(), Error);
    }
}

}  // namespace
}  // namespace mesotherm
