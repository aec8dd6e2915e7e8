#include "mesotherm/parallel/distributed_model.hpp"

#include <algorithm>
#include <optional>
#include <utility>
#include <cmath>

#include <fmt/format.h>

#include "linear/block_solver.hpp"
#include "mesotherm/error.hpp"
#include "parallel/collectives.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/halo.hpp"

namespace mesotherm {
namespace {

/// The owned particles' entries of a local state (owned first, then ghosts) into @p owned_state.
void copy_owned(const StateLayout& local, const double* local_state, const StateLayout& owned, double* owned_state) {
    const std::int64_t n = owned.particles, dim = owned.dim;
    std::copy_n(local_state + local.offset(Block::Position), n * dim, owned_state + owned.offset(Block::Position));
    std::copy_n(local_state + local.offset(Block::Velocity), n * dim, owned_state + owned.offset(Block::Velocity));
    std::copy_n(local_state + local.offset(Block::Temperature), n, owned_state + owned.offset(Block::Temperature));
}

/// The owned rows of a local preconditioner block (@p width unknowns per particle) with its
/// columns renumbered from local particles to the global solver numbering @p solver_index;
/// @p diagonal receives the slot of each row's diagonal entry.
void global_rows(const CsrMatrix& local, int width, int owned, const std::vector<std::int64_t>& solver_index,
                 std::int64_t global_rows, CsrMatrix& rows, std::vector<std::int64_t>& diagonal) {
    const std::int64_t n = std::int64_t(owned) * width;
    rows.rows = n;
    rows.cols = global_rows;
    rows.row_start.assign(1, 0);
    rows.col_index.resize(std::size_t(local.row_start[n]));
    rows.values.resize(std::size_t(local.row_start[n]));
    diagonal.assign(std::size_t(n), -1);
    for (std::int64_t row = 0; row < n; ++row) {
        const std::int64_t own = solver_index[std::size_t(row / width)] * width + row % width;
        for (std::int64_t k = local.row_start[row]; k < local.row_start[row + 1]; ++k) {
            const std::int64_t column = local.col_index[k];
            const std::int64_t global = solver_index[std::size_t(column / width)] * width + column % width;
            rows.col_index[std::size_t(k)] = global;
            rows.values[std::size_t(k)] = local.values[k];
            if (global == own) diagonal[std::size_t(row)] = k;
        }
        rows.row_start.push_back(local.row_start[row + 1]);
    }
    require_invariant(std::find(diagonal.begin(), diagonal.end(), -1) == diagonal.end(),
                      "distributed preconditioner: a block row without its diagonal");
}

/// Throws a (recoverable) Error naming the first non-finite entry of an owned rhs or product.
void require_finite(const StateLayout& layout, const double* values, const std::vector<int>& ids, const char* what) {
    for (std::int64_t i = 0; i < layout.size(); ++i) {
        if (std::isfinite(values[i])) continue;
        throw Error(fmt::format("{} is not finite ({}) for particle {} ({} block)", what, values[i],
                                ids[std::size_t(layout.particle_of(i))], block_long_name(layout.block_of(i))));
    }
}

}  // namespace

struct DistributedModel::Impl {
    Impl(const System& system, const ModelOptions& options, const Communicator& communicator);
    ~Impl();

    MPI_Comm comm = MPI_COMM_NULL;  // our duplicate
    std::unique_ptr<Communicator> handle;  // on comm, for the integrator's vectors
    int rank = 0, size = 1;
    System system;                  // the whole system, as given
    ModelOptions options;
    std::vector<int> owned_ids;
    StateLayout owned_layout;
    std::vector<std::vector<int>> group_members_of;  // per global particle: the groups it belongs to
    std::optional<std::pair<double, double>> schedule_interval;  // set_schedule_interval(), for a rebuilt local model
    std::vector<int> owner_of, index_at_owner;       // per global particle (fixed for the run)
    std::vector<std::int64_t> first_particle;        // per rank: its first particle in the solver numbering

    // The preconditioner. Automatic and AMG: one BoomerAMG over all processes for each block
    // (each process gives its owned rows, global columns). Sparse LU: restricted additive
    // Schwarz, each process factorising its local model's blocks (owned and ghosts).
    bool global_amg = true;
    int velocity_width = 0;                  // of the velocity block: D, or 1 when scalar (set at each setup)
    std::vector<double> component_scratch;   // one velocity component, for a scalar block
    std::vector<int> local_ids;                      // per local particle (owned, then ghosts): its id
    std::vector<std::int64_t> solver_index;          // per local particle: its solver number
    CsrMatrix velocity_rows, temperature_rows;       // owned rows, global columns
    std::vector<std::int64_t> velocity_diagonal, temperature_diagonal;
    std::unique_ptr<BlockSolverBackend> velocity_amg, temperature_amg;
    double position_coupling = 0.0;

    // The ghost set and the local model over owned particles followed by ghosts.
    std::unique_ptr<Halo> halo;
    std::unique_ptr<Model> local;
    StateLayout local_layout;
    double range = 0.0, skin = 0.0;
    Matrix x_at_halo;                       // owned positions when the ghost set was made
    double displacement_at_last_step = 0.0; // largest owned displacement since, over all ranks
    std::int64_t halo_rebuilds = 0;
    std::int64_t earlier_rebuilds = 0, earlier_evaluations = 0;  // counters of replaced local models
    std::int64_t pattern_version = 0;

    // Work vectors in the local layout.
    Vector y, ydot, v, jv, r, z;
    // The state of the last preconditioner setup, for a rescale that must set up afresh.
    Vector initial;       // owned part of the starting state, held values applied
    Vector setup_state;
    double setup_time = 0.0, setup_gamma = 0.0;
    int setup_part = -1;  // -1: none yet

    std::int64_t exchanges = 0;
    std::vector<TermFactory> host_terms;   // built into every local model after the built-in terms
    std::int64_t rebalance_count = 0;
    std::int64_t ghosts_after_cut = 0;     // over every rank, just after the last cut
    Vector owned_at_rebuild;               // the owned state the ghost set was made for
    std::vector<double> accepted_owned;    // the owned state of the last step_accepted (accepted_loads)
    double accepted_time = 0.0;
    double rebuilt_at = 0.0;               // and its time

    /// Assigns every particle an owner by a count-balanced bisection of @p positions (D x N).
    void cut(const Matrix& positions);
    /// The interaction range and skin as the serial model sees them (built-in and host terms).
    void measure_range();

    void fill(const double* owned_state, Vector& target) {
        halo->fill(owned_layout, owned_state, local_layout, target.data());
        ++exchanges;
    }
    /// Largest displacement of any owned particle since the ghost set was made, over all ranks.
    double global_displacement(const double* owned_state) const;
    /// Makes the ghost set and the local model for the owned state @p y (collective).
    void rebuild(double t, const double* y_owned, bool keep_flows);
    /// Refuses a trial state that moved a particle beyond half the skin since the ghost set was made.
    void require_within_skin(const double* y_owned) const;
    mutable std::int64_t refused = 0;   // trial states this process refused (beyond half the skin)
    /// Factorises the global blocks (collective: BoomerAMG set-ups over every process).
    void factor_global();
    /// The local System: owned particles at @p y_owned, then the ghosts @p ghost_state (local layout).
    System local_system(const double* local_state) const;
};

DistributedModel::Impl::Impl(const System& sys, const ModelOptions& opts, const Communicator& communicator)
    : system(sys), options(opts) {
    MPI_Comm_dup(communicator.handle(), &comm);
    handle = std::make_unique<Communicator>(comm);
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    options.validate();
    // A rigid body's acceleration sums forces over all its members: a reduction inside the RHS
    // that the local models do not make. Refused rather than answered wrongly.
    for (const GroupCondition& c : options.conditions)
        require(!c.rigid || size == 1, "group '" + c.group + "': a rigid group runs on one process only (this run has " +
                                           std::to_string(size) + ")");
    system.validate(0.5 * options.potential.r0);
    cut(system.positions());
    global_amg = options.block_solver != BlockSolver::SparseLu;
    group_members_of.resize(system.size());
    for (std::size_t g = 0; g < system.groups().size(); ++g)
        for (int i : system.groups()[g].members) group_members_of[i].push_back(static_cast<int>(g));
}

void DistributedModel::Impl::cut(const Matrix& positions) {
    const std::vector<int> owner = bisect_by_count(system.box(), positions, size);
    owned_ids.clear();
    for (int i = 0; i < system.size(); ++i)
        if (owner[i] == rank) owned_ids.push_back(i);
    owned_layout = StateLayout{system.dim(), static_cast<int>(owned_ids.size())};
    owner_of = owner;
    index_at_owner.assign(std::size_t(system.size()), 0);
    first_particle.assign(std::size_t(size) + 1, 0);
    std::vector<int> next(size, 0);
    for (int i = 0; i < system.size(); ++i) index_at_owner[i] = next[owner[i]]++;
    for (int r = 0; r < size; ++r) first_particle[r + 1] = first_particle[r] + next[r];
    // The global numbering moved: the distributed AMG solvers start afresh at the next setup.
    velocity_amg.reset();
    temperature_amg.reset();
    setup_part = -1;
}

void DistributedModel::Impl::measure_range() {
    // From a model of one particle: the terms' ranges do not depend on the particles.
    System probe(system.box(), Matrix(system.positions().col(0)));
    for (const Group& g : system.groups()) probe.add_group(g.name, std::vector<int>{});
    const Model sample(probe, options, host_terms, {0});
    range = sample.interaction_range();
    skin = sample.neighbor_skin();
}

DistributedModel::Impl::~Impl() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized && comm != MPI_COMM_NULL) MPI_Comm_free(&comm);
}

System DistributedModel::Impl::local_system(const double* local_state) const {
    const int n = local_layout.particles;
    System local(system.box(), Matrix(local_layout.positions(local_state)));
    local.velocities() = local_layout.velocities(local_state);
    local.temperatures() = local_layout.temperatures(local_state);
    std::vector<std::vector<int>> members(system.groups().size());
    for (int k = 0; k < n; ++k) {
        const int id = local_ids[std::size_t(k)];
        local.masses()[k] = system.masses()[id];
        for (int g : group_members_of[id]) members[g].push_back(k);
    }
    for (std::size_t g = 0; g < members.size(); ++g) local.add_group(system.groups()[g].name, std::move(members[g]));
    return local;
}

void DistributedModel::Impl::rebuild(double t, const double* y_owned, bool keep_flows) {
    const Matrix x = owned_layout.positions(y_owned);
    owned_at_rebuild = Eigen::Map<const Vector>(y_owned, owned_layout.size());
    rebuilt_at = t;
    halo = std::make_unique<Halo>(comm, system.box(), x, owned_ids, 2.0 * range + skin);
    local_layout = StateLayout{system.dim(), owned_layout.particles + halo->ghosts()};
    for (Vector* w : {&y, &ydot, &v, &jv, &r, &z}) w->setZero(local_layout.size());
    local_ids = owned_ids;
    local_ids.insert(local_ids.end(), halo->ghost_ids().begin(), halo->ghost_ids().end());
    fill(y_owned, y);
    EnergyFlows flows;
    if (local) {
        flows = local->flows();
        earlier_rebuilds += local->neighbor_rebuilds();
        earlier_evaluations += local->model_evaluations();
    }
    mesotherm::agree_on_failure(comm, [&] {
        auto fresh = std::make_unique<Model>(local_system(y.data()), options, host_terms, local_ids);
        fresh->set_owned_particles(owned_layout.particles);
        if (schedule_interval) fresh->set_schedule_interval(schedule_interval->first, schedule_interval->second);
        fresh->reset_flows(t, y.data());
        if (keep_flows) fresh->restore_flows(flows);
        // The integrator may go on with the preconditioner it set up (its jok): the new local
        // model needs one too, for the same gamma, at the state it starts from.
        if (setup_part >= 0 && !global_amg) {
            fresh->preconditioner_setup(t, y.data(), setup_gamma, static_cast<RhsPart>(setup_part));
            setup_state = y;
            setup_time = t;
        }
        local = std::move(fresh);
    });
    solver_index.resize(std::size_t(local_layout.particles));
    for (int k = 0; k < local_layout.particles; ++k) {
        const int id = local_ids[std::size_t(k)];
        solver_index[std::size_t(k)] = first_particle[std::size_t(owner_of[id])] + index_at_owner[id];
    }
    x_at_halo = x;
    displacement_at_last_step = 0.0;
    ++halo_rebuilds;
    ++pattern_version;
}

double DistributedModel::Impl::global_displacement(const double* y_owned) const {
    const ConstMatrixMap x = owned_layout.positions(y_owned);
    double largest = 0.0;
    for (int p = 0; p < owned_layout.particles; ++p) largest = std::max(largest, (x.col(p) - x_at_halo.col(p)).norm());
    return max_over_ranks(comm, largest);
}

void DistributedModel::Impl::require_within_skin(const double* y_owned) const {
    const ConstMatrixMap x = owned_layout.positions(y_owned);
    const double limit = 0.5 * skin;
    for (int p = 0; p < owned_layout.particles; ++p) {
        const double squared = (x.col(p) - x_at_halo.col(p)).squaredNorm();
        if (!(squared <= limit * limit)) {
            ++refused;
            throw StepTooLarge(fmt::format("distributed model: the trial state moves particle {} by {:.6g}, beyond "
                                           "half the skin ({:.6g}) since the ghosts were chosen",
                                           owned_ids[p], std::sqrt(squared), limit));
        }
    }
}

DistributedModel::DistributedModel(const System& system, const ModelOptions& options, const Communicator& communicator)
    : impl_(std::make_unique<Impl>(system, options, communicator)) {
    Impl& m = *impl_;
    m.measure_range();
    // The owned part of the whole system's state; the local model then applies the held values.
    const StateLayout whole{system.dim(), system.size()};
    Vector given(whole.size());
    whole.positions(given.data()) = system.positions();
    whole.velocities(given.data()) = system.velocities();
    whole.temperatures(given.data()) = system.temperatures();
    const Vector y0 = local_part(given.data());
    m.rebuild(0.0, y0.data(), false);
    m.initial.resize(m.owned_layout.size());
    const Vector held = m.local->initial_state();
    copy_owned(m.local_layout, held.data(), m.owned_layout, m.initial.data());
    m.ghosts_after_cut = sum_over_ranks(m.comm, std::int64_t(m.halo->ghosts()));
}

DistributedModel::~DistributedModel() = default;

StateLayout DistributedModel::layout() const { return impl_->owned_layout; }
std::int64_t DistributedModel::global_size() const {
    return (2 * std::int64_t(impl_->system.dim()) + 1) * impl_->system.size();
}
const Communicator* DistributedModel::communicator() const { return impl_->handle.get(); }

void DistributedModel::rhs(double t, const double* y, double* ydot, RhsPart part) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    mesotherm::agree_on_failure(m.comm, [&] {
        m.require_within_skin(y);
        m.local->rhs(t, m.y.data(), m.ydot.data(), part);
        copy_owned(m.local_layout, m.ydot.data(), m.owned_layout, ydot);
        require_finite(m.owned_layout, ydot, m.owned_ids, "the right-hand side");
    });
}

void DistributedModel::jacobian(double, const double*, RhsPart, CsrMatrix&) {
    throw Error("the Jacobian matrix is not assembled across MPI processes: run with linear_solver = \"gmres\" "
                "(the default for a distributed run), not dense or klu");
}

void DistributedModel::jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    m.fill(v, m.v);
    mesotherm::agree_on_failure(m.comm, [&] {
        m.local->jacobian_times_vector(t, m.y.data(), m.v.data(), m.jv.data(), part);
        copy_owned(m.local_layout, m.jv.data(), m.owned_layout, jv);
        require_finite(m.owned_layout, jv, m.owned_ids, "the Jacobian-vector product");
    });
}

std::int64_t DistributedModel::pattern_version() const {
    return impl_->pattern_version * 1000003 + impl_->local->pattern_version();
}

void DistributedModel::Impl::factor_global() {
    if (!velocity_amg) {
        velocity_amg = make_distributed_amg_block_solver(comm, first_particle[std::size_t(rank)] * velocity_width,
                                                         options.amg_cycles);
        temperature_amg = make_distributed_amg_block_solver(comm, first_particle[std::size_t(rank)], options.amg_cycles);
    }
    velocity_amg->factor(velocity_rows, velocity_width);
    temperature_amg->factor(temperature_rows, 1);
}

void DistributedModel::preconditioner_setup(double t, const double* y, double gamma, RhsPart part) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    if (m.global_amg) {
        mesotherm::agree_on_failure(m.comm, [&] {
            m.setup_part = -1;
            const Model::PreconditionerBlocks blocks = m.local->assemble_preconditioner_blocks(t, m.y.data(), gamma, part);
            const std::int64_t n = m.system.size();
            m.velocity_width = blocks.velocity_width;
            global_rows(blocks.velocity, m.velocity_width, m.owned_layout.particles, m.solver_index,
                        n * m.velocity_width, m.velocity_rows, m.velocity_diagonal);
            global_rows(blocks.temperature, 1, m.owned_layout.particles, m.solver_index, n, m.temperature_rows,
                        m.temperature_diagonal);
            m.position_coupling = blocks.position_coupling;
            m.local->release_preconditioner_blocks();  // the owned rows are copied: one copy, not two
        });
        mesotherm::agree_on_failure(m.comm, [&] { m.factor_global(); });
        m.setup_gamma = gamma;
        m.setup_part = static_cast<int>(part);
        return;
    }
    mesotherm::agree_on_failure(m.comm, [&] {
        m.setup_part = -1;
        m.local->preconditioner_setup(t, m.y.data(), gamma, part);
        m.setup_state = m.y;
        m.setup_time = t;
        m.setup_gamma = gamma;
        m.setup_part = static_cast<int>(part);
    });
}

bool DistributedModel::preconditioner_rescale(double gamma, RhsPart part) {
    Impl& m = *impl_;
    // setup_part is the same on every rank: setups and ghost rebuilds are collective.
    if (m.setup_part != static_cast<int>(part)) return false;
    if (m.global_amg) {
        // I - gamma J becomes I - gamma' J: every entry times r = gamma'/gamma, plus 1 - r on the diagonal.
        const double ratio = gamma / m.setup_gamma;
        for (auto [rows, diagonal] : {std::pair{&m.velocity_rows, &m.velocity_diagonal},
                                      std::pair{&m.temperature_rows, &m.temperature_diagonal}}) {
            for (double& value : rows->values) value *= ratio;
            for (std::int64_t slot : *diagonal) rows->values[std::size_t(slot)] += 1.0 - ratio;
        }
        m.setup_part = -1;
        mesotherm::agree_on_failure(m.comm, [&] { m.factor_global(); });
        m.position_coupling = m.position_coupling != 0.0 ? gamma : 0.0;
        m.setup_gamma = gamma;
        m.setup_part = static_cast<int>(part);
        return true;
    }
    mesotherm::agree_on_failure(m.comm, [&] {
        // A local neighbour rebuild since the setup: set up afresh from the same data (jok allows it).
        if (!m.local->preconditioner_rescale(gamma, part))
            m.local->preconditioner_setup(m.setup_time, m.setup_state.data(), gamma, part);
        m.setup_gamma = gamma;
    });
    return true;
}

void DistributedModel::preconditioner_solve(const double* r, double* z) {
    Impl& m = *impl_;
    if (m.global_amg) {
        // Owned rows only: the blocks span the processes, so no ghosts are needed.
        const StateLayout& L = m.owned_layout;
        require_invariant(m.setup_part >= 0, "distributed model: preconditioner_solve before any setup");
        mesotherm::agree_on_failure(m.comm, [&] {
            if (m.velocity_width == 1)
                solve_by_component(*m.velocity_amg, L.dim, L.particles, r + L.offset(Block::Velocity),
                                   z + L.offset(Block::Velocity), m.component_scratch);
            else
                m.velocity_amg->solve(r + L.offset(Block::Velocity), z + L.offset(Block::Velocity));
            m.temperature_amg->solve(r + L.offset(Block::Temperature), z + L.offset(Block::Temperature));
            const std::int64_t nv = L.block_size(Block::Velocity);
            for (std::int64_t k = 0; k < nv; ++k)
                z[L.offset(Block::Position) + k] = r[L.offset(Block::Position) + k] + m.position_coupling * z[L.offset(Block::Velocity) + k];
            require_finite(L, z, m.owned_ids, "the preconditioner solve");
        });
        return;
    }
    m.fill(r, m.r);
    mesotherm::agree_on_failure(m.comm, [&] {
        require_invariant(m.setup_part >= 0, "distributed model: preconditioner_solve before any setup");
        m.local->preconditioner_solve(m.r.data(), m.z.data());
        copy_owned(m.local_layout, m.z.data(), m.owned_layout, z);
        require_finite(m.owned_layout, z, m.owned_ids, "the preconditioner solve");
    });
}

void DistributedModel::step_accepted(double t, const double* y) {
    Impl& m = *impl_;
    m.accepted_time = t;
    m.accepted_owned.assign(y, y + m.owned_layout.size());
    m.fill(y, m.y);
    mesotherm::agree_on_failure(m.comm, [&] { m.local->step_accepted(t, m.y.data()); });  // flows through t
    // The ghost set follows the rule of the neighbour list: renew it when the next step, moving
    // as far as the last one did (twice, for margin), could carry a particle past half the skin.
    const double moved = m.global_displacement(y);
    const double last_step = std::max(0.0, moved - m.displacement_at_last_step);
    if (moved + 2.0 * last_step > 0.5 * m.skin) {
        m.rebuild(t, y, true);
    } else {
        m.displacement_at_last_step = moved;
    }
}

double DistributedModel::energy(double t, const double* y) { return energy_parts(y, t).total(); }

std::int64_t DistributedModel::neighbor_rebuilds() const {
    return impl_->earlier_rebuilds + impl_->local->neighbor_rebuilds() + impl_->halo_rebuilds;
}

std::int64_t DistributedModel::refused_states() const { return impl_->refused; }

std::int64_t DistributedModel::model_evaluations() const {
    return impl_->earlier_evaluations + impl_->local->model_evaluations();
}

bool DistributedModel::conservative_dynamics() const { return impl_->local->conservative_dynamics(); }

const System& DistributedModel::system() const { return impl_->system; }
const std::vector<int>& DistributedModel::owned_ids() const { return impl_->owned_ids; }
int DistributedModel::owned() const { return impl_->owned_layout.particles; }
int DistributedModel::ghosts() const { return impl_->halo->ghosts(); }
std::int64_t DistributedModel::halo_rebuilds() const { return impl_->halo_rebuilds; }
std::int64_t DistributedModel::halo_exchanges() const { return impl_->exchanges; }
std::int64_t DistributedModel::halo_values_sent() const { return impl_->halo->values_sent_per_exchange(impl_->system.dim()); }

Vector DistributedModel::initial_state() const { return impl_->initial; }

Vector DistributedModel::local_part(const double* global) const {
    const Impl& m = *impl_;
    const StateLayout whole{m.system.dim(), m.system.size()};
    Vector part(m.owned_layout.size());
    for (int k = 0; k < m.owned_layout.particles; ++k) {
        const int id = m.owned_ids[k];
        for (int a = 0; a < whole.dim; ++a) {
            part[m.owned_layout.index(Block::Position, k, a)] = global[whole.index(Block::Position, id, a)];
            part[m.owned_layout.index(Block::Velocity, k, a)] = global[whole.index(Block::Velocity, id, a)];
        }
        part[m.owned_layout.index(Block::Temperature, k)] = global[whole.index(Block::Temperature, id)];
    }
    return part;
}

Matrix DistributedModel::gather_columns(const Matrix& local) const {
    const Impl& m = *impl_;
    require_invariant(local.cols() == m.owned_layout.particles, "gather_columns: one column per owned particle");
    const int rows = static_cast<int>(local.rows());
    const std::vector<double> values = gather_to_root(m.comm, std::vector<double>(local.data(), local.data() + local.size()));
    const std::vector<int> ids = gather_to_root(m.comm, m.owned_ids);
    if (m.rank != 0) return {};
    Matrix whole(rows, m.system.size());
    for (std::size_t k = 0; k < ids.size(); ++k)
        for (int c = 0; c < rows; ++c) whole(c, ids[k]) = values[k * rows + c];
    return whole;
}

Vector DistributedModel::gather(const double* y) const {
    const Impl& m = *impl_;
    const int dim = m.owned_layout.dim;
    Matrix columns(2 * dim + 1, m.owned_layout.particles);
    columns.topRows(dim) = m.owned_layout.positions(y);
    columns.middleRows(dim, dim) = m.owned_layout.velocities(y);
    columns.bottomRows(1) = m.owned_layout.temperatures(y).transpose();
    const Matrix whole = gather_columns(columns);
    if (m.rank != 0) return {};
    const StateLayout layout{dim, m.system.size()};
    Vector state(layout.size());
    layout.positions(state.data()) = whole.topRows(dim);
    layout.velocities(state.data()) = whole.middleRows(dim, dim);
    layout.temperatures(state.data()) = whole.bottomRows(1).transpose();
    return state;
}

void DistributedModel::prepare_state(const double* y) { impl_->rebuild(0.0, y, true); }

EnergyParts DistributedModel::energy_parts(const double* y, double t) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    EnergyParts parts;
    mesotherm::agree_on_failure(m.comm, [&] { parts = m.local->energy_parts(m.y.data(), t); });
    double sums[4] = {parts.kinetic, parts.potential, parts.thermal, parts.dissipation_rate};
    sum_over_ranks(m.comm, sums, 4);
    return {sums[0], sums[1], sums[2], sums[3]};
}

EnergyFlows DistributedModel::flows() const {
    const EnergyFlows& f = impl_->local->flows();
    double sums[5] = {f.dissipated, f.reservoir_heat, f.prescribed_work, f.external_work, f.closure_defect};
    sum_over_ranks(impl_->comm, sums, 5);
    EnergyFlows total;
    total.dissipated = sums[0];
    total.reservoir_heat = sums[1];
    total.prescribed_work = sums[2];
    total.external_work = sums[3];
    total.closure_defect = sums[4];
    return total;
}

void DistributedModel::reset_flows(double t, const double* y) {
    Impl& m = *impl_;
    m.rebuild(t, y, false);  // a (re)start may jump anywhere: ghosts and lists for y itself
}

void DistributedModel::restore_flows(const EnergyFlows& flows) {
    // The totals live on rank 0; the others add only what they accumulate from now on.
    impl_->local->restore_flows(impl_->rank == 0 ? flows : EnergyFlows{});
}

ParticleFields DistributedModel::particle_fields(const double* y, double t) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    ParticleFields local;
    mesotherm::agree_on_failure(m.comm, [&] { local = m.local->particle_fields(m.y.data(), t); });
    const int n = m.owned_layout.particles;
    ParticleFields whole;
    for (const ParticleFieldInfo& info : particle_field_catalog()) {
        const Matrix column = (local.*info.member).head(n).transpose();
        const Matrix gathered = gather_columns(column);
        if (m.rank == 0) whole.*info.member = gathered.row(0).transpose();
    }
    return whole;
}

Matrix DistributedModel::total_forces(const double* y, double t) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    Matrix local;
    mesotherm::agree_on_failure(m.comm, [&] { local = m.local->total_forces(m.y.data(), t); });
    return gather_columns(local.leftCols(m.owned_layout.particles));
}

ParticleLoads DistributedModel::local_loads(const double* y, double t) {
    Impl& m = *impl_;
    m.fill(y, m.y);
    ParticleLoads loads;
    mesotherm::agree_on_failure(m.comm, [&] { loads = m.local->local_loads(m.y.data(), t); });
    return loads;  // the local model owns exactly this process's particles
}

ParticleLoads DistributedModel::accepted_loads() {
    Impl& m = *impl_;
    require(m.accepted_owned.size() == std::size_t(m.owned_layout.size()),
            "distributed model: accepted_loads before the first accepted step");
    const std::vector<double> state = m.accepted_owned;
    return local_loads(state.data(), m.accepted_time);  // the local model's last evaluation, unless the ghosts changed
}

void DistributedModel::sum_over_processes(double* values, int count) const {
    sum_over_ranks(impl_->comm, values, count);
}

const ModelOptions& DistributedModel::options() const { return impl_->options; }
const std::vector<int>& DistributedModel::particle_ids() const { return impl_->owned_ids; }

void DistributedModel::add_term(const TermFactory& factory) {
    Impl& m = *impl_;
    require(static_cast<bool>(factory), "add_term needs a term factory");
    m.host_terms.push_back(factory);
    m.measure_range();
    // The local model again, with the term and ghosts for its range, at the state it serves.
    const Vector owned = m.owned_at_rebuild;
    m.rebuild(m.rebuilt_at, owned.data(), true);
}

void DistributedModel::add_term(std::unique_ptr<Term>) {
    throw Error("add_term: a distributed model rebuilds its local models as ghosts change and particles migrate, "
                "so a term object cannot serve them; give a TermFactory (a function of TermContext) instead");
}

void DistributedModel::set_stop_flag(const std::atomic<bool>*) {}

void DistributedModel::set_schedule_interval(double from, double to) {
    impl_->schedule_interval = {from, to};
    impl_->local->set_schedule_interval(from, to);
}

bool DistributedModel::any_process(bool value) const { return !all_ranks(impl_->comm, !value); }

int DistributedModel::largest_on_any_process(int value) const {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_MAX, impl_->comm);
    return value;
}

void DistributedModel::on_root(const std::function<void()>& body) const {
    mesotherm::agree_on_failure(impl_->comm, [&] {
        if (impl_->rank == 0) body();
    });
}

void DistributedModel::agree_on_failure(const std::function<void()>& body) const {
    mesotherm::agree_on_failure(impl_->comm, body);
}

std::int64_t DistributedModel::ghosts_at_cut() const { return impl_->ghosts_after_cut; }
std::int64_t DistributedModel::rebalances() const { return impl_->rebalance_count; }

bool DistributedModel::rebalance_due(const double*) {
    const Impl& m = *impl_;
    if (m.options.rebalance_ghost_growth <= 0.0) return false;
    const std::int64_t ghosts_now = sum_over_ranks(m.comm, std::int64_t(m.halo->ghosts()));
    return double(ghosts_now) > m.options.rebalance_ghost_growth * double(std::max<std::int64_t>(m.ghosts_after_cut, 1));
}

Vector DistributedModel::rebalance(double t, const double* y) {
    Impl& m = *impl_;
    const EnergyFlows carried = flows();
    Vector whole = gather(y);
    whole.resize(std::int64_t(2 * m.system.dim() + 1) * m.system.size());
    broadcast_from_root(m.comm, whole.data(), whole.size());
    const StateLayout layout{m.system.dim(), m.system.size()};
    m.cut(layout.positions(whole.data()));
    const Vector part = local_part(whole.data());
    m.rebuild(t, part.data(), false);
    m.accepted_owned.assign(part.data(), part.data() + part.size());  // the same state, cut anew
    m.local->restore_flows(m.rank == 0 ? carried : EnergyFlows{});
    m.ghosts_after_cut = sum_over_ranks(m.comm, std::int64_t(m.halo->ghosts()));
    ++m.rebalance_count;
    return part;
}

}  // namespace mesotherm
