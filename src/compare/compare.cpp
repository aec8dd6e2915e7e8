// compare_integrators: every method spec at every tolerance against one reference, timed.

#include "mesotherm/compare.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "compare/compare_reference.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// RMS over particles (columns) of |a_i - ref_i|, divided by the RMS of |ref_i|; absolute
/// when that RMS is below 1e-12 (e.g. temperatures of a cold case, velocities at rest).
double scaled_rms_error(const Matrix& a, const Matrix& ref) {
    const double n = std::max<double>(1.0, static_cast<double>(ref.cols()));
    const double difference = std::sqrt((a - ref).squaredNorm() / n);
    const double scale = std::sqrt(ref.squaredNorm() / n);
    return scale > 1e-12 ? difference / scale : difference;
}

/// @p base at tolerance @p rtol, absolute tolerances scaled alike.
IntegratorOptions at_tolerance(IntegratorOptions options, const IntegratorOptions& base, double rtol) {
    const double scale = rtol / base.rtol;
    options.rtol = rtol;
    options.atol_position = base.atol_position * scale;
    options.atol_velocity = base.atol_velocity * scale;
    options.atol_temperature = base.atol_temperature * scale;
    return options;
}

void copy_stats(const IntegratorStats& stats, RunRecord& record) {
    record.steps = stats.steps;
    record.failed_steps = stats.failed_steps;
    record.rhs_evaluations = stats.rhs_evaluations;
    record.jacobian_setups = stats.jacobian_setups;
    record.newton_iterations = stats.newton_iterations;
    record.linear_iterations = stats.linear_iterations;
}

void mark_failed(RunRecord& record, const std::string& message) {
    record.ok = false;
    record.message = message;
    record.position_error = record.velocity_error = record.temperature_error = record.energy_error = kNaN;
}

/// One timed integration to t_end; fills counters, errors and status of @p record.
void run_once(const System& system, const ModelOptions& model, const IntegratorOptions& options, double t_end,
              const ReferenceState& ref, RunRecord& record, double& wall_seconds) {
    try {
        Simulation sim(system, model, options);
        const double h0 = sim.energy().total();
        const auto start = std::chrono::steady_clock::now();
        try {
            sim.advance_to(t_end);
        } catch (const Error&) {
            wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            copy_stats(sim.stats(), record);  // the work done up to the failure
            throw;
        }
        wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        copy_stats(sim.stats(), record);
        const Matrix x = sim.positions(), v = sim.velocities();
        const Vector T = sim.temperatures();
        if (!(x.allFinite() && v.allFinite() && T.allFinite())) {
            mark_failed(record, "non-finite state at t = " + std::to_string(t_end) + " (unstable)");
            return;
        }
        record.ok = true;
        record.message.clear();
        record.position_error = scaled_rms_error(x, ref.x);
        record.velocity_error = scaled_rms_error(v, ref.v);
        record.temperature_error = scaled_rms_error(T, ref.T);
        record.energy_error = std::abs(sim.energy().total() - h0 - sim.flows().supplied());
    } catch (const Error& e) {
        mark_failed(record, e.what());
    }
}

RunRecord timed_run(const System& system, const ModelOptions& model, const MethodSpec& spec,
                    const IntegratorOptions& options, double rtol, double t_end, const ReferenceState& ref,
                    int repeats) {
    RunRecord record;
    record.method = spec.text;
    record.rtol = rtol;
    record.dt = options.dt;
    record.wall_seconds = std::numeric_limits<double>::infinity();
    for (int r = 0; r < std::max(1, repeats); ++r) {
        double seconds = 0.0;
        run_once(system, model, options, t_end, ref, record, seconds);
        record.wall_seconds = std::min(record.wall_seconds, seconds);
        if (!record.ok) break;  // a failure repeats identically
    }
    return record;
}

void check_inputs(double t_end, const std::vector<std::string>& methods, const std::vector<double>& rtols,
                  const std::vector<MethodSpec>& specs) {
    require(std::isfinite(t_end) && t_end > 0.0, "compare: t_end must be positive, got " + std::to_string(t_end));
    require(!methods.empty(), "compare: no methods given");
    for (double rtol : rtols)
        require(std::isfinite(rtol) && rtol > 0.0, "compare: tolerances must be positive, got " + std::to_string(rtol));
    bool any_adaptive = false;
    for (const MethodSpec& spec : specs) any_adaptive = any_adaptive || !spec.fixed_step();
    require(!any_adaptive || !rtols.empty(), "compare: no tolerances given for the adaptive methods");
}

}  // namespace

ComparisonResult compare_integrators(const System& system, const ModelOptions& model, const IntegratorOptions& base,
                                     double t_end, const std::vector<std::string>& methods,
                                     const std::vector<double>& rtols, const CompareOptions& options) {
    // Every spec is checked before the (possibly long) reference run.
    std::vector<MethodSpec> specs;
    std::vector<IntegratorOptions> spec_options;
    for (const std::string& text : methods) {
        specs.push_back(parse_method_spec(text));
        spec_options.push_back(apply_method_spec(specs.back(), base));
    }
    check_inputs(t_end, methods, rtols, specs);

    ComparisonResult result;
    result.t_end = t_end;
    result.reference_rtol = options.reference_rtol;
    const IntegratorOptions reference = reference_integrator_options(base, options);
    detail::LoadedReference loaded =
        detail::load_or_compute_reference(system, model, reference, t_end, options.reference_cache);
    result.reference = std::move(loaded.state);
    result.reference_key = loaded.key;
    result.reference_from_cache = loaded.from_cache;
    result.reference_computations = loaded.computations;

    auto record = [&](RunRecord run) {
        if (options.on_run) options.on_run(run);
        result.runs.push_back(std::move(run));
    };
    for (std::size_t k = 0; k < specs.size(); ++k) {
        if (specs[k].fixed_step()) {
            record(timed_run(system, model, specs[k], spec_options[k], kNaN, t_end, result.reference, options.repeats));
            continue;
        }
        for (double rtol : rtols)
            record(timed_run(system, model, specs[k], at_tolerance(spec_options[k], base, rtol), rtol, t_end,
                             result.reference, options.repeats));
    }
    return result;
}

}  // namespace mesotherm
