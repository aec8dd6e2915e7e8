// Approximate block solves by BoomerAMG V-cycles (hypre, on one process).
//
// The pattern goes through hypre's IJ interface once, when it changes. Later factor() calls
// write the values straight into the ParCSR matrix through a slot map made then (IJ SetValues
// searches every row for every entry, quadratic in the row length: 18 % of a 1e4-particle run),
// and redo the AMG setup.
#include <mpi.h>
#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>  // the ParCSR arrays, for the in-place value refresh

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

#include "linear/block_solver.hpp"
#include "linear/mpi_runtime.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

void check(HYPRE_Int code, const char* call) {
    if (code == 0) return;
    char message[256] = {0};
    HYPRE_DescribeError(code, message);
    HYPRE_ClearAllErrors();
    throw Error(std::string("AMG preconditioner: ") + call + " failed: " + message);
}

/// hypre's row, column and vector handles for one pattern.
class HypreSystem {
public:
    explicit HypreSystem(HYPRE_BigInt size) : size_(size) {
        const HYPRE_BigInt last = size - 1;
        check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, last, 0, last, &matrix_), "HYPRE_IJMatrixCreate");
        check(HYPRE_IJMatrixSetObjectType(matrix_, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
        for (HYPRE_IJVector* v : {&rhs_, &solution_}) {
            check(HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, last, v), "HYPRE_IJVectorCreate");
            check(HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
            check(HYPRE_IJVectorInitialize(*v), "HYPRE_IJVectorInitialize");
            check(HYPRE_IJVectorAssemble(*v), "HYPRE_IJVectorAssemble");
        }
        indices_.resize(std::size_t(size));
        std::iota(indices_.begin(), indices_.end(), HYPRE_BigInt(0));
        zeros_.assign(std::size_t(size), 0.0);
    }
    HypreSystem(const HypreSystem&) = delete;
    HypreSystem& operator=(const HypreSystem&) = delete;
    ~HypreSystem() {
        HYPRE_IJVectorDestroy(solution_);
        HYPRE_IJVectorDestroy(rhs_);
        HYPRE_IJMatrixDestroy(matrix_);
    }

    HYPRE_BigInt size() const { return size_; }

    /// Sets pattern and values of @p block through the IJ interface and makes the slot map.
    void set_pattern_and_values(const CsrMatrix& block) {
        std::vector<HYPRE_Int> row_lengths(static_cast<std::size_t>(size_));
        for (std::int64_t row = 0; row < size_; ++row)
            row_lengths[std::size_t(row)] = HYPRE_Int(block.row_start[row + 1] - block.row_start[row]);
        const std::vector<HYPRE_BigInt> columns(block.col_index.begin(), block.col_index.end());
        check(HYPRE_IJMatrixSetRowSizes(matrix_, row_lengths.data()), "HYPRE_IJMatrixSetRowSizes");
        check(HYPRE_IJMatrixInitialize(matrix_), "HYPRE_IJMatrixInitialize");
        check(HYPRE_IJMatrixSetValues(matrix_, HYPRE_Int(size_), row_lengths.data(), indices_.data(), columns.data(),
                                      block.values.data()),
              "HYPRE_IJMatrixSetValues");
        check(HYPRE_IJMatrixAssemble(matrix_), "HYPRE_IJMatrixAssemble");
        map_slots(block);
    }

    /// Writes the values of @p block into the matrix in place; false (nothing usable written)
    /// when its pattern is not the matrix's.
    bool refresh_values(const CsrMatrix& block) {
        const hypre_CSRMatrix* diag = local_block();
        const HYPRE_Int* start = hypre_CSRMatrixI(diag);
        const HYPRE_Int* column = hypre_CSRMatrixJ(diag);
        double* data = hypre_CSRMatrixData(diag);
        if (block.rows != size_ || std::size_t(block.nonzeros()) != slots_.size()) return false;
        for (std::int64_t row = 0; row < size_; ++row) {
            if (block.row_start[row + 1] - block.row_start[row] != start[row + 1] - start[row]) return false;
            for (std::int64_t k = block.row_start[row]; k < block.row_start[row + 1]; ++k) {
                const HYPRE_Int slot = slots_[std::size_t(k)];
                if (column[slot] != block.col_index[k]) return false;
                data[slot] = block.values[k];
            }
        }
        return true;
    }

    HYPRE_ParCSRMatrix matrix() const { return object<HYPRE_ParCSRMatrix>(matrix_); }
    HYPRE_ParVector rhs(const double* r) {
        check(HYPRE_IJVectorSetValues(rhs_, HYPRE_Int(size_), indices_.data(), r), "HYPRE_IJVectorSetValues");
        return vector(rhs_);
    }
    HYPRE_ParVector zero_solution() {
        check(HYPRE_IJVectorSetValues(solution_, HYPRE_Int(size_), indices_.data(), zeros_.data()),
              "HYPRE_IJVectorSetValues");
        return vector(solution_);
    }
    HYPRE_ParVector zero_rhs() { return rhs(zeros_.data()); }
    void read_solution(double* z) {
        check(HYPRE_IJVectorGetValues(solution_, HYPRE_Int(size_), indices_.data(), z), "HYPRE_IJVectorGetValues");
    }

private:
    template <class Object, class Handle>
    static Object object(Handle handle) {
        void* raw = nullptr;
        if constexpr (std::is_same_v<Handle, HYPRE_IJMatrix>)
            check(HYPRE_IJMatrixGetObject(handle, &raw), "HYPRE_IJMatrixGetObject");
        else
            check(HYPRE_IJVectorGetObject(handle, &raw), "HYPRE_IJVectorGetObject");
        return static_cast<Object>(raw);
    }
    static HYPRE_ParVector vector(HYPRE_IJVector v) { return object<HYPRE_ParVector>(v); }

    /// The rows of this process (all of them: one process, so no off-process columns).
    hypre_CSRMatrix* local_block() const {
        hypre_ParCSRMatrix* par = static_cast<hypre_ParCSRMatrix*>(static_cast<void*>(matrix()));
        require_invariant(hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(par)) == 0,
                          "AMG preconditioner: off-process columns on one process");
        return hypre_ParCSRMatrixDiag(par);
    }

    /// slots_[k]: where entry k of @p block sits in the assembled matrix (hypre stores the
    /// diagonal first in each row, so the orders differ).
    void map_slots(const CsrMatrix& block) {
        const hypre_CSRMatrix* diag = local_block();
        const HYPRE_Int* start = hypre_CSRMatrixI(diag);
        const HYPRE_Int* column = hypre_CSRMatrixJ(diag);
        slots_.assign(std::size_t(block.nonzeros()), -1);
        std::vector<HYPRE_Int> slot_of_column(std::size_t(size_), -1);
        for (std::int64_t row = 0; row < size_; ++row) {
            for (HYPRE_Int p = start[row]; p < start[row + 1]; ++p) slot_of_column[std::size_t(column[p])] = p;
            for (std::int64_t k = block.row_start[row]; k < block.row_start[row + 1]; ++k)
                slots_[std::size_t(k)] = slot_of_column[std::size_t(block.col_index[k])];
            for (HYPRE_Int p = start[row]; p < start[row + 1]; ++p) slot_of_column[std::size_t(column[p])] = -1;
        }
        require_invariant(std::find(slots_.begin(), slots_.end(), -1) == slots_.end(),
                          "AMG preconditioner: hypre dropped an entry of the pattern");
    }

    HYPRE_BigInt size_;
    HYPRE_IJMatrix matrix_ = nullptr;
    HYPRE_IJVector rhs_ = nullptr, solution_ = nullptr;
    std::vector<HYPRE_BigInt> indices_;
    std::vector<double> zeros_;
    std::vector<HYPRE_Int> slots_;   // entry k of the block -> its place in the ParCSR arrays
};

// A fixed number of V-cycles keeps the preconditioner one linear operator, as GMRES needs.
// Fewer cycles make the Newton solves inexact enough that CVODE takes far more steps
// (bench/cases/viscous-squeeze-2000.toml: 1 cycle 455 steps, 2: 206, 3: 179, 5: 175;
// sparse LU 161).
constexpr int v_cycles_per_solve = 3;

/// BoomerAMG as a preconditioner: v_cycles_per_solve V-cycles, no convergence test; HMIS
/// coarsening with extended+i interpolation (hypre's advice for 2D/3D elliptic blocks), the
/// particle's velocity components as one node (systems AMG).
class AmgHierarchy {
public:
    AmgHierarchy(int unknowns_per_node, HypreSystem& system) {
        check(HYPRE_BoomerAMGCreate(&solver_), "HYPRE_BoomerAMGCreate");
        HYPRE_BoomerAMGSetPrintLevel(solver_, 0);
        HYPRE_BoomerAMGSetMaxIter(solver_, v_cycles_per_solve);
        HYPRE_BoomerAMGSetTol(solver_, 0.0);
        HYPRE_BoomerAMGSetCoarsenType(solver_, 10);
        HYPRE_BoomerAMGSetInterpType(solver_, 6);
        HYPRE_BoomerAMGSetPMaxElmts(solver_, 4);
        HYPRE_BoomerAMGSetRelaxType(solver_, 8);  // l1-scaled symmetric Gauss-Seidel
        HYPRE_BoomerAMGSetStrongThreshold(solver_, unknowns_per_node == 3 ? 0.5 : 0.25);
        if (unknowns_per_node > 1) HYPRE_BoomerAMGSetNumFunctions(solver_, unknowns_per_node);
        // The set-up reads only the matrix; the vectors give it the layout.
        check(HYPRE_BoomerAMGSetup(solver_, system.matrix(), system.zero_rhs(), system.zero_solution()),
              "HYPRE_BoomerAMGSetup");
    }
    AmgHierarchy(const AmgHierarchy&) = delete;
    AmgHierarchy& operator=(const AmgHierarchy&) = delete;
    ~AmgHierarchy() { HYPRE_BoomerAMGDestroy(solver_); }

    void apply(HypreSystem& system, const double* r, double* z) {
        HYPRE_ParVector b = system.rhs(r);
        HYPRE_ParVector x = system.zero_solution();
        check(HYPRE_BoomerAMGSolve(solver_, system.matrix(), b, x), "HYPRE_BoomerAMGSolve");
        system.read_solution(z);
    }

private:
    HYPRE_Solver solver_ = nullptr;
};

class AmgBlockSolver final : public BlockSolverBackend {
public:
    AmgBlockSolver() { require_mpi_and_hypre(); }
    AmgBlockSolver(const AmgBlockSolver&) = delete;
    AmgBlockSolver& operator=(const AmgBlockSolver&) = delete;
    ~AmgBlockSolver() override {
        const auto lock = lock_hypre();
        hierarchy_.reset();
        system_.reset();
    }

    void factor(const CsrMatrix& block, int unknowns_per_node) override {
        const auto lock = lock_hypre();
        require(block.rows <= std::numeric_limits<HYPRE_BigInt>::max() &&
                    block.nonzeros() <= std::numeric_limits<HYPRE_Int>::max(),
                "AMG preconditioner: the block is too large for hypre's 32-bit indices");
        hierarchy_.reset();
        if (!system_ || !system_->refresh_values(block)) {
            system_.reset();
            system_ = std::make_unique<HypreSystem>(HYPRE_BigInt(block.rows));
            system_->set_pattern_and_values(block);
        }
        hierarchy_ = std::make_unique<AmgHierarchy>(unknowns_per_node, *system_);
    }

    void solve(const double* r, double* z) override {
        require_invariant(hierarchy_ != nullptr, "AMG preconditioner: solve before factor");
        const auto lock = lock_hypre();
        hierarchy_->apply(*system_, r, z);
    }

private:
    std::unique_ptr<HypreSystem> system_;
    std::unique_ptr<AmgHierarchy> hierarchy_;
};

}  // namespace

std::unique_ptr<BlockSolverBackend> make_amg_block_solver() { return std::make_unique<AmgBlockSolver>(); }

}  // namespace mesotherm
