#pragma once
/// @file model.hpp
/// @brief The coupled thermo-mechanical model as an OdeProblem: it sums the physics terms into
///        f(t, y) with y = [x, v, T], its explicit/implicit split, the exact Jacobian and the energy.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/ode_problem.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

/// The parts of the total energy H = kinetic + potential + thermal at one state.
struct EnergyParts {
    double kinetic = 0.0;            ///< sum_i m_i |v_i|^2 / 2
    double potential = 0.0;          ///< conservative energy E(x, T): pair plus many-body, mixed
    double thermal = 0.0;            ///< sum_i c_i T_i
    double dissipation_rate = 0.0;   ///< D (the mechanical power lost is 2 D)
    /// H = kinetic + potential + thermal.
    double total() const { return kinetic + potential + thermal; }
};

/// Energy that entered or left through the boundaries since the start, integrated over the
/// accepted steps with the trapezoidal rule (see docs/theory.md, "Energy budget").
struct EnergyFlows {
    double dissipated = 0.0;         ///< integral of 2 D: mechanical energy turned into heat
    double reservoir_heat = 0.0;     ///< heat put in by held-temperature groups (negative: removed)
    double prescribed_work = 0.0;    ///< work done by the holders of held-velocity groups
    double external_work = 0.0;      ///< work of external forces on free particles
    /// Energy the paper closure creates with a temperature-dependent potential: the integral of
    /// sum_i (dE/dT_i) dT_i/dt (zero with the consistent closure; docs/theory.md, Part II section 7).
    double closure_defect = 0.0;
    /// Energy put in through the boundaries: reservoir heat + prescribed work + external work
    /// (H(t) - H(0) should equal it).
    double supplied() const { return reservoir_heat + prescribed_work + external_work; }
};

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

/// Per-particle fields at one state, for output and analysis (each of length N).
struct ParticleFields {
    Vector pair_weight;        ///< alpha(T_i): 1 solid-like, 0 liquid-like (the phase)
    Vector potential_energy;   ///< e_i, particle i's share of E (sums to the potential energy)
    Vector density;            ///< n_i, the many-body local density
    Vector heating_power;      ///< heat into particle i: dissipative heating q_i plus conduction Q_i
    Vector strain_rate;        ///< |S_i| (Frobenius norm of the local strain-rate tensor; 0 without dissipation)
};

/// One field of ParticleFields as outputs name it (`[run] fields`, H5MD, ParaView).
struct ParticleFieldInfo {
    const char* name;                     ///< "phase", "potential_energy", ...
    const char* unit;                     ///< H5MD unit string in reduced units ("" when dimensionless)
    Vector ParticleFields::*member;       ///< where the values are
};

/// Every output field of ParticleFields: phase (the pair weight alpha), potential_energy,
/// density, heating_power, strain_rate.
const std::vector<ParticleFieldInfo>& particle_field_catalog();

/// The catalog entry named @p name, or nullptr when there is none.
const ParticleFieldInfo* find_particle_field(const std::string& name);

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
class Model final : public OdeProblem {
public:
    /// Takes a copy of @p system; validates everything (groups named in conditions must exist).
    Model(const System& system, const ModelOptions& options);
    ~Model() override;
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    /// Adds a host's own term after the built-in ones (before the first step; the neighbour
    /// list grows to the term's range). Its results enter rhs, Jacobian, products and energy.
    void add_term(std::unique_ptr<Term> term);

    /// The starting state built from the system, with held velocities and temperatures applied.
    Vector initial_state() const;
    /// The system this model was built from (positions etc. as given, not as integrated).
    const System& system() const;
    /// The options this model was built with.
    const ModelOptions& options() const;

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
    void prepare_state(const double* y);
    /// Watches @p flag (null: none; it must outlive its use here). Once it is true, the
    /// evaluations integrators ask for (rhs, Jacobian, products, preconditioner) throw
    /// StopRequested between terms, so a stop need not wait for a long evaluation to end;
    /// energy_parts(), particle_fields() and total_forces() always complete.
    void set_stop_flag(const std::atomic<bool>* flag);
    /// Kinetic, potential and thermal energy and the dissipation rate at (t, y); reuses the
    /// last evaluation when that was at the same point.
    EnergyParts energy_parts(const double* y, double t = 0.0);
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
    const EnergyFlows& flows() const;
    /// Restarts the flow accumulators (e.g. after resetting an integrator), starting at (t, y).
    void reset_flows(double t, const double* y);
    /// Continues the accounting of an earlier run (restart from a checkpoint).
    void restore_flows(const EnergyFlows& flows);
    /// Phase, potential energy, density, heating power and strain-rate magnitude of every particle at @p y.
    ParticleFields particle_fields(const double* y, double t = 0.0);
    /// Forces (conservative + dissipative + external) on every particle at (t, y), D x N.
    Matrix total_forces(const double* y, double t = 0.0);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
