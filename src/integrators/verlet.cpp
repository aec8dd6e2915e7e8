// Fixed-step velocity Verlet on y = [x, v, T], the explicit baseline. Two schemes for
// velocity-dependent forces and temperatures (IntegratorOptions::verlet_scheme; derivation,
// stability and measured accuracy in docs/theory.md, Part III, "Velocity Verlet").
//
// predictor-corrector: one step of size h from (x, v, T) with f_n = f(t, y) known:
//   v_half = v + h/2 a_n                        (half kick, a = f_v)
//   x_new  = x + h v_half                       (drift; uses the seam's x' = v)
//   predictor  v* = v + h a_n,  T* = T + h Tdot_n
//   f*     = f(t + h, [x_new, v*, T*])
//   v_new  = v_half + h/2 f*_v                  (second half kick at the predicted velocity)
//   T_new  = T + h/2 (Tdot_n + f*_T)            (trapezoidal rule, explicit via the predictor)
//   f_new  = f(t + h, y_new)                    (reused as f_n of the next step)
// The dissipative force enters at second order through the predictor (Heun on the v-v
// block), so the method stays second order with damping; its stability needs
// h * lambda_max(M^-1 C) <= 2 and h * omega_max < 2. Two evaluations of f per step.
//
// groot-warren (Groot & Warren 1997, the modified velocity Verlet of explicit DPD codes):
//   x_new  = x + h v_half                       (as above)
//   v~     = v + lambda h a_n,  T~ = T + lambda h Tdot_n
//   f~     = f(t + h, [x_new, v~, T~])          (the only evaluation of the step)
//   v_new  = v + h/2 (a_n + f~_v),  T_new = T + h/2 (Tdot_n + f~_T)
//   f~ is kept as f_n of the next step: it was evaluated at the predicted v~ and T~, not at
//   the corrected state. Second order for lambda = 1 only (first order otherwise); damping
//   stable for h * lambda_max < min(1/lambda, 1/|lambda - 1/2|). The problem's bookkeeping
//   (step_accepted: energy flows) is handed the evaluated state, so that it reuses f~
//   instead of evaluating the corrected state: one evaluation of f per step.
//
// Without velocity-dependent forces (conservative_dynamics()) both schemes are the same
// classic velocity Verlet, bit for bit: one force call per step, symplectic, energy error
// O(h^2) without drift.

#include "integrators/backends.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "integrators/phase_timer.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

class VerletIntegrator final : public Integrator {
public:
    VerletIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0, const double* y0)
        : problem_(problem), options_(options), layout_(problem.layout()), t_(t0),
          y_(y0, y0 + layout_.size()), f_(y_.size()), trial_(y_.size()), f_trial_(y_.size()) {
        if (one_evaluation_) corrected_.resize(y_.size());
        evaluate(t_, y_, f_);
    }

    void advance_to(double t) override {
        ScopedPhaseTimer timer(total_seconds_);
        require(std::isfinite(t) && t >= t_,
                fmt::format("verlet: advance_to({}) is before the current time {}", t, t_));
        if (t == t_) return;
        // Equal steps no larger than dt that land exactly on t (ratio rounded with slack so that
        // outputs at multiples of dt keep the step dt).
        const double ratio = (t - t_) / options_.dt;
        const double steps = std::max(1.0, std::ceil(ratio * (1.0 - 1e-12)));
        if (steps > static_cast<double>(options_.max_steps))
            throw Error(fmt::format("verlet: too much work: reaching t = {} from t = {} needs {} steps of "
                                    "dt = {}, more than max_steps = {}",
                                    t, t_, steps, options_.dt, options_.max_steps));
        const double start = t_;
        const auto n = static_cast<std::int64_t>(steps);
        const double h = (t - start) / steps;
        for (std::int64_t k = 1; k <= n; ++k) take_step(h, k == n ? t : start + static_cast<double>(k) * h);
    }

    void step() override {
        ScopedPhaseTimer timer(total_seconds_);
        take_step(options_.dt, t_ + options_.dt);
    }

    double time() const override { return t_; }
    const double* state() const override { return y_.data(); }

    IntegratorStats stats() const override {
        IntegratorStats s;
        s.steps = steps_;
        s.rhs_evaluations = rhs_evaluations_;
        s.neighbor_rebuilds = problem_.neighbor_rebuilds();
        s.model_evaluations = problem_.model_evaluations();
        s.rhs_seconds = rhs_seconds_;
        s.total_seconds = total_seconds_;
        return s;
    }

    void reset(double t, const double* y) override {
        require(std::isfinite(t), fmt::format("verlet: reset to a non-finite time {}", t));
        std::vector<double> fresh(y, y + y_.size());
        std::vector<double> f(y_.size());
        steps_ = rhs_evaluations_ = 0;
        rhs_seconds_ = total_seconds_ = 0.0;
        evaluate(t, fresh, f);
        t_ = t;
        y_.swap(fresh);
        f_.swap(f);
    }

    std::string description() const override {
        if (options_.verlet_scheme == VerletScheme::GrootWarren)
            return fmt::format("verlet, groot-warren lambda = {} (dt = {})", options_.verlet_lambda, options_.dt);
        return fmt::format("verlet (dt = {})", options_.dt);
    }

private:
    /// f(t, y) into @p out; failures become an Error naming the time and the cause.
    void evaluate(double t, const std::vector<double>& y, std::vector<double>& out) {
        ScopedPhaseTimer timer(rhs_seconds_);
        ++rhs_evaluations_;
        try {
            problem_.rhs(t, y.data(), out.data(), RhsPart::Full);
        } catch (const StopRequested&) {
            throw StopRequested(fmt::format("verlet: stopped on request at t = {}", t_));  // y_ is still that step
        } catch (const StepTooLarge& e) {
            // A fixed step cannot be retried smaller: one step carried a particle past the skin.
            throw Error(fmt::format("verlet failed at t = {}: cause: blow-up: rhs at t = {}: {} (dt = {} is too large "
                                    "or the motion is unstable)",
                                    t_, t, e.what(), options_.dt));
        } catch (const std::exception& e) {
            throw Error(fmt::format("verlet failed at t = {}: cause: rhs at t = {}: {}", t_, t, e.what()));
        }
        for (std::size_t i = 0; i < out.size(); ++i)
            if (!std::isfinite(out[i]))
                throw Error(fmt::format("verlet failed at t = {}: cause: the right-hand side at t = {} is not "
                                        "finite ({}) at entry {}",
                                        t_, t, out[i], i));
    }

    /// Advances by @p h to @p t_new (passed separately so the last step lands exactly).
    void take_step(double h, double t_new) {
        throw_if_stop_requested();
        if (one_evaluation_) take_groot_warren_step(h, t_new);
        else take_predictor_corrector_step(h, t_new);
    }

    void take_predictor_corrector_step(double h, double t_new) {
        const std::size_t v0 = layout_.offset(Block::Velocity);
        const std::size_t T0 = layout_.offset(Block::Temperature);
        const std::size_t n = y_.size();
        const std::size_t dof = v0;  // entries of x (and of v)
        // Predicted state: x_new, v*, T*.
        for (std::size_t i = 0; i < dof; ++i) {
            const double v_half = y_[v0 + i] + 0.5 * h * f_[v0 + i];
            trial_[i] = y_[i] + h * v_half;
            trial_[v0 + i] = y_[v0 + i] + h * f_[v0 + i];
        }
        for (std::size_t i = T0; i < n; ++i) trial_[i] = y_[i] + h * f_[i];
        evaluate(t_new, trial_, f_trial_);
        throw_if_stop_requested();  // between the two evaluations: a stop waits for at most one
        // Corrected state (x_new is final already).
        for (std::size_t i = 0; i < dof; ++i)
            trial_[v0 + i] = y_[v0 + i] + 0.5 * h * (f_[v0 + i] + f_trial_[v0 + i]);
        for (std::size_t i = T0; i < n; ++i) trial_[i] = y_[i] + 0.5 * h * (f_[i] + f_trial_[i]);
        if (conservative_) {
            // Accelerations depend on x alone and T' = 0: f at the corrected state only differs in
            // x' = v, which the next step does not read. Classic velocity Verlet: one force call.
            for (std::size_t i = 0; i < dof; ++i) f_trial_[i] = trial_[v0 + i];
        } else {
            evaluate(t_new, trial_, f_trial_);
        }
        y_.swap(trial_);
        f_.swap(f_trial_);
        t_ = t_new;
        ++steps_;
        problem_.step_accepted(t_, y_.data());
        check_step(t_, y_.data());
    }

    void take_groot_warren_step(double h, double t_new) {
        const std::size_t v0 = layout_.offset(Block::Velocity);
        const std::size_t T0 = layout_.offset(Block::Temperature);
        const std::size_t n = y_.size();
        const std::size_t dof = v0;
        const double lambda = options_.verlet_lambda;
        // Evaluated state: x_new (the same expression as predictor-corrector), v~, T~.
        for (std::size_t i = 0; i < dof; ++i) {
            const double v_half = y_[v0 + i] + 0.5 * h * f_[v0 + i];
            trial_[i] = y_[i] + h * v_half;
            trial_[v0 + i] = y_[v0 + i] + lambda * h * f_[v0 + i];
        }
        for (std::size_t i = T0; i < n; ++i) trial_[i] = y_[i] + lambda * h * f_[i];
        evaluate(t_new, trial_, f_trial_);
        // Corrected state: trapezoidal kicks with the old and the new (predicted-state) rates.
        for (std::size_t i = 0; i < dof; ++i) {
            corrected_[i] = trial_[i];
            corrected_[v0 + i] = y_[v0 + i] + 0.5 * h * (f_[v0 + i] + f_trial_[v0 + i]);
        }
        for (std::size_t i = T0; i < n; ++i) corrected_[i] = y_[i] + 0.5 * h * (f_[i] + f_trial_[i]);
        y_.swap(corrected_);
        f_.swap(f_trial_);  // f~ is the next step's f_n (its x rows, v~, are not read)
        t_ = t_new;
        ++steps_;
        // The bookkeeping sees the evaluated state (same x, v~, T~): its energy-flow rates are
        // then f~'s, with no second evaluation (docs/theory.md, "Velocity Verlet").
        problem_.step_accepted(t_, trial_.data());
        check_step(t_, y_.data());
    }

    void throw_if_stop_requested() const {
        if (stop_requested()) throw StopRequested(fmt::format("verlet: stopped on request at t = {}", t_));
    }

    OdeProblem& problem_;
    bool conservative_ = problem_.conservative_dynamics();
    IntegratorOptions options_;
    /// groot-warren on dissipative dynamics (on conservative dynamics both schemes are classic Verlet).
    bool one_evaluation_ = options_.verlet_scheme == VerletScheme::GrootWarren && !conservative_;
    StateLayout layout_;
    double t_;
    std::vector<double> y_, f_;           ///< state and f at (t_, y_)
    std::vector<double> trial_, f_trial_; ///< scratch: the state being built and its f
    std::vector<double> corrected_;       ///< groot-warren: the corrected state being built
    std::int64_t steps_ = 0;
    std::int64_t rhs_evaluations_ = 0;
    double rhs_seconds_ = 0.0;
    double total_seconds_ = 0.0;
};

// Velocity Verlet with step options.dt (options.method must be Verlet).
std::unique_ptr<Integrator> make_verlet_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                   double t0, const double* y0) {
    require(options.method == Method::Verlet && options.dt > 0.0, "verlet: needs method verlet and dt > 0");
    return std::make_unique<VerletIntegrator>(problem, options, t0, y0);
}

}  // namespace

std::vector<IntegratorBackend> verlet_backends() {
    return {{Method::Verlet, false, false, StepControl::Fixed, make_verlet_integrator}};
}

}  // namespace mesotherm
