// The plain option structs, with the case file's names and defaults. Each is built with
// keyword arguments and validated as a whole (ValueError naming the parameter); assigning an
// attribute later checks the type and finiteness only, the whole is validated again when a
// Model or Simulation is built (mesotherm.Error). The properties that mirror case-file keys
// take their docstrings (meaning, range, default) from the case schema, where each key is
// declared once; their defaults are the structs' own, from which the schema's are generated.
#include <pybind11/stl.h>

#include <map>
#include <stdexcept>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "names.hpp"

#include "mesotherm/integrator.hpp"
#include "mesotherm/io/case_schema.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/observables.hpp"
#include "mesotherm/run_options.hpp"

namespace mesotherm::python {
namespace {

// The case schema's declaration of `section.key` (mesotherm::case_options(): the one
// declaration of every option, read by the case-file reader and printed in docs/case-files.md).
const CaseOptionInfo& declared(const std::string& dotted) {
    static const std::vector<CaseOptionInfo> schema = case_options();
    for (const CaseOptionInfo& option : schema)
        if (option.section + "." + option.key == dotted) return option;
    throw std::logic_error("mesotherm Python bindings: the case schema declares no option " + dotted);
}

/// What a property's docstring says beyond the schema's words.
struct Note {
    Note(std::string text_ = "", std::string python_default_ = "")
        : text(std::move(text_)), python_default(std::move(python_default_)) {}
    std::string text;            ///< a sentence about the Python side, appended
    std::string python_default;  ///< the Python default where it differs from a case file's
};

// "<schema doc>. Range: <range>. Default: <default>. Case file: `section.key`." plus the note.
std::string declared_doc(const std::string& dotted, const Note& note = {}) {
    const CaseOptionInfo& option = declared(dotted);
    std::string text = option.doc + ".";
    if (!option.range_text.empty()) text += " Range: " + option.range_text + ".";
    text += note.python_default.empty()
                ? " Default: " + option.default_text + "."
                : " Default: " + note.python_default + " (in a case file: " + option.default_text + ").";
    text += " Case file: `" + dotted + "`.";
    if (!note.text.empty()) text += " " + note.text;
    return text;
}

/// Binds the properties of an options struct that mirror case-file keys: the docstring of
/// each (its meaning, range and default) is the case schema's declaration of the key, which
/// is `section.name` unless another key is given.
template <class Type>
class DeclaredProperties {
public:
    DeclaredProperties(py::class_<Type>& cls, std::string type_name, std::string section)
        : cls_(cls), type_name_(std::move(type_name)), section_(std::move(section)) {}

    /// A float property that rejects NaN and infinity.
    template <class Field>
    DeclaredProperties& number(const char* name, Field Type::*field, const std::string& key = "", const Note& note = {}) {
        const std::string what = type_name_ + "." + name;
        cls_.def_property(
            name, [field](const Type& o) { return o.*field; },
            [field, what](Type& o, double v) { o.*field = finite_number(v, what); }, doc(name, key, note).c_str());
        return *this;
    }
    /// A property of a plain value (bool, int, string, list of strings).
    template <class Field>
    DeclaredProperties& value(const char* name, Field Type::*field, const std::string& key = "", const Note& note = {}) {
        cls_.def_readwrite(name, field, doc(name, key, note).c_str());
        return *this;
    }
    /// An enum property shown and set as its case-file string.
    template <class Field, class Parse>
    DeclaredProperties& named(const char* name, Field Type::*field, Parse parse, const std::string& key = "",
                              const Note& note = {}) {
        cls_.def_property(
            name, [field](const Type& o) { return to_string(o.*field); },
            [field, parse](Type& o, const std::string& text) {
                o.*field = value_error_on_failure([&] { return parse(text); });
            },
            doc(name, key, note).c_str());
        return *this;
    }

private:
    std::string doc(const char* name, const std::string& key, const Note& note) const {
        return declared_doc(key.empty() ? section_ + "." + name : key, note);
    }

    py::class_<Type>& cls_;
    std::string type_name_;
    std::string section_;
};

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
    DeclaredProperties<PotentialParams>(c, "Potential", "potential")
        .number("V0", &PotentialParams::V0)
        .number("r0", &PotentialParams::r0)
        .named("pair", &PotentialParams::pair, parse_pair_form)
        .number("pair_cutoff", &PotentialParams::pair_cutoff)
        .number("kernel_radius", &PotentialParams::kernel_radius)
        .named("exponents", &PotentialParams::exponents, parse_exponents)
        .named("mixing", &PotentialParams::mixing, parse_mixing_mode)
        .number("alpha", &PotentialParams::alpha)
        .number("Tc", &PotentialParams::Tc)
        .number("Tm", &PotentialParams::Tm)
        .number("width", &PotentialParams::width);
}

void bind_dissipation(py::module_& m) {
    py::class_<DissipationParams> c(m, "Dissipation",
                                    "Viscous dissipation and its heat: the [dissipation] section of a case file.");
    def_keyword_init<DissipationParams>(c, "Dissipation", [](const DissipationParams& p) { p.validate(); });
    DeclaredProperties<DissipationParams>(c, "Dissipation", "dissipation")
        .number("eta", &DissipationParams::eta)
        .number("zeta", &DissipationParams::zeta)
        .number("radius", &DissipationParams::radius)
        .named("weight", &DissipationParams::weight, parse_dissipation_weight)
        .number("isotropy_floor", &DissipationParams::isotropy_floor)
        .number("isotropy_full", &DissipationParams::isotropy_full);
}

void bind_heat(py::module_& m) {
    py::class_<HeatParams> c(m, "Heat", "Heat capacity, conduction, heating and closure: the [heat] section.");
    def_keyword_init<HeatParams>(c, "Heat", [](const HeatParams& p) { p.validate(); });
    DeclaredProperties<HeatParams>(c, "Heat", "heat")
        .number("capacity", &HeatParams::capacity)
        .number("conductivity", &HeatParams::conductivity)
        .number("radius", &HeatParams::radius)
        .named("heating", &HeatParams::heating, parse_heating_mode)
        .named("closure", &HeatParams::closure, parse_heat_closure);
}

void bind_material(py::module_& m) {
    py::class_<Material> c(m, "Material",
                           "What a group's particles are made of: a [[material]] table of a case file "
                           "(docs/materials.md). Unset properties are the Material() defaults, not the case's.");
    def_keyword_init<Material>(c, "Material", [](const Material& x) { x.validate(); });
    DeclaredProperties<Material>(c, "Material", "material")
        .value("name", &Material::name)
        .number("Tm", &Material::Tm)
        .number("width", &Material::width)
        .number("eta", &Material::eta)
        .number("zeta", &Material::zeta)
        .number("capacity", &Material::capacity)
        .number("conductivity", &Material::conductivity);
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
    DeclaredProperties<ModelOptions>(c, "ModelOptions", "integrator")
        .value("dissipation_enabled", &ModelOptions::dissipation_enabled, "dissipation.enabled",
               {"False: no dissipative force and no heating; passing dissipation= to ModelOptions() sets it.",
                "False"});
    c.def_readwrite("dissipation", &ModelOptions::dissipation,
                    "The dissipation function (a mesotherm.Dissipation), used when dissipation_enabled.");
    c.def_readwrite("heat", &ModelOptions::heat, "Heat capacity and conduction (a mesotherm.Heat).");
    c.def_property(
        "conditions", [](const ModelOptions& o) { return py::tuple(py::cast(o.conditions)); },
        [](ModelOptions& o, const std::vector<GroupCondition>& conditions) { o.conditions = conditions; },
        "Group conditions (a tuple of mesotherm.GroupCondition; assign a list to change them).");
    c.def_property(
        "materials",
        [](const ModelOptions& o) {
            py::dict by_group;
            for (const MaterialAssignment& a : o.materials) by_group[py::str(a.group)] = a.material;
            return by_group;
        },
        [](ModelOptions& o, const std::map<std::string, Material>& by_group) {
            o.materials.clear();
            for (const auto& [group, material] : by_group) o.materials.push_back({group, material});
        },
        "Materials of System groups: a dict {group name: mesotherm.Material} (a copy; assign a dict to change "
        "them). A particle in no material group has the default material: potential.Tm and width, "
        "dissipation.eta and zeta, heat.capacity and conductivity.");
    DeclaredProperties<ModelOptions>(c, "ModelOptions", "integrator")
        .number("skin", &ModelOptions::skin)
        .value("implicit_kinematics", &ModelOptions::implicit_kinematics)
        .named("block_solver", &ModelOptions::block_solver, parse_block_solver, "integrator.preconditioner")
        .value("amg_cycles", &ModelOptions::amg_cycles)
        .named("velocity_block", &ModelOptions::velocity_block, parse_velocity_block)
        .number("compact_block_radius", &ModelOptions::compact_block_radius)
        .number("rebalance_ghost_growth", &ModelOptions::rebalance_ghost_growth);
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
    DeclaredProperties<IntegratorOptions> declared(c, "IntegratorOptions", "integrator");
    declared.named("method", &IntegratorOptions::method, parse_method)
        .named("linear_solver", &IntegratorOptions::linear_solver, parse_linear_solver)
        .number("rtol", &IntegratorOptions::rtol);
    c.def_property("atol", &atol_dict, &set_atol,
                   declared_doc("integrator.atol", {"Shown as {'position', 'velocity', 'temperature'}; assign a "
                                                    "number to set all three or a dict to set some."})
                       .c_str());
    declared.number("atol_position", &IntegratorOptions::atol_position, "integrator.atol", {"This is its position entry."})
        .number("atol_velocity", &IntegratorOptions::atol_velocity, "integrator.atol", {"This is its velocity entry."})
        .number("atol_temperature", &IntegratorOptions::atol_temperature, "integrator.atol",
                {"This is its temperature entry."})
        .number("initial_step", &IntegratorOptions::initial_step)
        .number("max_step", &IntegratorOptions::max_step)
        .value("max_steps", &IntegratorOptions::max_steps)
        .number("dt", &IntegratorOptions::dt)
        .named("verlet_scheme", &IntegratorOptions::verlet_scheme, parse_verlet_scheme)
        .number("verlet_lambda", &IntegratorOptions::verlet_lambda)
        .value("implicit_is_linear", &IntegratorOptions::implicit_is_linear)
        .value("use_preconditioner", &IntegratorOptions::use_preconditioner)
        .named("preconditioner_side", &IntegratorOptions::preconditioner_side, parse_preconditioner_side)
        .value("krylov_dimension", &IntegratorOptions::krylov_dimension)
        .number("linear_tolerance", &IntegratorOptions::linear_tolerance)
        .value("stop_at_output", &IntegratorOptions::stop_at_output);
}

/// A Vec3 as a list of 3 floats (unbounded region sides are +-1e300).
std::vector<double> corner_list(const Vec3& corner) { return {corner[0], corner[1], corner[2]}; }

Vec3 corner_from(const std::vector<double>& values, double fallback, const char* what) {
    if (values.size() > 3) throw py::value_error(std::string("ObservableSpec.") + what + ": at most 3 numbers");
    Vec3 corner = Vec3::Constant(fallback);
    for (std::size_t axis = 0; axis < values.size(); ++axis) corner[axis] = values[axis];
    return corner;
}

void bind_observable_spec(py::module_& m) {
    py::class_<ObservableSpec> c(m, "ObservableSpec",
                                 "One entry of run.observables: a plane (kind 'mass_flux') or a box region (kind "
                                 "'molten_fraction') measured with every frame as /observables/<name>.");
    c.def(py::init<>());
    c.def_readwrite("name", &ObservableSpec::name, "H5MD name: /observables/<name>.");
    c.def_property(
        "kind", [](const ObservableSpec& o) { return std::string(name_of(observable_kind_names, o.kind)); },
        [](ObservableSpec& o, const std::string& text) {
            o.kind = value_error_on_failure([&] { return parse_enum(observable_kind_names, text, "observable kind"); });
        },
        "'mass_flux' or 'molten_fraction'.");
    c.def_readwrite("axis", &ObservableSpec::axis, "mass_flux: the plane's normal axis (0, 1, 2).");
    c.def_readwrite("at", &ObservableSpec::at, "mass_flux: the plane's coordinate on that axis.");
    c.def_property(
        "lo", [](const ObservableSpec& o) { return corner_list(o.region.lo); },
        [](ObservableSpec& o, const std::vector<double>& v) { o.region.lo = corner_from(v, -1e300, "lo"); },
        "molten_fraction: the region's lower corner (missing entries unbounded).");
    c.def_property(
        "hi", [](const ObservableSpec& o) { return corner_list(o.region.hi); },
        [](ObservableSpec& o, const std::vector<double>& v) { o.region.hi = corner_from(v, 1e300, "hi"); },
        "molten_fraction: the region's upper corner (missing entries unbounded).");
    c.def("__repr__", [](const ObservableSpec& o) {
        return "ObservableSpec(name='" + o.name + "', kind='" + name_of(observable_kind_names, o.kind) + "')";
    });
}

void bind_run_options(py::module_& m) {
    py::class_<RunOptions> c(m, "RunOptions", "The [run] section of a case file: how long, how often to write, where.");
    def_keyword_init<RunOptions>(c, "RunOptions", [](const RunOptions& o) { o.validate(); });
    DeclaredProperties<RunOptions>(c, "RunOptions", "run")
        .number("t_end", &RunOptions::t_end)
        .number("output_interval", &RunOptions::output_interval)
        .value("output", &RunOptions::output, "", {"", "'mesotherm.h5'"})
        .number("checkpoint_interval", &RunOptions::checkpoint_interval)
        .value("checkpoint", &RunOptions::checkpoint, "", {"", "'' (meaning `<output stem>.checkpoint.h5`)"})
        .value("forces", &RunOptions::write_forces)
        .value("fields", &RunOptions::fields)
        .value("observables", &RunOptions::observables)
        .value("author", &RunOptions::author, "", {"", "'' (meaning the login name)"})
        .value("progress_reports_per_frame", &RunOptions::progress_reports_per_frame);
}

}  // namespace

void bind_options(py::module_& m) {
    bind_potential(m);
    bind_dissipation(m);
    bind_heat(m);
    bind_material(m);
    bind_group_condition(m);
    bind_model_options(m);
    bind_integrator_options(m);
    bind_observable_spec(m);
    bind_run_options(m);
}

}  // namespace mesotherm::python
