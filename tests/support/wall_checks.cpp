#include "support/wall_checks.hpp"

#include <gtest/gtest.h>

#include "mesotherm/model.hpp"

namespace mesotherm::testing {

void expect_each_wall_acts(const System& system, const ModelOptions& options, const Vector& y) {
    Model model(system, options);
    const Matrix forces = model.total_forces(y.data());
    for (std::size_t k = 0; k < options.walls.size(); ++k) {
        ModelOptions without_it = options;
        without_it.walls.erase(without_it.walls.begin() + static_cast<std::ptrdiff_t>(k));
        Model without(system, without_it);
        EXPECT_GT((forces - without.total_forces(y.data())).norm(), 1e-3) << "wall " << k;
    }
}

}  // namespace mesotherm::testing
