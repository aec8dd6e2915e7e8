#pragma once
/// @file failing_problem.hpp
/// @brief Wraps an OdeProblem so that its right-hand side fails from a given time on:
///        by throwing mesotherm::Error or by returning NaN. Tests error reporting.

#include <cmath>
#include <limits>
#include <stdexcept>

#include "mesotherm/error.hpp"
#include "mesotherm/ode_problem.hpp"

namespace mesotherm::testing {

/// How the wrapped right-hand side fails.
enum class FailureKind {
    Throw,       ///< throws mesotherm::Error (recoverable: the solver may retry smaller)
    NotANumber,  ///< returns a NaN entry (recoverable)
    Fatal        ///< throws std::runtime_error (unrecoverable)
};

/// Forwards everything to @p inner; rhs() fails for t >= fail_from.
class FailingProblem : public OdeProblem {
public:
    FailingProblem(OdeProblem& inner, double fail_from, FailureKind kind)
        : inner_(inner), fail_from_(fail_from), kind_(kind) {}

    StateLayout layout() const override { return inner_.layout(); }
    void rhs(double t, const double* y, double* ydot, RhsPart part) override {
        if (t >= fail_from_ && kind_ == FailureKind::Throw)
            throw Error("synthetic failure: particle 0 left the box");
        if (t >= fail_from_ && kind_ == FailureKind::Fatal) throw std::runtime_error("synthetic fatal failure");
        inner_.rhs(t, y, ydot, part);
        if (t >= fail_from_) ydot[0] = std::numeric_limits<double>::quiet_NaN();
    }
    void jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) override {
        inner_.jacobian(t, y, part, jac);
    }
    void jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) override {
        inner_.jacobian_times_vector(t, y, v, jv, part);
    }
    std::int64_t pattern_version() const override { return inner_.pattern_version(); }
    void preconditioner_setup(double t, const double* y, double gamma, RhsPart part) override {
        inner_.preconditioner_setup(t, y, gamma, part);
    }
    void preconditioner_solve(const double* r, double* z) override { inner_.preconditioner_solve(r, z); }
    void step_accepted(double t, const double* y) override { inner_.step_accepted(t, y); }
    double energy(double t, const double* y) override { return inner_.energy(t, y); }

private:
    OdeProblem& inner_;
    double fail_from_;
    FailureKind kind_;
};

}  // namespace mesotherm::testing
