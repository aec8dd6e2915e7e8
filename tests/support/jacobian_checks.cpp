#include "support/jacobian_checks.hpp"

#include <gtest/gtest.h>

#include "mesotherm/jacobian_check.hpp"

namespace mesotherm::testing {

void expect_exact_jacobian(Model& model, double t, const Vector& y, const std::string& where, double tolerance) {
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        JacobianCheckOptions o;
        o.part = part;
        const JacobianCheckResult r = check_jacobian(model, t, y.data(), o);
        ASSERT_FALSE(r.block_error.empty()) << where;
        for (const auto& [block, error] : r.block_error)
            EXPECT_LT(error, tolerance) << where << " t " << t << " part " << int(part) << " block " << block;
    }
}

void expect_parts_sum_to_whole(Model& model, double t, const Vector& y) {
    Vector full(y.size()), explicit_part(y.size()), implicit_part(y.size());
    model.rhs(t, y.data(), full.data(), RhsPart::Full);
    model.rhs(t, y.data(), explicit_part.data(), RhsPart::Explicit);
    model.rhs(t, y.data(), implicit_part.data(), RhsPart::Implicit);
    EXPECT_LT((explicit_part + implicit_part - full).cwiseAbs().maxCoeff(), 1e-12 * full.cwiseAbs().maxCoeff());
}

}  // namespace mesotherm::testing
