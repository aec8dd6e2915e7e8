// The distributed model against the serial one, run under mpirun -np 2 and -np 3 (ctest
// mpi.library_np2, mpi.library_np3). Every process builds the serial model of the whole system
// as the reference; the distributed model's rows for its own particles must be the serial
// rows of those particles.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <random>
#include <string>

#include "linear/open_mpi_leak_hooks.hpp"  // this program is an MPI program
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/parallel/distributed_model.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

const std::string case_2d = std::string(MESOTHERM_SOURCE_DIR) + "/tests/mpi/hot-floor.toml";
const std::string case_3d = std::string(MESOTHERM_SOURCE_DIR) + "/tests/mpi/hot-floor-3d.toml";

Communicator world() { return Communicator(MPI_COMM_WORLD); }

/// The hot-floor case with its particles stirred: random velocities and temperatures, so that
/// every term (dissipation, heating, conduction, mixing) is active at the evaluated state.
struct StirredCase {
    Case c;
    System system;
    Vector y;  // whole state, particle-id order (held values applied)

    explicit StirredCase(const std::string& path = case_2d) : c(load_case(path)), system(build_system(c)) {
        // Temperatures on both sides of the melting point: the paper closure keeps the
        // capacity c_i positive where the mixing's dE/dT is steep.
        c.model.heat.closure = HeatClosure::Paper;
        std::mt19937 random(7);  // the same on every process
        std::normal_distribution<double> velocity(0.0, 0.3);
        std::uniform_real_distribution<double> temperature(0.2, 0.8);
        for (int i = 0; i < system.size(); ++i) {
            for (int a = 0; a < system.dim(); ++a) system.velocities()(a, i) = velocity(random);
            system.temperatures()[i] = temperature(random);
        }
        y = Model(system, c.model).initial_state();
    }
};

/// Compares rows of the distributed problem's output (owned particles) with the serial rows.
double largest_row_difference(const DistributedModel& dm, const double* owned_rows, const Vector& whole_rows) {
    const StateLayout local = dm.layout();
    const StateLayout whole{local.dim, dm.system().size()};
    double largest = 0.0;
    for (int k = 0; k < local.particles; ++k) {
        const int id = dm.owned_ids()[k];
        for (Block b : {Block::Position, Block::Velocity, Block::Temperature}) {
            const int components = b == Block::Temperature ? 1 : local.dim;
            for (int a = 0; a < components; ++a)
                largest = std::max(largest, std::abs(owned_rows[local.index(b, k, a)] - whole_rows[whole.index(b, id, a)]));
        }
    }
    double everywhere = largest;
    MPI_Allreduce(MPI_IN_PLACE, &everywhere, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return everywhere;
}

TEST(DistributedModel, EveryParticleIsOwnedOnceAndCountsAreBalanced) {
    StirredCase s;
    DistributedModel dm(s.system, s.c.model, world());
    int owned = dm.owned(), size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int fewest = owned, most = owned, total = owned;
    MPI_Allreduce(MPI_IN_PLACE, &fewest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &most, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(total, s.system.size());
    EXPECT_LE(most - fewest, 2);
    EXPECT_TRUE(std::is_sorted(dm.owned_ids().begin(), dm.owned_ids().end()));
    EXPECT_GT(dm.ghosts(), 0);
    EXPECT_LT(dm.ghosts() + dm.owned(), s.system.size() + 1);
    // The gathered state is the whole state, in id order.
    const Vector local = dm.local_part(s.y.data());
    const Vector gathered = dm.gather(local.data());
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0) {
        ASSERT_EQ(gathered.size(), s.y.size());
        EXPECT_EQ((gathered - s.y).cwiseAbs().maxCoeff(), 0.0);
    } else {
        EXPECT_EQ(gathered.size(), 0);
    }
}

TEST(DistributedModel, RightHandSideRowsAreTheSerialRowsOfEveryPart) {
    StirredCase s;
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    const Vector local = dm.local_part(s.y.data());
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        Vector whole(s.y.size()), mine(local.size());
        serial.rhs(0.0, s.y.data(), whole.data(), part);
        dm.rhs(0.0, local.data(), mine.data(), part);
        EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-12 * whole.cwiseAbs().maxCoeff())
            << "part " << static_cast<int>(part);
    }
}

TEST(DistributedModel, In3DTheRowsAreTheSerialRowsToo) {
    StirredCase s(case_3d);
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    EXPECT_EQ(dm.layout().dim, 3);
    const Vector local = dm.local_part(s.y.data());
    Vector whole(s.y.size()), mine(local.size());
    serial.rhs(0.0, s.y.data(), whole.data(), RhsPart::Full);
    dm.rhs(0.0, local.data(), mine.data(), RhsPart::Full);
    EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-12 * whole.cwiseAbs().maxCoeff());
    const EnergyParts a = serial.energy_parts(s.y.data()), b = dm.energy_parts(local.data());
    EXPECT_NEAR(b.potential, a.potential, 1e-12 * std::abs(a.potential));
    EXPECT_NEAR(b.dissipation_rate, a.dissipation_rate, 1e-12 * std::abs(a.dissipation_rate));
}

TEST(DistributedModel, LoadsAndWallsGiveTheSerialRowsAndFlows) {
    // The floor slides along x on a ramp (held on x only, pressed down on y), the push force
    // follows a table, gravity acts and a moving harmonic wall presses on the top rows: the
    // holds reach each process's model through the conditions, the loads and the wall through
    // their term factories.
    StirredCase s;
    GroupCondition& floor = s.c.model.conditions[0];
    floor.hold_axes = {{true, false, false}};
    floor.velocity_schedule = VectorTimeFunction::ramp(Vec3::Zero(), Vec3(0.3, 0.0, 0.0), 2.0);
    floor.force = Vec3(0.0, -0.4, 0.0);
    floor.temperature_schedule = TimeFunction::ramp(0.5, 0.9, 2.0);
    s.c.model.conditions[1].force_schedule = VectorTimeFunction{{0.0, 1.0}, {Vec3::Zero(), Vec3(0.2, -0.1, 0.0)}};
    s.c.model.gravity = Vec3(0.0, -0.05, 0.0);
    WallParams lid;
    lid.potential = WallPotential::Harmonic;
    lid.point = Vec3(0.0, s.system.positions().row(1).maxCoeff() + 0.3, 0.0);
    lid.normal = Vec3(0.0, -1.0, 0.0);
    lid.velocity = Vec3(0.0, -0.1, 0.0);
    lid.cutoff = 1.0;
    s.c.model.walls = {lid};
    const double t = 0.8;
    Vector y = s.y;
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    const Vector local = dm.local_part(y.data());
    Vector whole(y.size()), mine(local.size());
    serial.rhs(t, y.data(), whole.data(), RhsPart::Full);
    dm.rhs(t, local.data(), mine.data(), RhsPart::Full);
    EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-12 * whole.cwiseAbs().maxCoeff());
    const EnergyParts a = serial.energy_parts(y.data(), t), b = dm.energy_parts(local.data(), t);
    EXPECT_NEAR(b.potential, a.potential, 1e-12 * std::abs(a.potential));
    serial.reset_flows(t, y.data());
    serial.step_accepted(t + 1e-3, y.data());
    dm.reset_flows(t, local.data());
    dm.step_accepted(t + 1e-3, local.data());
    const EnergyFlows fa = serial.flows(), fb = dm.flows();
    EXPECT_GT(std::abs(fa.external_work), 0.0);
    EXPECT_NEAR(fb.external_work, fa.external_work, 1e-12 * std::abs(fa.external_work) + 1e-300);
    EXPECT_NEAR(fb.prescribed_work, fa.prescribed_work, 1e-12 * std::abs(fa.prescribed_work) + 1e-300);
    EXPECT_NEAR(fb.reservoir_heat, fa.reservoir_heat, 1e-12 * std::abs(fa.reservoir_heat) + 1e-300);
}

TEST(DistributedModel, MaterialsGiveTheSerialRows) {
    // The left half is of a material of its own: each process's model finds it through the
    // group, ghosts included (a bond across the cut conducts at its two particles' mean).
    StirredCase s;
    std::vector<int> left;
    const double middle = 0.5 * (s.system.box().lo[0] + s.system.box().hi[0]);
    for (int i = 0; i < s.system.size(); ++i)
        if (s.system.positions()(0, i) < middle) left.push_back(i);
    s.system.add_group("left", left);
    Material m = s.c.model.default_material();
    m.name = "left";
    m.Tm += 0.1;
    m.eta *= 3.0;
    m.capacity *= 2.0;
    m.conductivity = 2.0 * m.conductivity + 0.5;
    s.c.model.materials = {{"left", m}};
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    const Vector local = dm.local_part(s.y.data());
    Vector whole(s.y.size()), mine(local.size());
    serial.rhs(0.0, s.y.data(), whole.data(), RhsPart::Full);
    dm.rhs(0.0, local.data(), mine.data(), RhsPart::Full);
    EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-12 * whole.cwiseAbs().maxCoeff());
}

TEST(DistributedModel, AShapeWallGivesTheSerialRowsAndFlows) {
    // A harmonic disc indenter, moving down, presses on the top rows (every process's model
    // has the wall through its term factory, the shape folded into the same box).
    StirredCase s;
    const Matrix& x = s.system.positions();
    const Box& box = s.system.box();
    WallParams indenter;
    indenter.potential = WallPotential::Harmonic;
    indenter.shape = Shape::ball(2, Vec3(0.5 * (box.lo[0] + box.hi[0]), x.row(1).maxCoeff() + 1.7, 0.0), 1.5);
    indenter.side = WallSide::Outside;
    indenter.velocity = Vec3(0.0, -0.1, 0.0);
    indenter.cutoff = 1.0;
    s.c.model.walls = {indenter};
    const double t = 0.8;
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    const Vector local = dm.local_part(s.y.data());
    Vector whole(s.y.size()), mine(local.size());
    serial.rhs(t, s.y.data(), whole.data(), RhsPart::Full);
    dm.rhs(t, local.data(), mine.data(), RhsPart::Full);
    EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-12 * whole.cwiseAbs().maxCoeff());
    const EnergyParts a = serial.energy_parts(s.y.data(), t), b = dm.energy_parts(local.data(), t);
    EXPECT_NEAR(b.potential, a.potential, 1e-12 * std::abs(a.potential));
    serial.reset_flows(t, s.y.data());
    serial.step_accepted(t + 1e-3, s.y.data());
    dm.reset_flows(t, local.data());
    dm.step_accepted(t + 1e-3, local.data());
    EXPECT_GT(std::abs(serial.flows().external_work), 0.0);
    EXPECT_NEAR(dm.flows().external_work, serial.flows().external_work,
                1e-12 * std::abs(serial.flows().external_work) + 1e-300);
}

TEST(DistributedModel, JacobianVectorProductRowsAreTheSerialRows) {
    StirredCase s;
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    std::mt19937 random(11);
    std::normal_distribution<double> normal(0.0, 1.0);
    Vector direction(s.y.size());
    for (double& d : direction) d = normal(random);
    const Vector local = dm.local_part(s.y.data()), local_direction = dm.local_part(direction.data());
    for (RhsPart part : {RhsPart::Full, RhsPart::Implicit}) {
        Vector whole(s.y.size()), mine(local.size());
        serial.jacobian_times_vector(0.0, s.y.data(), direction.data(), whole.data(), part);
        dm.jacobian_times_vector(0.0, local.data(), local_direction.data(), mine.data(), part);
        EXPECT_LT(largest_row_difference(dm, mine.data(), whole), 1e-11 * whole.cwiseAbs().maxCoeff());
    }
}

TEST(DistributedModel, EnergiesAndFieldsAreTheSerialOnes) {
    StirredCase s;
    Model serial(s.system, s.c.model);
    DistributedModel dm(s.system, s.c.model, world());
    const Vector local = dm.local_part(s.y.data());
    const EnergyParts a = serial.energy_parts(s.y.data()), b = dm.energy_parts(local.data());
    EXPECT_NEAR(b.kinetic, a.kinetic, 1e-12 * std::abs(a.kinetic));
    EXPECT_NEAR(b.potential, a.potential, 1e-12 * std::abs(a.potential));
    EXPECT_NEAR(b.thermal, a.thermal, 1e-12 * std::abs(a.thermal));
    EXPECT_NEAR(b.dissipation_rate, a.dissipation_rate, 1e-12 * std::abs(a.dissipation_rate));
    EXPECT_GT(a.dissipation_rate, 0.0);
    const ParticleFields fa = serial.particle_fields(s.y.data()), fb = dm.particle_fields(local.data());
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0) {
        for (const ParticleFieldInfo& info : particle_field_catalog()) {
            const Vector& x = fa.*info.member;
            const Vector& y = fb.*info.member;
            ASSERT_EQ(x.size(), y.size()) << info.name;
            EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, x.cwiseAbs().maxCoeff())) << info.name;
        }
    }
}

TEST(DistributedModel, AFailureOnOneProcessIsTheSameFailureOnAll) {
    StirredCase s;
    DistributedModel dm(s.system, s.c.model, world());
    Vector local = dm.local_part(s.y.data());
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    // Rank 0 alone moves a particle beyond half the skin: every process must refuse the state.
    if (rank == 0) local[0] += 10.0;
    Vector out(local.size());
    try {
        dm.rhs(0.0, local.data(), out.data(), RhsPart::Full);
        ADD_FAILURE() << "the state was not refused";
    } catch (const StepTooLarge& error) {
        EXPECT_NE(std::string(error.what()).find("half the skin"), std::string::npos) << error.what();
    }
}

TEST(DistributedSimulation, DirectLinearSolversAreRefusedByName) {
    StirredCase s;
    IntegratorOptions options = s.c.integrator;
    options.linear_solver = LinearSolver::Klu;
    const Communicator comm = world();
    try {
        Simulation sim(s.system, s.c.model, options, 0.0, &comm);
        ADD_FAILURE() << "klu was accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("gmres"), std::string::npos) << error.what();
    }
}

TEST(DistributedModel, RigidGroupsAreRefusedOnMoreThanOneProcess) {
    // A rigid body's acceleration sums over all its members, which the local models do not.
    StirredCase s;
    GroupCondition piston;
    piston.group = "floor";
    piston.rigid = true;
    s.c.model.conditions = {piston};
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    ASSERT_GT(size, 1);
    try {
        DistributedModel dm(s.system, s.c.model, world());
        ADD_FAILURE() << "a rigid group was accepted on " << size << " processes";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("group 'floor': a rigid group runs on one process only"),
                  std::string::npos)
            << error.what();
    }
}

/// The distributed preconditioner: BoomerAMG across the processes (auto, amg) or restricted
/// additive Schwarz with each process's sparse LU (lu).
class DistributedPreconditioner : public ::testing::TestWithParam<BlockSolver> {};

TEST_P(DistributedPreconditioner, RunAgreesWithTheSerialRunToTheSolverTolerance) {
    StirredCase s;
    const Communicator comm = world();
    Simulation serial(s.system, s.c.model, s.c.integrator);
    ModelOptions options = s.c.model;
    options.block_solver = GetParam();
    IntegratorOptions gmres = s.c.integrator;
    gmres.linear_solver = LinearSolver::Gmres;
    Simulation parallel(s.system, options, gmres, 0.0, &comm);
    EXPECT_GT(parallel.processes(), 1);
    serial.advance_to(0.1);
    parallel.advance_to(0.1);
    const Vector whole = parallel.gathered_state();
    const EnergyFlows a = serial.flows(), b = parallel.flows();
    EXPECT_NEAR(b.dissipated, a.dissipated, 1e-6 * std::abs(a.dissipated));
    EXPECT_NEAR(b.reservoir_heat, a.reservoir_heat, 1e-6 * std::abs(a.reservoir_heat));
    EXPECT_NEAR(b.external_work, a.external_work, 1e-6 * std::abs(a.external_work) + 1e-12);
    if (!parallel.is_root()) return;
    const StateLayout layout = serial.layout();
    const Vector reference = Eigen::Map<const Vector>(serial.state(), layout.size());
    const Matrix dx = layout.positions(whole.data()) - layout.positions(reference.data());
    const Vector dT = layout.temperatures(whole.data()) - layout.temperatures(reference.data());
    const Matrix x = layout.positions(reference.data());
    const double x_spread = (x.rowwise().maxCoeff() - x.rowwise().minCoeff()).maxCoeff();
    const Vector T = layout.temperatures(reference.data());
    const double T_spread = T.maxCoeff() - T.minCoeff();
    EXPECT_LT(std::sqrt(dx.squaredNorm() / dx.cols()) / x_spread, 1e-6);
    EXPECT_LT(std::sqrt(dT.squaredNorm() / dT.size()) / T_spread, 1e-6);
    // The preconditioner did the work: few Krylov iterations per Newton iteration, and most
    // set-ups only rescaled (SUNDIALS' jok).
    const IntegratorStats stats = parallel.stats();
    EXPECT_LT(double(stats.linear_iterations) / double(stats.newton_iterations), 3.0);
    EXPECT_GT(stats.preconditioner_rescales, 0);
}

/// Every back end runs on the distributed state as on the serial one.
class DistributedMethod : public ::testing::TestWithParam<Method> {};

TEST_P(DistributedMethod, ShortRunAgreesWithTheSerialRun) {
    StirredCase s;
    IntegratorOptions options = s.c.integrator;
    options.method = GetParam();
    options.linear_solver = LinearSolver::Automatic;
    double t_end = 0.02;
    if (GetParam() == Method::Verlet) options.dt = 1e-4, options.rtol = 1e-6;  // fixed steps: the same steps
    if (GetParam() == Method::ArkodeErk) t_end = 0.005;                         // explicit: many small steps
    const Communicator comm = world();
    Simulation serial(s.system, s.c.model, options);
    Simulation parallel(s.system, s.c.model, options, 0.0, &comm);
    serial.advance_to(t_end);
    parallel.advance_to(t_end);
    const Vector whole = parallel.gathered_state();
    if (!parallel.is_root()) return;
    const Vector reference = Eigen::Map<const Vector>(serial.state(), serial.layout().size());
    const double tolerance = GetParam() == Method::Verlet ? 1e-12 : 1e-6;
    EXPECT_LT((whole - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff(), tolerance)
        << to_string(GetParam());
}

TEST(DistributedVerlet, OneEvaluationSchemeAgreesWithTheSerialRun) {
    // groot-warren hands step_accepted its evaluated state (predicted v and T): the distributed
    // model's ghost rebuilds and flows take it as the serial model does.
    StirredCase s;
    IntegratorOptions options = s.c.integrator;
    options.method = Method::Verlet;
    options.linear_solver = LinearSolver::Automatic;
    options.dt = 1e-4;
    options.verlet_scheme = VerletScheme::GrootWarren;
    options.verlet_lambda = 0.65;
    const Communicator comm = world();
    Simulation serial(s.system, s.c.model, options);
    Simulation parallel(s.system, s.c.model, options, 0.0, &comm);
    serial.advance_to(0.02);
    parallel.advance_to(0.02);
    const Vector whole = parallel.gathered_state();
    const EnergyFlows flows = parallel.flows();
    if (!parallel.is_root()) return;
    const Vector reference = Eigen::Map<const Vector>(serial.state(), serial.layout().size());
    EXPECT_LT((whole - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(flows.dissipated, serial.flows().dissipated, 1e-10 * std::abs(serial.flows().dissipated));
    EXPECT_EQ(serial.stats().rhs_evaluations, 1 + serial.stats().steps);
}

INSTANTIATE_TEST_SUITE_P(Methods, DistributedMethod,
                         ::testing::Values(Method::CvodeAdams, Method::ArkodeErk, Method::ArkodeDirk,
                                           Method::ArkodeImex, Method::Verlet),
                         [](const auto& info) {
                             std::string name = to_string(info.param);
                             name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                             return name;
                         });

INSTANTIATE_TEST_SUITE_P(BlockSolvers, DistributedPreconditioner,
                         ::testing::Values(BlockSolver::Automatic, BlockSolver::SparseLu),
                         [](const auto& info) { return info.param == BlockSolver::SparseLu ? "Schwarz" : "GlobalAmg"; });

}  // namespace
}  // namespace mesotherm

namespace {

/// On the processes other than rank 0: failures only, each marked with its process.
class FailurePrinter : public ::testing::EmptyTestEventListener {
public:
    explicit FailurePrinter(int rank) : rank_(rank) {}
    void OnTestPartResult(const ::testing::TestPartResult& result) override {
        if (!result.failed()) return;
        std::fprintf(stderr, "[process %d] %s:%d: failure\n%s\n", rank_, result.file_name() ? result.file_name() : "?",
                     result.line_number(), result.summary());
    }

private:
    int rank_;
};

}  // namespace

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    ::testing::InitGoogleTest(&argc, argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    // One report from rank 0; the others print their failures only.
    if (rank != 0) {
        ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
        listeners.Append(new FailurePrinter(rank));
    }
    int failed = RUN_ALL_TESTS();
    MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return failed;
}
