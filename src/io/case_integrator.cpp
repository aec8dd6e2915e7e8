#include <filesystem>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace mesotherm {
namespace {

// atol: one number for every block, or {position, velocity, temperature}.
void read_atol(SectionReader& section, Case& c) {
    IntegratorOptions& options = c.integrator;
    const TomlValue* atol = section.raw("atol");
    if (atol != nullptr && !atol->is_table()) {
        const double all = section.real("atol", 0.0, Range::positive());
        options.atol_position = options.atol_velocity = options.atol_temperature = all;
        return;
    }
    SectionReader table = section.table("atol");
    options.atol_position = table.real("position", options.atol_position, Range::positive());
    options.atol_velocity = table.real("velocity", options.atol_velocity, Range::positive());
    options.atol_temperature = table.real("temperature", options.atol_temperature, Range::positive());
    table.finish();
}

std::optional<TomlValue> atol_value(const Case& c, std::size_t) {
    TomlValue::table_type table;
    table["position"] = TomlValue(c.integrator.atol_position);
    table["velocity"] = TomlValue(c.integrator.atol_velocity);
    table["temperature"] = TomlValue(c.integrator.atol_temperature);
    return TomlValue(table);
}

std::optional<TomlValue> output_value(const Case& c, std::size_t) { return TomlValue(c.run.output); }

}  // namespace

std::vector<OptionSpec> integrator_options() {
    const std::string i = "integrator";
    const IntegratorOptions defaults;
    return {
        choice_option(i, "method", MESOTHERM_CASE_FIELD(integrator.method),
                      method_names, parse_method, "integration method", "\"cvode-adams\""),
        choice_option(i, "linear_solver", MESOTHERM_CASE_FIELD(integrator.linear_solver),
                      linear_solver_names, parse_linear_solver,
                      "linear solver of implicit methods (auto: dense up to 100 unknowns, KLU up to 300, GMRES above; docs/performance.md)", "\"klu\""),
        real_option(i, "rtol", MESOTHERM_CASE_FIELD(integrator.rtol), {0.0, 1.0, true, true}, "relative tolerance",
                    "1e-7"),
        custom_option(i, "atol", "number, or table `{position, velocity, temperature}`",
                      doc_number(defaults.atol_position) + " each", "> 0",
                      "absolute tolerances (a number sets all three)", "{position = 1e-9, velocity = 2e-9, temperature = 3e-9}",
                      read_atol, atol_value),
        real_option(i, "dt", MESOTHERM_CASE_FIELD(integrator.dt), Range::non_negative(),
                    "fixed step: required for `verlet`, fixed-step mode for `arkode-*`, must be 0 for `cvode-*`",
                    "0.01")
            .with_context({"integrator.method=\"arkode-erk\""}),
        choice_option(i, "verlet_scheme", MESOTHERM_CASE_FIELD(integrator.verlet_scheme),
                      verlet_scheme_names, parse_verlet_scheme,
                      "`verlet` only, with velocity-dependent forces or heat: `predictor-corrector` evaluates f "
                      "twice per step (second order, damping stable for dt |eig J_vv| < 2); `groot-warren` once, "
                      "the modified velocity Verlet of explicit DPD codes (docs/theory.md, \"Velocity Verlet\"). "
                      "Conservative runs are classic velocity Verlet either way",
                      "\"groot-warren\""),
        real_option(i, "verlet_lambda", MESOTHERM_CASE_FIELD(integrator.verlet_lambda), Range::between(0.0, 1.0),
                    "`groot-warren` only: predictor weight of v~ = v + lambda dt a (and of T~). 1 is second order, "
                    "damping stable for dt |eig J_vv| < 1; any other value is first order, stable below "
                    "min(1/lambda, 1/|lambda - 1/2|): 2 at 0.5 (the DPD codes' velocity Verlet), 4 at 0.25 (the "
                    "largest)",
                    "0.65")
            .with_context({"integrator.method=\"verlet\"", "integrator.dt=0.01",
                           "integrator.verlet_scheme=\"groot-warren\""}),
        integer_option(i, "max_steps", MESOTHERM_CASE_FIELD(integrator.max_steps), Range::at_least(1),
                       "most internal steps between two progress points", "5000"),
        real_option(i, "initial_step", MESOTHERM_CASE_FIELD(integrator.initial_step), Range::non_negative(),
                    "first step", "0.001")
            .with_default("0 (estimated)"),
        real_option(i, "max_step", MESOTHERM_CASE_FIELD(integrator.max_step), Range::non_negative(), "largest step",
                    "0.05")
            .with_default("0 (unlimited)")
            .with_range(">= 0, >= initial_step"),
        boolean_option(i, "stop_at_output", MESOTHERM_CASE_FIELD(integrator.stop_at_output),
                       "true: the solver stops exactly at each output time, so a frame is a genuine step end; "
                       "false: it steps past and the frame is its interpolant (cheaper, SUNDIALS methods)"),
        boolean_option(i, "implicit_is_linear", MESOTHERM_CASE_FIELD(integrator.implicit_is_linear),
                       "`arkode-dirk`, `arkode-imex` only: the implicit part is linear in y, so one Newton iteration "
                       "per stage suffices (the dissipative heating is quadratic in v: set it only when the model "
                       "says so)")
            .with_context({"integrator.method=\"arkode-dirk\""}),
        boolean_option(i, "use_preconditioner", MESOTHERM_CASE_FIELD(integrator.use_preconditioner),
                       "`gmres` only: precondition with the problem's block preconditioner"),
        choice_option(i, "preconditioner_side", MESOTHERM_CASE_FIELD(integrator.preconditioner_side),
                      preconditioner_side_names, parse_preconditioner_side,
                      "`gmres` only: `right` tests the Newton corrections on the true residual (an approximate "
                      "preconditioner costs Krylov iterations, not steps), `left` on the preconditioned one "
                      "(docs/performance.md)",
                      "\"left\""),
        choice_option(i, "preconditioner", MESOTHERM_CASE_FIELD(model.block_solver),
                      block_solver_names, parse_block_solver,
                      "`gmres` only: how the block preconditioner solves its velocity and temperature blocks: "
                      "`lu` exactly (sparse LU), `amg` by three BoomerAMG V-cycles (hypre; cost linear in N), `auto` LU up "
                      "to 500 particles, AMG above (docs/performance.md)",
                      "\"amg\""),
        integer_option(i, "amg_cycles", MESOTHERM_CASE_FIELD(model.amg_cycles), Range::at_least(1),
                       "`gmres` with `amg` blocks: BoomerAMG V-cycles per block solve", "3"),
        choice_option(i, "velocity_block", MESOTHERM_CASE_FIELD(model.velocity_block),
                      velocity_block_names, parse_velocity_block,
                      "`gmres` only: the preconditioner's velocity block: `compact` builds the viscous operator from "
                      "each particle's nearest stencil members (`compact_block_radius`; one neighbour hop), `scalar` "
                      "reduces it to one scalar matrix shared by the velocity components (a D^2-th of the memory), "
                      "`exact` is the exact two-hop block (docs/theory.md)",
                      "\"exact\""),
        real_option(i, "compact_block_radius", MESOTHERM_CASE_FIELD(model.compact_block_radius), Range::at_least(1.0),
                    "`scalar` and `compact` velocity blocks: stencil members closer than this enter the block", "1.8")
            .with_range(">= 1 (units of r0)"),
        integer_option(i, "krylov_dimension", MESOTHERM_CASE_FIELD(integrator.krylov_dimension), Range::non_negative(),
                       "`gmres` only: Krylov subspace dimension (0: the SUNDIALS default, 5)", "10"),
        real_option(i, "linear_tolerance", MESOTHERM_CASE_FIELD(integrator.linear_tolerance), {0.0, 1.0, true, true},
                    "`gmres` only: the Krylov solve stops below this fraction of the Newton tolerance "
                    "(SUNDIALS' eplifac)",
                    "0.1"),
        real_option(i, "skin", MESOTHERM_CASE_FIELD(model.skin), Range::positive(),
                    "Verlet skin of the neighbour list: neighbours are kept up to range + skin and the list is "
                    "rebuilt once a particle moved half of it (costs, not results)",
                    "0.5")
            .with_range("> 0 (units of r0)"),
        real_option(i, "rebalance_ghost_growth", MESOTHERM_CASE_FIELD(model.rebalance_ghost_growth),
                    Range::non_negative(),
                    "MPI runs: the particles are cut afresh among the processes, and migrate to their new owners, "
                    "once the ghost copies over all processes exceed this factor times their count after the last "
                    "cut; 0: never (costs, not results)",
                    "1.5")
            .with_range("0 or > 1"),
        boolean_option(i, "implicit_kinematics", MESOTHERM_CASE_FIELD(model.implicit_kinematics),
                       "`arkode-imex` split: true puts x' = v into the implicit part with the dissipation, false "
                       "keeps it explicit with the conservative forces (docs/theory.md, \"IMEX split\")"),
    };
}

std::vector<OptionSpec> run_options() {
    namespace fs = std::filesystem;
    const std::string r = "run";
    OptionSpec output = custom_option(
        r, "output", "string", "`results/<case stem>.h5`", "ends in `.h5`",
        "H5MD output, relative to the current directory; its directory is created. `mesotherm run --output "
        "FILE.h5` overrides it",
        "\"elsewhere/out.h5\"",
        [](SectionReader& section, Case& c) {
            const std::string stem = fs::path(c.name).stem().string();
            c.run.output = section.text("output", (fs::path("results") / (stem + ".h5")).string());
        },
        output_value);
    output.takes_text = true;
    OptionSpec checkpoint = text_option(r, "checkpoint", MESOTHERM_CASE_FIELD(run.checkpoint), "checkpoint file",
                                        "\"elsewhere/state.h5\"")
                                .with_default("`<output stem>.checkpoint.h5`")
                                .with_range("ends in `.h5`, differs from `output`");
    // Not given: left out, so the checkpoint keeps following the output (restart --output).
    checkpoint.value = [](const Case& c, std::size_t) -> std::optional<TomlValue> {
        if (c.run.checkpoint.empty()) return std::nullopt;
        return TomlValue(c.run.checkpoint);
    };
    OptionSpec author = text_option(r, "author", MESOTHERM_CASE_FIELD(run.author),
                                    "`/h5md/author` name of the output and the checkpoints", "\"Ada Lovelace\"")
                            .with_default("the login name (`$USER`)");
    author.read = [](SectionReader& section, Case& c) { c.run.author = section.text("author", default_author()); };
    OptionSpec fields = custom_option(
        r, "fields", "array of strings", "[]", "names below, each once",
        "per-particle fields stored in each frame as `/particles/all/<name>` and shown by ParaView "
        "(docs/output.md): `phase` (pair weight alpha, 1 solid-like, 0 liquid-like), `potential_energy` (V0), "
        "`density` (many-body n_i), `heating_power` (dissipative heating plus conduction, V0/tau), "
        "`strain_rate` (|S_i|, 1/tau). An unknown name is an error naming `run.fields`",
        "[\"phase\", \"density\"]",
        [](SectionReader& section, Case& c) { c.run.fields = section.texts("fields", c.run.fields); },
        [](const Case& c, std::size_t) { return std::optional<TomlValue>(toml_array(c.run.fields, c.run.fields.size())); });
    return {
        real_option(r, "t_end", MESOTHERM_CASE_FIELD(run.t_end), Range::positive(), "final time", "2.5"),
        real_option(r, "output_interval", MESOTHERM_CASE_FIELD(run.output_interval), Range::positive(),
                    "time between frames (t_end always gets one)", "0.25"),
        std::move(output),
        real_option(r, "checkpoint_interval", MESOTHERM_CASE_FIELD(run.checkpoint_interval), Range::non_negative(),
                    "time between checkpoints; 0: only at the end or on a stop", "0.5"),
        std::move(checkpoint),
        boolean_option(r, "forces", MESOTHERM_CASE_FIELD(run.write_forces),
                       "also store the force on every particle in each frame"),
        std::move(fields),
        observables_option(),
        std::move(author),
        integer_option(r, "progress_reports_per_frame", MESOTHERM_CASE_FIELD(run.progress_reports_per_frame),
                       Range::at_least(1),
                       "progress reports (the CLI's progress line, Python's progress callback) between two frames",
                       "2"),
    };
}

void read_integrator_section(SectionReader& section, Case& result) {
    read_declared_options("integrator", section, result);
    section.finish();
    try {
        result.integrator.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

void read_run_section(SectionReader& section, Case& result) {
    namespace fs = std::filesystem;
    read_declared_options("run", section, result);
    section.finish();
    RunOptions& options = result.run;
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
