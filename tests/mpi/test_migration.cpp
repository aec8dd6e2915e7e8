// One model for any number of processes (ctest mpi.migration_np2, mpi.migration_np3): a host's
// term built from a factory runs under MPI and gives the serial answer, and particles of a
// flowing case migrate between processes so that the ghosts stay bounded, with a result that
// does not depend on when (or whether) they migrated, to the solver tolerance.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "linear/open_mpi_leak_hooks.hpp"  // this program is an MPI program
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/parallel/distributed_model.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

const std::string case_2d = std::string(MESOTHERM_SOURCE_DIR) + "/tests/mpi/hot-floor.toml";

/// A host's term: every particle tied by a spring to where it started, its anchor found by
/// particle id (so a model of any part of the system, ghosts included, gets the same anchors).
/// The energy sums over the owned particles only, as TermState asks of scalar outputs.
class AnchorSpring final : public Term {
public:
    AnchorSpring(Matrix anchors, double stiffness) : anchors_(std::move(anchors)), stiffness_(stiffness) {}
    const char* name() const override { return "anchor spring"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState& state, TermOutputs& out) override {
        out.force.noalias() -= stiffness_ * (state.x - anchors_);
        out.potential_energy += 0.5 * stiffness_ * (state.x - anchors_).leftCols(state.owned).squaredNorm();
    }
    void add_jacobian(const TermState& state, JacobianSink& sink) override {
        const double block[4] = {-stiffness_, 0, 0, -stiffness_};
        for (int i = 0; i < state.x.cols(); ++i) sink.add(Output::Force, Block::Position, i, i, block);
    }
    void apply_jacobian(const TermState&, const TermDirection& direction, TermOutputs& d) override {
        d.force.noalias() -= stiffness_ * direction.dx;
    }

private:
    Matrix anchors_;
    double stiffness_;
};

TermFactory anchor_springs(const System& whole, double stiffness) {
    const Matrix start = whole.positions();
    return [start, stiffness](const TermContext& context) -> std::unique_ptr<Term> {
        Matrix anchors(start.rows(), context.system.size());
        for (int k = 0; k < context.system.size(); ++k) anchors.col(k) = start.col(context.particle_ids[k]);
        return std::make_unique<AnchorSpring>(std::move(anchors), stiffness);
    };
}

/// Root-mean-square difference of positions and temperatures of two whole states, each
/// relative to the reference's spread.
std::pair<double, double> relative_differences(const StateLayout& layout, const Vector& a, const Vector& reference) {
    const Matrix dx = layout.positions(a.data()) - layout.positions(reference.data());
    const Vector dT = layout.temperatures(a.data()) - layout.temperatures(reference.data());
    const Matrix x = layout.positions(reference.data());
    const Vector T = layout.temperatures(reference.data());
    const double x_spread = (x.rowwise().maxCoeff() - x.rowwise().minCoeff()).maxCoeff();
    return {std::sqrt(dx.squaredNorm() / double(dx.cols())) / x_spread,
            std::sqrt(dT.squaredNorm() / double(dT.size())) / (T.maxCoeff() - T.minCoeff())};
}

IntegratorOptions distributed_options(const Case& c) {
    IntegratorOptions options = c.integrator;
    options.linear_solver = LinearSolver::Gmres;
    return options;
}

TEST(HostTerm, AFactorysTermRunsUnderMpiAndGivesTheSerialAnswer) {
    const Case c = load_case(case_2d);
    const System system = build_system(c);
    const Communicator comm(MPI_COMM_WORLD);
    Simulation serial(system, c.model, c.integrator);
    Simulation parallel(system, c.model, distributed_options(c), 0.0, &comm);
    ASSERT_GT(parallel.processes(), 1);
    const EnergyParts before = parallel.energy();
    serial.model().add_term(anchor_springs(system, 0.5));
    parallel.model().add_term(anchor_springs(system, 0.5));
    // A term object cannot follow a distributed model's rebuilds: refused by name.
    try {
        parallel.model().add_term(std::make_unique<AnchorSpring>(system.positions(), 0.5));
        ADD_FAILURE() << "a term object was accepted by a distributed model";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("TermFactory"), std::string::npos) << e.what();
    }
    // At the start every spring is relaxed: the energy is unchanged, and equal on every process count.
    EXPECT_NEAR(parallel.energy().potential, before.potential, 1e-12 * std::abs(before.potential));
    serial.advance_to(1.0);
    parallel.advance_to(1.0);
    const EnergyParts a = serial.energy(), b = parallel.energy();
    EXPECT_NEAR(b.potential, a.potential, 1e-6 * std::abs(a.potential));
    const Vector whole = parallel.gathered_state();
    if (!parallel.is_root()) return;
    const StateLayout layout = serial.layout();
    const Vector reference = Eigen::Map<const Vector>(serial.state(), layout.size());
    const auto [dx, dT] = relative_differences(layout, whole, reference);
    EXPECT_LT(dx, 1e-6);
    EXPECT_LT(dT, 1e-6);
    // The springs acted: without them the run ends elsewhere.
    Simulation free(system, c.model, c.integrator);
    free.advance_to(1.0);
    const Vector unsprung = Eigen::Map<const Vector>(free.state(), layout.size());
    EXPECT_GT(relative_differences(layout, unsprung, reference).first, 100.0 * std::max(dx, 1e-12));
}

/// The hot-floor slab made long along x and pushed hard on top: its upper rows flow along x
/// across the cut between the processes, which spreads every domain's particles.
Case flowing_slab_case() {
    Case c = load_case(case_2d);
    c.system.lattice.cells = {48, 4, 1};
    c.model.dissipation.eta = c.model.dissipation.zeta = 1.0;
    // A liquid at every temperature (the many-body term alone: no shear modulus), so it flows.
    c.model.potential.mixing = MixingMode::Constant;
    c.model.potential.alpha = 0.0;
    for (GroupCondition& g : c.model.conditions)
        if (g.group == "push") g.force[0] = 1.0;
    c.run.t_end = 10.0;
    return c;
}

struct FlowingSlab {
    Case c = flowing_slab_case();
    System system = build_system(c);
};

/// Ghosts over every process now.
std::int64_t total_ghosts(Simulation& simulation) {
    auto& model = dynamic_cast<DistributedModel&>(simulation.model());
    std::int64_t ghosts = model.ghosts();
    MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    return ghosts;
}

struct FlowRecord {
    Vector final_state;               // whole, on the root
    std::int64_t ghosts_at_start = 0;
    std::int64_t most_ghosts = 0;     // after any accepted step
    double mean_ghosts = 0.0;         // over the accepted steps
    std::int64_t rebalances = 0;
    bool within_growth = true;        // after every advance: ghosts <= growth x their count at the last cut
};

FlowRecord run_flow(const FlowingSlab& slab, double ghost_growth) {
    const Communicator comm(MPI_COMM_WORLD);
    ModelOptions options = slab.c.model;
    options.rebalance_ghost_growth = ghost_growth;
    Simulation simulation(slab.system, options, distributed_options(slab.c), 0.0, &comm);
    FlowRecord record;
    record.ghosts_at_start = total_ghosts(simulation);
    // After every accepted step (collective, like the steps): the ghosts a cut has not yet undone.
    std::int64_t steps = 0;
    simulation.set_step_check([&](double, const double*) {
        const std::int64_t ghosts = total_ghosts(simulation);
        record.most_ghosts = std::max(record.most_ghosts, ghosts);
        record.mean_ghosts += double(ghosts);
        ++steps;
    });
    const int advances = 40;  // a run checks at each progress point: 4 per frame
    for (int k = 1; k <= advances; ++k) {
        simulation.advance_to(slab.c.run.t_end * k / advances);
        const auto& model = dynamic_cast<const DistributedModel&>(simulation.model());
        if (ghost_growth > 0.0 && double(total_ghosts(simulation)) > ghost_growth * double(model.ghosts_at_cut()))
            record.within_growth = false;
    }
    record.mean_ghosts /= double(std::max<std::int64_t>(steps, 1));
    record.rebalances = simulation.rebalances();
    record.final_state = simulation.gathered_state();
    return record;
}

TEST(Migration, AFlowingCaseKeepsItsGhostsBoundedAndItsAnswer) {
    const FlowingSlab slab;
    const FlowRecord fixed = run_flow(slab, 0.0);       // particles never change owner
    const FlowRecord migrating = run_flow(slab, 1.2);
    const FlowRecord seldom = run_flow(slab, 2.2);      // migrates less often, at other times
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
        std::printf("ghosts at the start %lld; most (mean) over the steps: fixed owners %lld (%.0f); growth 1.2: "
                    "%lld (%.0f), %lld re-cuts; growth 2.2: %lld (%.0f), %lld re-cuts\n",
                    (long long)fixed.ghosts_at_start, (long long)fixed.most_ghosts, fixed.mean_ghosts,
                    (long long)migrating.most_ghosts, migrating.mean_ghosts, (long long)migrating.rebalances,
                    (long long)seldom.most_ghosts, seldom.mean_ghosts, (long long)seldom.rebalances);
    EXPECT_EQ(fixed.rebalances, 0);
    EXPECT_GT(migrating.rebalances, seldom.rebalances);
    EXPECT_GT(seldom.rebalances, 0);
    // Fixed owners: the flow spreads the domains and the ghosts grow. Migrating: after every
    // advance the ghosts are within the growth factor of their count at the last cut (between
    // advances they may jump by what one interval spreads: a particle carried across the
    // periodic boundary widens its owner's bounding box at once).
    EXPECT_GT(double(fixed.most_ghosts), 2.0 * double(fixed.ghosts_at_start));
    EXPECT_TRUE(migrating.within_growth);
    EXPECT_TRUE(seldom.within_growth);
    EXPECT_LT(migrating.mean_ghosts, 0.75 * fixed.mean_ghosts);
    EXPECT_LT(migrating.mean_ghosts, 1.5 * double(migrating.ghosts_at_start));
    if (rank != 0) return;
    // Each re-cut starts the integrator afresh (order 1, a new step history): the answers agree
    // to the integration error at rtol = 1e-9, not to the bit.
    const StateLayout layout{slab.system.dim(), slab.system.size()};
    for (const FlowRecord* run : {&migrating, &seldom}) {
        const auto [dx, dT] = relative_differences(layout, run->final_state, fixed.final_state);
        EXPECT_LT(dx, 1e-6);
        EXPECT_LT(dT, 1e-6);
    }
}

}  // namespace
}  // namespace mesotherm

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    ::testing::InitGoogleTest(&argc, argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) {  // one report, from rank 0 (every rank's failures still count below)
        ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
    }
    int failed = RUN_ALL_TESTS();
    MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return failed;
}
