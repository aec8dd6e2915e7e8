#include <filesystem>

#include "io/case_sections.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace mesotherm {

void read_integrator_section(SectionReader& section, Case& result) {
    const IntegratorOptions defaults;
    IntegratorOptions& options = result.integrator;
    options.method = section.choice("method", to_string(defaults.method), parse_method);
    options.linear_solver = section.choice("linear_solver", to_string(defaults.linear_solver), parse_linear_solver);
    options.rtol = section.real("rtol", defaults.rtol, {0.0, 1.0, true, true});
    // atol: one number for every block, or {position, velocity, temperature}.
    const TomlValue* atol = section.raw("atol");
    if (atol != nullptr && !atol->is_table()) {
        const double all = section.real("atol", 0.0, Range::positive());
        options.atol_position = options.atol_velocity = options.atol_temperature = all;
    } else {
        SectionReader table = section.table("atol");
        options.atol_position = table.real("position", defaults.atol_position, Range::positive());
        options.atol_velocity = table.real("velocity", defaults.atol_velocity, Range::positive());
        options.atol_temperature = table.real("temperature", defaults.atol_temperature, Range::positive());
        table.finish();
    }
    options.dt = section.real("dt", defaults.dt, Range::non_negative());
    options.max_steps = section.integer("max_steps", static_cast<int>(defaults.max_steps), Range::at_least(1));
    options.initial_step = section.real("initial_step", defaults.initial_step, Range::non_negative());
    options.max_step = section.real("max_step", defaults.max_step, Range::non_negative());
    section.finish();
    try {
        options.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

void read_run_section(SectionReader& section, Case& result) {
    namespace fs = std::filesystem;
    const RunOptions defaults;
    RunOptions& options = result.run;
    options.t_end = section.real("t_end", defaults.t_end, Range::positive());
    options.output_interval = section.real("output_interval", defaults.output_interval, Range::positive());
    const std::string stem = fs::path(result.name).stem().string();
    options.output = section.text("output", (fs::path("results") / (stem + ".h5")).string());
    options.checkpoint_interval =
        section.real("checkpoint_interval", defaults.checkpoint_interval, Range::non_negative());
    options.checkpoint = section.text("checkpoint", "");
    options.write_forces = section.boolean("forces", defaults.write_forces);
    options.fields = section.texts("fields", defaults.fields);
    options.author = section.text("author", default_author());
    section.finish();
    if (options.output.empty()) section.fail("output", "must name a file");
    if (fs::path(options.output).extension() != ".h5")
        section.fail("output", "must end in .h5, got '" + options.output + "'");
    if (!options.checkpoint.empty() && fs::path(options.checkpoint).extension() != ".h5")
        section.fail("checkpoint", "must end in .h5, got '" + options.checkpoint + "'");
    try {
        options.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

}  // namespace mesotherm
