#include "integrators/sundials/jacobian_assembler.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "mesotherm/error.hpp"

namespace mesotherm {

JacobianAssembler::JacobianAssembler(OdeProblem& problem, RhsPart part, SUNLinearSolver klu)
    : problem_(problem), part_(part), klu_(klu) {}

namespace {

/// Throws InternalError unless @p pattern is a well-formed n x n CSR pattern with sorted
/// columns and every diagonal entry present (what KLU factorises as I - gamma J).
void require_factorisable_pattern(const CsrMatrix& pattern, std::int64_t n) {
    require_invariant(pattern.rows == n && pattern.cols == n &&
                          static_cast<std::int64_t>(pattern.row_start.size()) == n + 1 &&
                          pattern.row_start.front() == 0 && pattern.row_start.back() == pattern.nonzeros(),
                      fmt::format("the problem's Jacobian pattern is malformed ({} x {}, {} row starts, {} columns; "
                                  "expected {} x {})",
                                  pattern.rows, pattern.cols, pattern.row_start.size(), pattern.nonzeros(), n, n));
    for (std::int64_t r = 0; r < n; ++r) {
        const std::int64_t first = pattern.row_start[r], last = pattern.row_start[r + 1];
        require_invariant(first <= last, fmt::format("the problem's Jacobian row starts decrease at row {}", r));
        bool diagonal = false;
        for (std::int64_t k = first; k < last; ++k) {
            const std::int64_t c = pattern.col_index[k];
            require_invariant(c >= 0 && c < n && (k == first || c > pattern.col_index[k - 1]),
                              fmt::format("the problem's Jacobian pattern has column {} out of order or range in row {}",
                                          c, r));
            diagonal = diagonal || c == r;
        }
        require_invariant(diagonal, fmt::format("the problem's Jacobian pattern lacks the diagonal of row {}", r));
    }
}

}  // namespace

void JacobianAssembler::assemble(double t, const double* y, SUNMatrix target) {
    if (SUNMatGetID(target) != SUNMATRIX_DENSE) {
        if (const CsrMatrix* pattern = problem_.jacobian_pattern()) return assemble_direct(t, y, *pattern, target);
    }
    assemble_copied(t, y, target);
}

void JacobianAssembler::assemble_direct(double t, const double* y, const CsrMatrix& pattern, SUNMatrix target) {
    require_invariant(SUNSparseMatrix_SparseType(target) == CSR_MAT, "the KLU matrix must be CSR");
    const bool pattern_changed = direct_version_ != problem_.pattern_version();
    if (pattern_changed) {
        require_factorisable_pattern(pattern, problem_.size());
        direct_version_ = problem_.pattern_version();
    }
    const auto nnz = static_cast<sunindextype>(pattern.nonzeros());
    if (SUNSparseMatrix_NNZ(target) < nnz)
        require(SUNSparseMatrix_Reallocate(target, nnz) == 0,
                fmt::format("could not grow the sparse Jacobian to {} nonzeros", nnz));
    // SUNDIALS zeroes the whole matrix, pattern included, before each Jacobian call.
    std::copy(pattern.row_start.begin(), pattern.row_start.end(), SUNSparseMatrix_IndexPointers(target));
    std::copy(pattern.col_index.begin(), pattern.col_index.end(), SUNSparseMatrix_IndexValues(target));
    problem_.jacobian_values(t, y, part_, SUNSparseMatrix_Data(target));
    if (pattern_changed && klu_ != nullptr) {
        require(SUNLinSol_KLUReInit(klu_, target, nnz, SUNKLU_REINIT_PARTIAL) == 0,
                "SUNLinSol_KLUReInit failed after a Jacobian pattern change");
        ++symbolic_analyses_;
    }
}

void JacobianAssembler::assemble_copied(double t, const double* y, SUNMatrix target) {
    problem_.jacobian(t, y, part_, jacobian_);
    const std::int64_t n = problem_.size();
    // A malformed Jacobian is a bug in the problem, not a hard step: InternalError, so the
    // solver gives up at once instead of retrying with ever smaller steps.
    require_invariant(jacobian_.rows == n && jacobian_.cols == n &&
                static_cast<std::int64_t>(jacobian_.row_start.size()) == n + 1 &&
                jacobian_.values.size() == jacobian_.col_index.size() &&
                jacobian_.row_start.back() == jacobian_.nonzeros(),
            fmt::format("the problem's Jacobian is malformed ({} x {}, {} row starts, {} columns, {} values; "
                        "expected {} x {})",
                        jacobian_.rows, jacobian_.cols, jacobian_.row_start.size(), jacobian_.col_index.size(),
                        jacobian_.values.size(), n, n));
    for (std::int64_t r = 0; r < n; ++r)
        require_invariant(jacobian_.row_start[r] <= jacobian_.row_start[r + 1],
                          fmt::format("the problem's Jacobian row starts decrease at row {}", r));
    for (std::size_t k = 0; k < jacobian_.col_index.size(); ++k)
        require_invariant(jacobian_.col_index[k] >= 0 && jacobian_.col_index[k] < n,
                          fmt::format("the problem's Jacobian has column {} outside 0..{}", jacobian_.col_index[k], n - 1));
    if (SUNMatGetID(target) == SUNMATRIX_DENSE)
        assemble_dense(target);
    else
        assemble_sparse(target);
}

void JacobianAssembler::assemble_dense(SUNMatrix target) const {
    const sunindextype n = SUNDenseMatrix_Rows(target);
    double* data = SUNDenseMatrix_Data(target);  // column-major
    std::fill(data, data + n * n, 0.0);
    for (std::int64_t r = 0; r < jacobian_.rows; ++r)
        for (std::int64_t k = jacobian_.row_start[r]; k < jacobian_.row_start[r + 1]; ++k)
            data[jacobian_.col_index[k] * n + r] += jacobian_.values[k];
}

void JacobianAssembler::rebuild_merged_pattern() {
    const std::int64_t n = jacobian_.rows;
    merged_row_start_.assign(1, 0);
    merged_columns_.clear();
    merged_position_.assign(jacobian_.col_index.size(), 0);
    for (std::int64_t r = 0; r < n; ++r) {
        bool diagonal_done = false;
        for (std::int64_t k = jacobian_.row_start[r]; k < jacobian_.row_start[r + 1]; ++k) {
            const std::int64_t c = jacobian_.col_index[k];
            require_invariant(c >= 0 && c < n, fmt::format("Jacobian column {} out of range in row {}", c, r));
            if (!diagonal_done && c >= r) {
                if (c > r) merged_columns_.push_back(r);  // structural zero on the diagonal
                diagonal_done = true;
            }
            merged_position_[k] = static_cast<std::int64_t>(merged_columns_.size());
            merged_columns_.push_back(c);
        }
        if (!diagonal_done) merged_columns_.push_back(r);
        merged_row_start_.push_back(static_cast<sunindextype>(merged_columns_.size()));
    }
    merged_version_ = problem_.pattern_version();
    merged_valid_ = true;
}

void JacobianAssembler::require_same_pattern() const {
    // An unchanged pattern_version() promises the same entries: each must land where the
    // cached pattern put it, or the factorisation would silently use a wrong matrix.
    for (std::int64_t r = 0; r < jacobian_.rows; ++r)
        for (std::int64_t k = jacobian_.row_start[r]; k < jacobian_.row_start[r + 1]; ++k)
            require_invariant(merged_columns_[merged_position_[k]] == jacobian_.col_index[k] &&
                                  merged_position_[k] >= merged_row_start_[r] &&
                                  merged_position_[k] < merged_row_start_[r + 1],
                              fmt::format("Jacobian entry ({}, {}) lies outside the pattern of version {} "
                                          "(the problem changed its pattern without a new pattern_version())",
                                          r, jacobian_.col_index[k], merged_version_));
}

void JacobianAssembler::assemble_sparse(SUNMatrix target) {
    require_invariant(SUNSparseMatrix_SparseType(target) == CSR_MAT, "the KLU matrix must be CSR");
    const bool pattern_changed = !merged_valid_ || merged_version_ != problem_.pattern_version() ||
                                 merged_position_.size() != jacobian_.col_index.size();
    if (pattern_changed)
        rebuild_merged_pattern();
    else
        require_same_pattern();

    const auto nnz = static_cast<sunindextype>(merged_columns_.size());
    if (SUNSparseMatrix_NNZ(target) < nnz)
        require(SUNSparseMatrix_Reallocate(target, nnz) == 0,
                fmt::format("could not grow the sparse Jacobian to {} nonzeros", nnz));
    // SUNDIALS zeroes the whole matrix, pattern included, before each Jacobian call, so the
    // pattern is written every time; it is cheap next to the values.
    std::copy(merged_row_start_.begin(), merged_row_start_.end(), SUNSparseMatrix_IndexPointers(target));
    std::copy(merged_columns_.begin(), merged_columns_.end(), SUNSparseMatrix_IndexValues(target));
    double* values = SUNSparseMatrix_Data(target);
    std::fill(values, values + nnz, 0.0);
    for (std::size_t k = 0; k < merged_position_.size(); ++k) values[merged_position_[k]] += jacobian_.values[k];

    if (pattern_changed && klu_ != nullptr) {
        // A new pattern needs a new symbolic analysis before the next factorisation.
        require(SUNLinSol_KLUReInit(klu_, target, nnz, SUNKLU_REINIT_PARTIAL) == 0,
                "SUNLinSol_KLUReInit failed after a Jacobian pattern change");
        ++symbolic_analyses_;
    }
}

}  // namespace mesotherm
