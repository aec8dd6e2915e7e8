// After the first evaluation at a neighbour list, Model::rhs, the Jacobian-vector product and the
// Jacobian value refresh allocate nothing: malloc itself is counted (Eigen and operator new both
// end there), on every thread.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "mesotherm/model.hpp"
#include "support/configurations.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define MESOTHERM_COUNT_ALLOCATIONS 0  // AddressSanitizer owns malloc
#else
#define MESOTHERM_COUNT_ALLOCATIONS 1

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void count_one() {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(std::size_t size) {
    count_one();
    return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
    count_one();
    return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
    count_one();
    return __libc_realloc(pointer, size);
}
#endif

namespace mesotherm {
namespace {

#if MESOTHERM_COUNT_ALLOCATIONS
/// Allocations made while @p body runs.
template <class Body>
long allocations_in(Body&& body) {
    allocations = 0;
    counting = true;
    body();
    counting = false;
    return allocations.load();
}
#endif

ModelOptions every_term() {
    ModelOptions o;
    o.potential.pair = PairForm::Ostermeyer;
    o.potential.mixing = MixingMode::Linear;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.dissipation_enabled = true;
    o.dissipation.eta = 0.7;
    o.dissipation.zeta = 0.4;
    o.dissipation.radius = 1.7;
    o.heat.capacity = 25.0;
    o.heat.conductivity = 0.3;
    o.heat.radius = 1.6;
    o.heat.closure = HeatClosure::Consistent;
    o.heat.heating = HeatingMode::Paper;
    GroupCondition push;
    push.group = "top";
    push.force = Vec3(0.1, -0.05, 0.0);
    o.conditions = {push};
    return o;
}

class Allocations : public ::testing::TestWithParam<int> {};

TEST_P(Allocations, EvaluationRefreshAndProductAllocateNothingOnceWarm) {
#if !MESOTHERM_COUNT_ALLOCATIONS
    GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
#else
    const int dim = GetParam();
    System s = testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 6 : 3, true), 0.05, 3, 0.2, 0.6, 0.2);
    Region top;
    top.lo[1] = s.box().hi[1] - 1.2;
    s.add_group("top", top);
    Model model(s, every_term());
    const Vector y = model.initial_state();
    Vector moved = y;  // a nearby state, so nothing is served from the last evaluation
    moved.head(moved.size() / 2).array() += 1e-4;
    Vector direction = Vector::Ones(y.size());
    Vector out(y.size());
    CsrMatrix jac;
    auto every_call = [&](const Vector& state) {
        for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
            model.rhs(0.0, state.data(), out.data(), part);
            model.jacobian_times_vector(0.0, state.data(), direction.data(), out.data(), part);
            model.jacobian(0.0, state.data(), part, jac);
        }
    };
    every_call(y);  // warm-up: workspaces grow to the list
    every_call(moved);
    EXPECT_EQ(allocations_in([&] { every_call(y); }), 0);
    EXPECT_EQ(allocations_in([&] { every_call(moved); }), 0);
    // The counter works: a plainly allocating call is seen.
    EXPECT_GT(allocations_in([&] { Vector copy = y; (void)copy; }), 0);
#endif
}

INSTANTIATE_TEST_SUITE_P(Dimensions, Allocations, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

}  // namespace
}  // namespace mesotherm
