// The plain option structs, with the case file's names and defaults. Each is built with
// keyword arguments and validated as a whole (ValueError naming the parameter); assigning an
// attribute later checks the type and finiteness only, the whole is validated again when a
// Model or Simulation is built (mesotherm.Error).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "names.hpp"
#include "mesotherm/integrator.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/run.hpp"

namespace mesotherm::python {
namespace {

// A float property that rejects NaN and infinity.
#define MESOTHERM_NUMBER(cls, Type, field, doc)                                                          \
    cls.def_property(                                                                                    \
        #field, [](const Type& o) { return o.field; },                                                   \
        [](Type& o, double v) { o.field = finite_number(v, std::string(#Type ".") + #field); }, doc)
// A property of a plain value (bool, int, string).
#define MESOTHERM_VALUE(cls, Type, field, doc) cls.def_readwrite(#field, &Type::field, doc)
// An enum property shown and set as its case-file string.
#define MESOTHERM_NAMED(cls, Type, field, parse, doc)                                                     \
    cls.def_property(                                                                                    \
        #field, [](const Type& o) { return to_string(o.field); },                                        \
        [](Type& o, const std::string& name) { o.field = value_error_on_failure([&] { return parse(name); }); }, \
        doc)

/// Registers `Type(**keywords)`: defaults, then each keyword through its property, then
/// @p validate on the whole (ValueError).
template <class Type, class Class, class Validate>
void def_keyword_init(Class& cls, const std::string& name, Validate validate) {
    cls.def(py::init([name, validate](py::kwargs keywords) {
                auto value = std::make_unique<Type>();
                apply_keywords(py::cast(value.get(), py::return_value_policy::reference), keywords, name);
                value_error_on_failure([&] { validate(*value); });
                return value;
            }),
            ("Keyword arguments set the attributes of the same names (see the class help); unknown names are a "
             "TypeError, values out of range a ValueError."));
    cls.def("validate", [validate](const Type& o) { validate(o); },
            "Raises mesotherm.Error naming the first parameter out of range.");
    cls.def("__repr__", [name](const py::object& self) { return repr_from_properties(self, "mesotherm." + name); });
    cls.def("__copy__", [](const Type& o) { return o; });
    cls.def("__deepcopy__", [](const Type& o, py::handle) { return o; }, py::arg("memo"));
}

void bind_potential(py::module_& m) {
    py::class_<PotentialParams> c(m, "Potential",
                                  "The conservative energy E(x, T): the [potential] section of a case file "
                                  "(docs/case-files.md). Lengths in units of r0, energies in units of V0.");
    def_keyword_init<PotentialParams>(c, "Potential", [](const PotentialParams& p) { p.validate(); });
    MESOTHERM_NUMBER(c, PotentialParams, V0, "Well depth of the pair potential (> 0; default 1).");
    MESOTHERM_NUMBER(c, PotentialParams, r0, "Pair equilibrium distance at T = 0 (> 0; default 1).");
    MESOTHERM_NAMED(c, PotentialParams, pair, parse_pair_form, "Pair form: 'lj' (default) or 'ostermeyer'.");
    MESOTHERM_NUMBER(c, PotentialParams, pair_cutoff, "Pair range in units of r0 (> 1.25; default 1.4).");
    MESOTHERM_NUMBER(c, PotentialParams, kernel_radius, "Density kernel support in units of r0 (> 1; default 2).");
    MESOTHERM_NAMED(c, PotentialParams, exponents, parse_exponents,
                    "Many-body exponents: 'calibrated' (default) or 'paper'.");
    MESOTHERM_NAMED(c, PotentialParams, mixing, parse_mixing_mode,
                    "Pair weight alpha(T): 'constant' (default), 'linear' or 'first-order'.");
    MESOTHERM_NUMBER(c, PotentialParams, alpha, "Pair weight for mixing='constant' (in [0, 1]; default 1).");
    MESOTHERM_NUMBER(c, PotentialParams, Tc, "Critical temperature (> 0; default 1).");
    MESOTHERM_NUMBER(c, PotentialParams, Tm, "Melting temperature of first-order mixing (>= 0; default 0.5).");
    MESOTHERM_NUMBER(c, PotentialParams, width, "Smoothing width of the first-order step (> 0; default 0.05).");
}

void bind_dissipation(py::module_& m) {
    py::class_<DissipationParams> c(m, "Dissipation",
                                    "Viscous dissipation and its heat: the [dissipation] section of a case file.");
    def_keyword_init<DissipationParams>(c, "Dissipation", [](const DissipationParams& p) { p.validate(); });
    MESOTHERM_NUMBER(c, DissipationParams, eta, "Shear time (>= 0; default 1).");
    MESOTHERM_NUMBER(c, DissipationParams, zeta, "Bulk time (>= 0; default 1).");
    MESOTHERM_NUMBER(c, DissipationParams, radius, "Support of the velocity-gradient weight, units of r0 (> 1; default 2).");
    MESOTHERM_NAMED(c, DissipationParams, weight, parse_dissipation_weight,
                    "Dissipation weight: 'potential' (default) or 'unit'.");
    MESOTHERM_NUMBER(c, DissipationParams, isotropy_floor, "Below this isotropy a particle does not dissipate (default 1e-3).");
    MESOTHERM_NUMBER(c, DissipationParams, isotropy_full, "Above this isotropy a particle fully dissipates (default 1e-2).");
}

void bind_heat(py::module_& m) {
    py::class_<HeatParams> c(m, "Heat", "Heat capacity, conduction, heating and closure: the [heat] section.");
    def_keyword_init<HeatParams>(c, "Heat", [](const HeatParams& p) { p.validate(); });
    MESOTHERM_NUMBER(c, HeatParams, capacity, "Heat capacity c of every particle (> 0; default 1).");
    MESOTHERM_NUMBER(c, HeatParams, conductivity, "Conductance of a bond of length r0 (>= 0; default 0: no conduction).");
    MESOTHERM_NUMBER(c, HeatParams, radius, "Support of the conduction kernel, units of r0 (> 1; default 1.5).");
    MESOTHERM_NAMED(c, HeatParams, heating, parse_heating_mode, "Who receives the heat: 'local' (default) or 'paper'.");
    MESOTHERM_NAMED(c, HeatParams, closure, parse_heat_closure, "Temperature closure: 'paper' (default) or 'consistent'.");
}

py::object optional_point(bool given, const Vec3& v) { return given ? py::object(point_tuple(v, 3)) : py::none(); }

Vec3 condition_vector(const py::object& value, const std::string& what) {
    const auto array = as_float_array(value, what);
    if (array.ndim() != 1 || array.shape(0) < 2 || array.shape(0) > 3)
        throw py::value_error(what + ": expected 2 or 3 numbers (one per axis)");
    return to_point(value, static_cast<int>(array.shape(0)), what);
}

void bind_group_condition(py::module_& m) {
    py::class_<GroupCondition> c(m, "GroupCondition",
                                 "What a named group is held at or pushed with: a case file's [[group]] keys "
                                 "velocity, temperature and force (the region is System.add_group's).");
    c.def(py::init([](const std::string& group, const py::object& velocity, const py::object& temperature, const py::object& force) {
              if (group.empty()) throw py::value_error("GroupCondition: group must name a System group");
              GroupCondition g;
              g.group = group;
              if (!velocity.is_none()) {
                  g.hold_velocity = true;
                  g.velocity = condition_vector(velocity, "GroupCondition.velocity");
              }
              if (!temperature.is_none()) {
                  const double t = finite_number(cast_argument<double>(temperature, "GroupCondition.temperature", "a number"), "GroupCondition.temperature");
                  if (t < 0) throw py::value_error("GroupCondition.temperature: must be >= 0, got " + std::to_string(t));
                  g.hold_temperature = true;
                  g.temperature = t;
              }
              if (!force.is_none()) g.force = condition_vector(force, "GroupCondition.force");
              return g;
          }),
          py::arg("group"), py::arg("velocity") = py::none(), py::arg("temperature") = py::none(),
          py::arg("force") = py::none(),
          "GroupCondition(group, velocity=None, temperature=None, force=None): a velocity (D numbers) holds "
          "the group at it (a moving wall, or zeros to clamp it); a temperature makes it a heat reservoir; a "
          "force acts on each of its free particles.");
    c.def_readonly("group", &GroupCondition::group, "Name of the System group.");
    c.def_property_readonly("velocity", [](const GroupCondition& g) { return optional_point(g.hold_velocity, g.velocity); },
                            "The held velocity (3 numbers, unused trailing ones 0), or None.");
    c.def_property_readonly("temperature", [](const GroupCondition& g) {
        return g.hold_temperature ? py::object(py::float_(g.temperature)) : py::none();
    }, "The reservoir temperature, or None.");
    c.def_property_readonly("force", [](const GroupCondition& g) { return point_tuple(g.force, 3); },
                            "External force per particle (3 numbers).");
    c.def("__repr__", [](const py::object& self) { return repr_from_properties(self, "mesotherm.GroupCondition"); });
}

void bind_model_options(py::module_& m) {
    py::class_<ModelOptions> c(m, "ModelOptions", R"(The physics of a run besides the System itself.

ModelOptions(potential=Potential(...), dissipation=Dissipation(...), heat=Heat(...),
conditions=[GroupCondition(...), ...], skin=0.3, implicit_kinematics=True, block_solver='auto'). Passing
`dissipation` switches dissipation on (as a [dissipation] section does in a case file) unless
dissipation_enabled=False is given too. The nested options are live references:
``options.heat.conductivity = 2.0`` changes these options.)");
    c.def(py::init([](py::kwargs keywords) {
              auto value = std::make_unique<ModelOptions>();
              const bool enable = keywords.contains("dissipation") && !keywords.contains("dissipation_enabled");
              apply_keywords(py::cast(value.get(), py::return_value_policy::reference), keywords, "ModelOptions");
              if (enable) value->dissipation_enabled = true;
              value_error_on_failure([&] { value->validate(); });
              return value;
          }),
          "Keyword arguments set the attributes of the same names; unknown names are a TypeError, values out "
          "of range a ValueError.");
    c.def("validate", &ModelOptions::validate, "Raises mesotherm.Error naming the first parameter out of range.");
    c.def("__repr__", [](const py::object& self) { return repr_from_properties(self, "mesotherm.ModelOptions"); });
    c.def("__copy__", [](const ModelOptions& o) { return o; });
    c.def("__deepcopy__", [](const ModelOptions& o, py::handle) { return o; }, py::arg("memo"));
    c.def_readwrite("potential", &ModelOptions::potential, "The conservative energy (a mesotherm.Potential).");
    c.def_readwrite("dissipation_enabled", &ModelOptions::dissipation_enabled,
                    "False (default): no dissipative force and no heating.");
    c.def_readwrite("dissipation", &ModelOptions::dissipation,
                    "The dissipation function (a mesotherm.Dissipation), used when dissipation_enabled.");
    c.def_readwrite("heat", &ModelOptions::heat, "Heat capacity and conduction (a mesotherm.Heat).");
    c.def_property(
        "conditions", [](const ModelOptions& o) { return py::tuple(py::cast(o.conditions)); },
        [](ModelOptions& o, const std::vector<GroupCondition>& conditions) { o.conditions = conditions; },
        "Group conditions (a tuple of mesotherm.GroupCondition; assign a list to change them).");
    MESOTHERM_NUMBER(c, ModelOptions, skin, "Verlet skin of the neighbour list, units of r0 (default 0.3).");
    MESOTHERM_VALUE(c, ModelOptions, implicit_kinematics,
                    "IMEX split: x' = v in the implicit part (default True); see docs/theory.md.");
    MESOTHERM_NAMED(c, ModelOptions, block_solver, parse_block_solver,
                    "How the GMRES block preconditioner solves its blocks: 'lu', 'amg' (hypre BoomerAMG) or "
                    "'auto' (default: LU up to 500 particles).");
    MESOTHERM_VALUE(c, ModelOptions, amg_cycles, "BoomerAMG V-cycles per block solve (default 2).");
    MESOTHERM_NAMED(c, ModelOptions, velocity_block, parse_velocity_block,
                    "The preconditioner's velocity block: 'scalar' (default: the compact operator as one scalar "
                    "matrix shared by the components), 'compact' (the viscous operator of each particle's nearest "
                    "stencil members) or 'exact' (the two-hop block).");
    MESOTHERM_NUMBER(c, ModelOptions, compact_block_radius,
                     "'scalar' and 'compact' blocks: stencil members closer than this enter, units of r0 (default 1.5).");
}

py::dict atol_dict(const IntegratorOptions& o) {
    py::dict d;
    d["position"] = o.atol_position;
    d["velocity"] = o.atol_velocity;
    d["temperature"] = o.atol_temperature;
    return d;
}

void set_atol(IntegratorOptions& o, const py::object& value) {
    if (py::isinstance<py::dict>(value)) {
        for (auto item : py::reinterpret_borrow<py::dict>(value)) {
            const std::string key = py::str(item.first);
            const double v = finite_number(cast_argument<double>(item.second, "IntegratorOptions.atol." + key, "a number"), "IntegratorOptions.atol." + key);
            if (key == "position") o.atol_position = v;
            else if (key == "velocity") o.atol_velocity = v;
            else if (key == "temperature") o.atol_temperature = v;
            else throw py::value_error("IntegratorOptions.atol: unknown key '" + key +
                                       "' (expected position, velocity, temperature)");
        }
        return;
    }
    const double v = finite_number(cast_argument<double>(value, "IntegratorOptions.atol", "a number or a dict"), "IntegratorOptions.atol");
    o.atol_position = o.atol_velocity = o.atol_temperature = v;
}

void bind_integrator_options(py::module_& m) {
    py::class_<IntegratorOptions> c(m, "IntegratorOptions",
                                    "Time integration: the [integrator] section of a case file "
                                    "(include/mesotherm/integrator.hpp, docs/case-files.md).");
    def_keyword_init<IntegratorOptions>(c, "IntegratorOptions", [](const IntegratorOptions& o) { o.validate(); });
    MESOTHERM_NAMED(c, IntegratorOptions, method, parse_method,
                    "'cvode-bdf' (default), 'cvode-adams', 'arkode-erk', 'arkode-dirk', 'arkode-imex' or 'verlet'.");
    MESOTHERM_NAMED(c, IntegratorOptions, linear_solver, parse_linear_solver,
                    "'auto' (default), 'dense', 'klu' or 'gmres'.");
    MESOTHERM_NUMBER(c, IntegratorOptions, rtol, "Relative tolerance (in (0, 1); default 1e-6).");
    c.def_property("atol", &atol_dict, &set_atol,
                   "Absolute tolerances as {'position', 'velocity', 'temperature'}; assign a number to set all three "
                   "or a dict to set some.");
    MESOTHERM_NUMBER(c, IntegratorOptions, atol_position, "Absolute tolerance on positions (default 1e-8).");
    MESOTHERM_NUMBER(c, IntegratorOptions, atol_velocity, "Absolute tolerance on velocities (default 1e-8).");
    MESOTHERM_NUMBER(c, IntegratorOptions, atol_temperature, "Absolute tolerance on temperatures (default 1e-8).");
    MESOTHERM_NUMBER(c, IntegratorOptions, initial_step, "First step; 0 (default) lets the solver estimate it.");
    MESOTHERM_NUMBER(c, IntegratorOptions, max_step, "Largest step; 0 (default) means unlimited.");
    MESOTHERM_VALUE(c, IntegratorOptions, max_steps, "Most internal steps per advance (default 100000).");
    MESOTHERM_NUMBER(c, IntegratorOptions, dt, "Fixed step: required for verlet, fixed-step arkode-*, 0 for cvode-*.");
    MESOTHERM_NAMED(c, IntegratorOptions, verlet_scheme, parse_verlet_scheme,
                    "Verlet on dissipative dynamics: 'predictor-corrector' (default; two evaluations per step) or "
                    "'groot-warren' (one, the modified velocity Verlet of explicit DPD codes).");
    MESOTHERM_NUMBER(c, IntegratorOptions, verlet_lambda,
                     "groot-warren: predictor weight lambda in [0, 1] (default 0.5; 1 is second order).");
    MESOTHERM_VALUE(c, IntegratorOptions, implicit_is_linear, "ARKODE: the implicit part is linear (default False).");
    MESOTHERM_VALUE(c, IntegratorOptions, use_preconditioner, "GMRES: use the block preconditioner (default True).");
    MESOTHERM_NAMED(c, IntegratorOptions, preconditioner_side, parse_preconditioner_side,
                    "GMRES: 'right' (default: the Newton test sees the true residual) or 'left'.");
    MESOTHERM_VALUE(c, IntegratorOptions, krylov_dimension, "GMRES: Krylov dimension (default 20; 0: SUNDIALS' 5).");
    MESOTHERM_NUMBER(c, IntegratorOptions, linear_tolerance,
                     "GMRES: stop below this fraction of the Newton tolerance (in (0, 1); default 0.05).");
    MESOTHERM_VALUE(c, IntegratorOptions, stop_at_output,
                    "True (default): advance_to(t) stops exactly at t; False: interpolates.");
}

void bind_run_options(py::module_& m) {
    py::class_<RunOptions> c(m, "RunOptions", "The [run] section of a case file: how long, how often to write, where.");
    def_keyword_init<RunOptions>(c, "RunOptions", [](const RunOptions& o) { o.validate(); });
    MESOTHERM_NUMBER(c, RunOptions, t_end, "Final time (default 1).");
    MESOTHERM_NUMBER(c, RunOptions, output_interval, "Time between frames (> 0; default 0.1).");
    MESOTHERM_VALUE(c, RunOptions, output, "H5MD output file.");
    MESOTHERM_NUMBER(c, RunOptions, checkpoint_interval, "Time between checkpoints; 0: only at the end or on a stop.");
    MESOTHERM_VALUE(c, RunOptions, checkpoint, "Checkpoint file; '' means <output stem>.checkpoint.h5.");
    c.def_readwrite("forces", &RunOptions::write_forces, "Also store the force on every particle in each frame.");
    MESOTHERM_VALUE(c, RunOptions, fields,
                    "Per-particle fields stored in each frame: any of 'phase', 'potential_energy', 'density', "
                    "'heating_power', 'strain_rate' (docs/output.md).");
    MESOTHERM_VALUE(c, RunOptions, progress_reports_per_frame, "Progress reports between two frames (default 4).");
}

}  // namespace

void bind_options(py::module_& m) {
    bind_potential(m);
    bind_dissipation(m);
    bind_heat(m);
    bind_group_condition(m);
    bind_model_options(m);
    bind_integrator_options(m);
    bind_run_options(m);
}

}  // namespace mesotherm::python
