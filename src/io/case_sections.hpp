#pragma once
/// @file case_sections.hpp
/// @brief Private to the case-file reader: one reader function per case-file section.
///
/// Each reads its declared keys (read_declared_options) into the Case, then checks relations;
/// case_file.cpp calls them in order, so a later section may use an earlier one's values.

#include <vector>

#include "io/case_schema.hpp"
#include "io/case_section_reader.hpp"
#include "mesotherm/io/case_file.hpp"

namespace mesotherm {

/// The declared options of each section (io/case_schema.hpp), in reading order.
std::vector<OptionSpec> potential_options();
std::vector<OptionSpec> system_options();       ///< see potential_options()
std::vector<OptionSpec> dissipation_options();  ///< see potential_options()
std::vector<OptionSpec> heat_options();         ///< see potential_options()
std::vector<OptionSpec> material_options();     ///< see potential_options()
std::vector<OptionSpec> body_options();         ///< see potential_options()
std::vector<OptionSpec> group_options();        ///< see potential_options()
std::vector<OptionSpec> wall_options();         ///< see potential_options()
std::vector<OptionSpec> integrator_options();   ///< see potential_options()
std::vector<OptionSpec> run_options();          ///< see potential_options()

/// `run.observables`: the planes and regions measured with every frame (case_observables.cpp).
OptionSpec observables_option();
/// A `region = {lo = [...], hi = [...]}` table at key "region" of @p section (D = @p dim):
/// missing keys or trailing entries unbounded, -inf / inf allowed, lo <= hi.
Region read_region(SectionReader& section, int dim);
/// A D-vector given as an array of exactly D numbers (velocity, force, a wall's point or normal).
Vec3 read_vector(SectionReader& section, const std::string& key, int dim);
/// A D-vector as a TOML array; unbounded region sides as -inf / inf.
TomlValue vector_value(const Vec3& vector, int dim);

/// `[potential]` into Case::potential, then PotentialParams::validate().
void read_potential_section(SectionReader& section, Case& result);
/// `[system]` into Case::system; the default spacing is potential.r0, so read it second.
void read_system_section(SectionReader& section, Case& result);
/// `[dissipation]` into Case::model (present: enabled unless `enabled = false`).
void read_dissipation_section(SectionReader& section, Case& result);
/// `[heat]` into Case::model.heat.
void read_heat_section(SectionReader& section, Case& result);
/// Every `[[material]]` into Case::materials (its defaults come from the sections before it).
void read_material_array(const CaseDocument& document, Case& result);
/// Every `[[body]]` into Case::bodies (needs the dimension from `[system]`).
void read_body_array(const CaseDocument& document, Case& result);
/// Every `[[group]]` into Case::groups (needs the dimension from `[system]`).
void read_group_array(const CaseDocument& document, Case& result);
/// Every `[[wall]]` into Case::model.walls (needs the dimension and boundaries from `[system]`).
void read_wall_array(const CaseDocument& document, Case& result);
/// `[integrator]` into Case::integrator, then IntegratorOptions::validate().
void read_integrator_section(SectionReader& section, Case& result);
/// `[run]` into Case::run (output defaults to results/<case stem>.h5), then validate().
void read_run_section(SectionReader& section, Case& result);

/// `key = {temperature = T, seed = s}` or `{speed = u, seed = s}` at key "thermal_velocity"
/// of @p section (absent: not enabled); shared by `[system]` and `[[body]]`.
ThermalVelocitySpec read_thermal_velocity_table(SectionReader& section);
/// The table read_thermal_velocity_table reads, or nothing when @p spec is not enabled.
std::optional<TomlValue> thermal_velocity_toml(const ThermalVelocitySpec& spec);

}  // namespace mesotherm
