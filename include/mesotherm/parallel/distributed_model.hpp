#pragma once
/// @file parallel/distributed_model.hpp
/// @brief The model split over the processes of an MPI communicator: each process owns the
///        particles of one spatial domain and advances their [x, v, T] as its part of a
///        distributed ODE state; ghost copies of its neighbours' particles are refreshed
///        before every evaluation.

#include <memory>
#include <vector>

#include "mesotherm/model.hpp"
#include "mesotherm/parallel/communicator.hpp"

namespace mesotherm {

/// An OdeProblem whose state is distributed: this process's part is [x, v, T] of the
/// particles it owns (owned_ids(), ascending), in the layout of StateLayout{D, owned()}.
///
/// - Ownership comes from a recursive coordinate bisection of the positions (balanced by
///   particle count), at construction and again at each rebalance(): SUNDIALS keeps the length
///   of its vectors for the life of an integrator, so particles migrate between integrations
///   (Simulation re-cuts when rebalance_due() and starts its integrator afresh; docs/scaling.md).
/// - Each process evaluates a local Model over its own particles followed by ghosts: every
///   particle of another process within two interaction ranges plus the skin of its own
///   particles' bounding box (two hops: a force needs its neighbours' densities and strain
///   rates). The ghost set is recomputed, like a neighbour list, when the largest
///   displacement since could carry a particle past half the skin.
/// - Owner computes: a particle's rows come from its owner's loop, exactly as serially.
/// - Every call the integrator makes is collective, and so is its failure: when the
///   evaluation throws on one process, it throws the same error on all (same SUNDIALS return
///   code everywhere).
/// - The preconditioner is the serial block preconditioner over all processes: each process
///   assembles its local model's velocity and temperature blocks, keeps its owned rows with
///   global column numbers, and one BoomerAMG per block spans the processes (hypre ParCSR).
///   With ModelOptions::block_solver = SparseLu it is restricted additive Schwarz instead
///   (each process factorises its local blocks, ghosts included, and keeps its owned rows).
///   The Jacobian matrix is not assembled across processes: direct linear solvers (dense,
///   klu) are refused.
class DistributedModel final : public ParticleModel {
public:
    /// Every process passes the same whole @p system and @p options (collective). Throws
    /// mesotherm::Error on invalid input or when a process would own no particle.
    DistributedModel(const System& system, const ModelOptions& options, const Communicator& communicator);
    ~DistributedModel() override;
    DistributedModel(const DistributedModel&) = delete;
    DistributedModel& operator=(const DistributedModel&) = delete;

    /// This process's part of the state: layout StateLayout{D, owned()}.
    StateLayout layout() const override;
    std::int64_t global_size() const override;
    const Communicator* communicator() const override;
    void rhs(double t, const double* y, double* ydot, RhsPart part) override;
    /// Refused (mesotherm::Error): the Jacobian is not assembled across processes.
    void jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) override;
    void jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) override;
    std::int64_t pattern_version() const override;
    void preconditioner_setup(double t, const double* y, double gamma, RhsPart part) override;
    bool preconditioner_rescale(double gamma, RhsPart part) override;
    void preconditioner_solve(const double* r, double* z) override;
    void step_accepted(double t, const double* y) override;
    double energy(double t, const double* y) override;
    std::int64_t neighbor_rebuilds() const override;
    std::int64_t refused_states() const override;
    std::int64_t model_evaluations() const override;
    bool conservative_dynamics() const override;

    /// The whole system this model was built from (the same on every process).
    const System& system() const override;
    const ModelOptions& options() const override;
    /// Global ids (columns of system()) of the particles this process owns, ascending.
    const std::vector<int>& owned_ids() const;
    /// The same as owned_ids().
    const std::vector<int>& particle_ids() const override;
    /// Keeps @p factory for every local model (now and after each ghost rebuild or
    /// migration), widening the ghost layer to its range. Collective.
    void add_term(const TermFactory& factory) override;
    /// Refused (mesotherm::Error): a term object serves one local model; give a TermFactory.
    void add_term(std::unique_ptr<Term> term) override;
    /// Ignored: a stop is agreed between advances (stops_within_steps() is false).
    void set_stop_flag(const std::atomic<bool>* flag) override;
    void set_schedule_interval(double from, double to) override;
    bool stops_within_steps() const override { return false; }
    bool any_process(bool value) const override;
    int largest_on_any_process(int value) const override;
    void on_root(const std::function<void()>& body) const override;
    void agree_on_failure(const std::function<void()>& body) const override;
    /// True when the ghosts over every process have grown beyond
    /// ModelOptions::rebalance_ghost_growth times their count just after the last cut.
    bool rebalance_due(const double* y) override;
    /// Gathers the state, cuts it afresh, and returns this process's new part (flows kept).
    Vector rebalance(double t, const double* y) override;
    std::int64_t rebalances() const override;
    /// Ghosts over every process just after the last cut. Collective.
    std::int64_t ghosts_at_cut() const;
    /// Number of particles this process owns.
    int owned() const;
    /// Ghost particles this process holds now.
    int ghosts() const;
    /// Ghost-set recomputations so far (particles that moved; collective events).
    std::int64_t halo_rebuilds() const;
    /// Ghost refreshes so far: one per rhs, preconditioner setup and solve, two per product.
    std::int64_t halo_exchanges() const;
    /// Values (doubles) this process sends per refresh: 2 D + 1 per particle sent.
    std::int64_t halo_values_sent() const;

    /// This process's part of the starting state (held velocities and temperatures applied).
    Vector initial_state() const override;
    /// This process's part of the whole state @p global (N (2 D + 1) values, particle-id order).
    Vector local_part(const double* global) const override;
    /// The whole state, in particle-id order, on rank 0 (empty elsewhere), from every
    /// process's part @p y. Collective.
    Vector gather(const double* y) const override;
    /// Columns of @p local (one per owned particle) as one matrix in particle-id order on
    /// rank 0 (empty elsewhere). Collective.
    Matrix gather_columns(const Matrix& local) const;

    /// Makes @p y (this process's part) the state the ghosts and neighbour lists serve,
    /// recomputing the ghost set. Collective.
    void prepare_state(const double* y) override;
    /// Energies summed over every process at (t, y). Collective.
    EnergyParts energy_parts(const double* y, double t = 0.0) override;
    /// Boundary flows summed over every process. Collective.
    EnergyFlows flows() const override;
    /// Restarts the flow accounting at (t, y). Collective.
    void reset_flows(double t, const double* y) override;
    /// Continues the accounting of an earlier run (the same totals on every process). Collective.
    void restore_flows(const EnergyFlows& flows) override;
    /// Per-particle fields of every particle in id order on rank 0 (empty elsewhere). Collective.
    ParticleFields particle_fields(const double* y, double t = 0.0) override;
    /// Total forces on every particle (D x N, id order) on rank 0 (empty elsewhere). Collective.
    Matrix total_forces(const double* y, double t = 0.0) override;
    /// Forces and heating power of the owned particles (owned_ids() order). Collective.
    ParticleLoads local_loads(const double* y, double t = 0.0) override;
    /// The owned particles' loads at the state of the last step_accepted() (kept across ghost
    /// rebuilds: the local model is then evaluated there again). Collective.
    ParticleLoads accepted_loads() override;
    /// Sums @p values over the processes (MPI_Allreduce). Collective.
    void sum_over_processes(double* values, int count) const override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
