#pragma once
/// @file model.hpp
/// @brief The coupled thermo-mechanical model as an OdeProblem: it sums the physics terms into
///        f(t, y) with y = [x, v, T], its explicit/implicit split, the exact Jacobian and the energy.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/particle_model.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

/// Work the model did, counted over its lifetime (every evaluation, the model's own included).
struct ModelCounters {
    std::int64_t rhs_calls = 0;        ///< rhs() calls (a repeated point is served from the last evaluation)
    std::int64_t evaluations = 0;      ///< evaluations of the terms actually done, for any purpose
    std::int64_t own_evaluations = 0;  ///< of which for the model's bookkeeping (energy flows at accepted steps)
    std::int64_t jacobians = 0;        ///< Jacobian assemblies
    std::int64_t products = 0;         ///< Jacobian-vector products
    std::int64_t skin_violations = 0;  ///< trial states refused for moving a particle beyond an interaction range
    std::int64_t trial_rebuilds = 0;   ///< neighbour lists rebuilt at a trial state beyond half the skin
};

/// The model of docs/theory.md: a sum of Terms (conservative forces, dissipation with its heating,
/// conduction, loads, kinematics, and any a host adds) over one System, with group conditions.
///
/// Split (each term states its own, see TermParts): explicit = the conservative and external
/// forces; implicit = dissipative forces, heating and conduction (and, with the consistent
/// closure, the effective capacity); the kinematics x' = v goes with the implicit part unless
/// options.implicit_kinematics is false.
///
/// Evaluation is pure: rhs, jacobian, jacobian_times_vector and energy depend on (t, y) alone.
/// The neighbour list (and with it the Jacobian pattern, pattern_version()) changes only
/// between steps, in step_accepted(); a trial state that moved a particle more than half the
/// skin since the list was built is refused with a recoverable Error, so adaptive integrators
/// retry a smaller step (docs/theory.md, "Neighbour lists and pure evaluation").
class Model final : public ParticleModel {
public:
    /// Takes a copy of @p system; validates everything (groups named in conditions must exist).
    /// @p host_terms are built after the built-in terms; @p particle_ids (one per particle,
    /// default 0 .. N-1) are the ids messages name and term factories see.
    Model(const System& system, const ModelOptions& options, const std::vector<TermFactory>& host_terms = {},
          std::vector<int> particle_ids = {});
    ~Model() override;
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    /// Adds a host's own term after the built-in ones (before the first step; the neighbour
    /// list grows to the term's range). Its results enter rhs, Jacobian, products and energy.
    void add_term(std::unique_ptr<Term> term) override;
    /// Adds the term @p factory builds for this model's particles (nothing when it returns null).
    void add_term(const TermFactory& factory) override;

    /// The starting state built from the system, with held velocities and temperatures applied.
    Vector initial_state() const override;
    /// The system this model was built from (positions etc. as given, not as integrated).
    const System& system() const override;
    /// The options this model was built with.
    const ModelOptions& options() const override;
    /// 0 .. N-1, or the ids given at construction.
    const std::vector<int>& particle_ids() const override;
    /// A copy of @p whole: one process holds the whole state.
    Vector local_part(const double* whole) const override;
    /// A copy of @p y.
    Vector gather(const double* y) const override;

    StateLayout layout() const override;
    void rhs(double t, const double* y, double* ydot, RhsPart part) override;
    void jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) override;
    void jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) override;
    std::int64_t pattern_version() const override;
    const CsrMatrix* jacobian_pattern() override;
    void jacobian_values(double t, const double* y, RhsPart part, double* values) override;
    void preconditioner_setup(double t, const double* y, double gamma, RhsPart part) override;
    bool preconditioner_rescale(double gamma, RhsPart part) override;
    void preconditioner_solve(const double* r, double* z) override;
    void step_accepted(double t, const double* y) override;
    double energy(double t, const double* y) override;
    std::int64_t neighbor_rebuilds() const override;
    std::int64_t refused_states() const override;
    std::int64_t trial_rebuilds() const override;
    std::int64_t model_evaluations() const override;
    bool conservative_dynamics() const override;

    /// Work counters (every evaluation, the model's own included).
    const ModelCounters& counters() const;
    /// Makes @p y the state the neighbour list serves, rebuilding it (and the Jacobian pattern)
    /// when a particle moved more than half the skin since the last build. Integrators do this
    /// in step_accepted(); call it before evaluating far from the last accepted state (a
    /// restart, a perturbed configuration, a host integrator that has no accepted-step hook).
    void prepare_state(const double* y) override;
    /// Watches @p flag (null: none; it must outlive its use here). Once it is true, the
    /// evaluations integrators ask for (rhs, Jacobian, products, preconditioner) throw
    /// StopRequested between terms, so a stop need not wait for a long evaluation to end;
    /// energy_parts(), particle_fields() and total_forces() always complete.
    void set_stop_flag(const std::atomic<bool>* flag) override;
    void set_schedule_interval(double from, double to) override;
    /// True: one process holds every particle.
    bool stops_within_steps() const override { return true; }
    bool any_process(bool value) const override { return value; }
    int largest_on_any_process(int value) const override { return value; }
    void on_root(const std::function<void()>& body) const override { body(); }
    void agree_on_failure(const std::function<void()>& body) const override { body(); }
    /// Kinetic, potential and thermal energy and the dissipation rate at (t, y); reuses the
    /// last evaluation when that was at the same point.
    EnergyParts energy_parts(const double* y, double t = 0.0) override;
    /// Declares particles [@p owned, N) ghost copies of particles another process owns (a
    /// DistributedModel's local model): they are evaluated, since the owned particles'
    /// neighbours need them, but left out of the energies, flows and dissipation rate, which
    /// then sum over [0, owned) only. Default: all N are owned. Call before evaluating.
    /// @p ids, when given (one per particle), are the particle ids error messages name.
    void set_owned_particles(int owned, std::vector<int> ids = {});
    /// The stiff blocks of the preconditioner, as preconditioner_setup() builds them.
    struct PreconditionerBlocks {
        const CsrMatrix& velocity;     ///< I - gamma J_vv: width N rows, particle-major (row i width + a)
        int velocity_width;            ///< D, or 1 for a scalar block shared by the D components
        const CsrMatrix& temperature;  ///< I - gamma J_TT: N rows
        double position_coupling;      ///< z_x = r_x + position_coupling z_v (gamma, or 0 when x' = v is not in the part)
    };
    /// Assembles the blocks of the preconditioner for (t, y, gamma, part) without factorising
    /// them, for a host (a distributed model) that solves them itself; valid until the next
    /// preconditioner call. P z = r is then: z_v = velocity^-1 r_v, z_T = temperature^-1 r_T,
    /// z_x = r_x + position_coupling z_v.
    PreconditionerBlocks assemble_preconditioner_blocks(double t, const double* y, double gamma, RhsPart part);
    /// Frees the blocks assemble_preconditioner_blocks() filled, once the host has copied what
    /// it needs (they are the largest arrays of a model); the next set-up rebuilds them.
    void release_preconditioner_blocks();
    /// Particles that count in the sums (see set_owned_particles).
    int owned_particles() const;
    /// The largest distance at which two particles interact (the neighbour list's cutoff).
    double interaction_range() const;
    /// The neighbour list's skin (options().skin times r0).
    double neighbor_skin() const;
    /// Boundary flows accumulated over the accepted steps so far.
    EnergyFlows flows() const override;
    /// Restarts the flow accumulators (e.g. after resetting an integrator), starting at (t, y).
    void reset_flows(double t, const double* y) override;
    /// Continues the accounting of an earlier run (restart from a checkpoint).
    void restore_flows(const EnergyFlows& flows) override;
    /// Phase, potential energy, density, heating power and strain-rate magnitude of every particle at @p y.
    ParticleFields particle_fields(const double* y, double t = 0.0) override;
    /// Forces (conservative + dissipative + external) on every particle at (t, y), D x N.
    Matrix total_forces(const double* y, double t = 0.0) override;
    /// Forces and heating power of the owned particles [0, owned_particles()) at (t, y).
    ParticleLoads local_loads(const double* y, double t = 0.0) override;
    ParticleLoads accepted_loads() override;
    /// Leaves @p values as they are: one process holds every particle.
    void sum_over_processes(double* values, int count) const override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
