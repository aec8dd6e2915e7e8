// Approximate block solves by BoomerAMG V-cycles (hypre): on one process (MPI_COMM_SELF, rows
// 0 .. n-1), or on the processes of a communicator, each giving its own rows (a distributed
// model's owned particles) with global column numbers.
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
    /// This process's rows first_row .. first_row + size - 1 of a matrix over @p comm.
    HypreSystem(MPI_Comm comm, HYPRE_BigInt first_row, HYPRE_BigInt size) : first_(first_row), size_(size) {
        const HYPRE_BigInt last = first_row + size - 1;
        check(HYPRE_IJMatrixCreate(comm, first_row, last, first_row, last, &matrix_), "HYPRE_IJMatrixCreate");
        check(HYPRE_IJMatrixSetObjectType(matrix_, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
        for (HYPRE_IJVector* v : {&rhs_, &solution_}) {
            check(HYPRE_IJVectorCreate(comm, first_row, last, v), "HYPRE_IJVectorCreate");
            check(HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
            check(HYPRE_IJVectorInitialize(*v), "HYPRE_IJVectorInitialize");
            check(HYPRE_IJVectorAssemble(*v), "HYPRE_IJVectorAssemble");
        }
        indices_.resize(std::size_t(size));
        std::iota(indices_.begin(), indices_.end(), first_row);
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
        const Parts parts = local_parts();
        if (block.rows != size_ || std::size_t(block.nonzeros()) != slots_.size()) return false;
        for (std::int64_t row = 0; row < size_; ++row) {
            if (block.row_start[row + 1] - block.row_start[row] != parts.row_length(row)) return false;
            for (std::int64_t k = block.row_start[row]; k < block.row_start[row + 1]; ++k) {
                const Slot slot = slots_[std::size_t(k)];
                if (parts.column(slot) != block.col_index[k]) return false;
                parts.value(slot) = block.values[k];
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

    /// Where an entry sits: in the diagonal part (columns of this process's rows) or the
    /// off-diagonal part (other processes' columns; empty on one process), at position index.
    struct Slot {
        bool off_diagonal = false;
        HYPRE_Int index = -1;
    };

    /// The two CSR parts of this process's rows of the ParCSR matrix.
    struct Parts {
        hypre_CSRMatrix* diag;
        hypre_CSRMatrix* offd;
        const HYPRE_BigInt* offd_columns;  // global column of each off-diagonal local column
        HYPRE_BigInt first_column;

        std::int64_t row_length(std::int64_t row) const {
            return std::int64_t(hypre_CSRMatrixI(diag)[row + 1] - hypre_CSRMatrixI(diag)[row]) +
                   std::int64_t(hypre_CSRMatrixI(offd)[row + 1] - hypre_CSRMatrixI(offd)[row]);
        }
        HYPRE_BigInt column(Slot s) const {
            return s.off_diagonal ? offd_columns[hypre_CSRMatrixJ(offd)[s.index]]
                                  : first_column + hypre_CSRMatrixJ(diag)[s.index];
        }
        double& value(Slot s) const { return hypre_CSRMatrixData(s.off_diagonal ? offd : diag)[s.index]; }
    };

    Parts local_parts() const {
        hypre_ParCSRMatrix* par = static_cast<hypre_ParCSRMatrix*>(static_cast<void*>(matrix()));
        return {hypre_ParCSRMatrixDiag(par), hypre_ParCSRMatrixOffd(par), hypre_ParCSRMatrixColMapOffd(par),
                hypre_ParCSRMatrixFirstColDiag(par)};
    }

    /// slots_[k]: where entry k of @p block sits in the assembled matrix (hypre stores the
    /// diagonal first in each row and splits off other processes' columns, so the orders differ).
    void map_slots(const CsrMatrix& block) {
        const Parts parts = local_parts();
        slots_.assign(std::size_t(block.nonzeros()), Slot{});
        std::vector<std::pair<HYPRE_BigInt, Slot>> row_slots;
        for (std::int64_t row = 0; row < size_; ++row) {
            row_slots.clear();
            for (const bool off : {false, true}) {
                const hypre_CSRMatrix* part = off ? parts.offd : parts.diag;
                for (HYPRE_Int p = hypre_CSRMatrixI(part)[row]; p < hypre_CSRMatrixI(part)[row + 1]; ++p)
                    row_slots.emplace_back(parts.column(Slot{off, p}), Slot{off, p});
            }
            std::sort(row_slots.begin(), row_slots.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
            for (std::int64_t k = block.row_start[row]; k < block.row_start[row + 1]; ++k) {
                const auto at = std::lower_bound(row_slots.begin(), row_slots.end(), HYPRE_BigInt(block.col_index[k]),
                                                 [](const auto& a, HYPRE_BigInt c) { return a.first < c; });
                require_invariant(at != row_slots.end() && at->first == block.col_index[k],
                                  "AMG preconditioner: hypre dropped an entry of the pattern");
                slots_[std::size_t(k)] = at->second;
            }
        }
    }

    HYPRE_BigInt first_;
    HYPRE_BigInt size_;
    HYPRE_IJMatrix matrix_ = nullptr;
    HYPRE_IJVector rhs_ = nullptr, solution_ = nullptr;
    std::vector<HYPRE_BigInt> indices_;
    std::vector<double> zeros_;
    std::vector<Slot> slots_;   // entry k of the block -> its place in the ParCSR arrays
};

/// BoomerAMG as a preconditioner: a fixed number of V-cycles (one linear operator, as GMRES
/// needs), no convergence test; HMIS
/// coarsening with extended+i interpolation (hypre's advice for 2D/3D elliptic blocks), the
/// particle's velocity components as one node (systems AMG).
class AmgHierarchy {
public:
    AmgHierarchy(int unknowns_per_node, int cycles, HypreSystem& system) {
        check(HYPRE_BoomerAMGCreate(&solver_), "HYPRE_BoomerAMGCreate");
        HYPRE_BoomerAMGSetPrintLevel(solver_, 0);
        HYPRE_BoomerAMGSetMaxIter(solver_, cycles);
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
    AmgBlockSolver(MPI_Comm comm, std::int64_t first_row, int cycles)
        : comm_(comm), first_row_(first_row), cycles_(cycles) {
        require(cycles >= 1, "AMG preconditioner: at least one V-cycle per solve");
        require_mpi_and_hypre();
    }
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
        bool refreshed = system_ && system_->refresh_values(block);
        if (comm_ != MPI_COMM_SELF) {
            // One matrix over all processes: a new pattern on one is a new matrix on all.
            int all = refreshed ? 1 : 0;
            MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_INT, MPI_MIN, comm_);
            refreshed = all != 0;
        }
        if (!refreshed) {
            system_.reset();
            system_ = std::make_unique<HypreSystem>(comm_, HYPRE_BigInt(first_row_), HYPRE_BigInt(block.rows));
            system_->set_pattern_and_values(block);
        }
        hierarchy_ = std::make_unique<AmgHierarchy>(unknowns_per_node, cycles_, *system_);
    }

    void solve(const double* r, double* z) override {
        require_invariant(hierarchy_ != nullptr, "AMG preconditioner: solve before factor");
        const auto lock = lock_hypre();
        hierarchy_->apply(*system_, r, z);
    }

private:
    MPI_Comm comm_;
    std::int64_t first_row_;
    int cycles_;
    std::unique_ptr<HypreSystem> system_;
    std::unique_ptr<AmgHierarchy> hierarchy_;
};

}  // namespace

std::unique_ptr<BlockSolverBackend> make_amg_block_solver(int cycles) {
    return std::make_unique<AmgBlockSolver>(MPI_COMM_SELF, 0, cycles);
}

std::unique_ptr<BlockSolverBackend> make_distributed_amg_block_solver(MPI_Comm comm, std::int64_t first_row,
                                                                     int cycles) {
    return std::make_unique<AmgBlockSolver>(comm, first_row, cycles);
}

}  // namespace mesotherm
