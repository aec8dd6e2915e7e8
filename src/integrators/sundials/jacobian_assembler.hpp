#pragma once
/// @file jacobian_assembler.hpp
/// @brief Fills a SUNDIALS dense or CSR sparse matrix from the problem's CSR Jacobian and
///        keeps KLU's symbolic analysis in step with the problem's pattern version.

#include <cstdint>
#include <vector>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "mesotherm/ode_problem.hpp"
#include "mesotherm/sparse.hpp"

namespace mesotherm {

/// Converts the problem's Jacobian into the matrix SUNDIALS factorises.
///
/// For a sparse target and a problem with a jacobian_pattern() (diagonal included), the values
/// are written by the problem straight into the SUNDIALS matrix: no copy of the Jacobian is
/// held here. Otherwise the SUNDIALS pattern is jacobian()'s pattern plus the diagonal
/// (SUNMatScaleAddI would otherwise reallocate the matrix behind KLU's back). The pattern, and
/// KLU's symbolic analysis, are redone only when problem.pattern_version() changes.
class JacobianAssembler {
public:
    /// @p klu: the KLU solver to re-initialise on pattern changes (null for dense targets).
    JacobianAssembler(OdeProblem& problem, RhsPart part, SUNLinearSolver klu);

    /// Writes d f_part / dy at (t, y) into @p target (dense or CSR sparse, n x n).
    void assemble(double t, const double* y, SUNMatrix target);
    /// Number of KLU symbolic analyses requested so far.
    std::int64_t symbolic_analyses() const { return symbolic_analyses_; }
    /// Forgets counters (reset of the integrator); the pattern cache stays valid.
    void reset_counters() { symbolic_analyses_ = 0; }

private:
    void assemble_direct(double t, const double* y, const CsrMatrix& pattern, SUNMatrix target);
    void assemble_copied(double t, const double* y, SUNMatrix target);
    void assemble_dense(SUNMatrix target) const;
    void assemble_sparse(SUNMatrix target);
    void rebuild_merged_pattern();
    /// Throws InternalError when an entry of jacobian_ lies outside the cached pattern.
    void require_same_pattern() const;

    OdeProblem& problem_;
    RhsPart part_;
    SUNLinearSolver klu_;
    CsrMatrix jacobian_;                       ///< the problem writes here
    std::int64_t merged_version_ = -1;         ///< pattern version the merged pattern reflects
    bool merged_valid_ = false;
    std::vector<sunindextype> merged_row_start_;
    std::vector<sunindextype> merged_columns_;
    std::vector<std::int64_t> merged_position_;  ///< problem entry k goes to merged entry position_[k]
    std::int64_t direct_version_ = -1;         ///< pattern version last checked on the direct path
    std::int64_t symbolic_analyses_ = 0;
};

}  // namespace mesotherm
