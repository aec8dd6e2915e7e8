// Exact block solves by Eigen's supernodal sparse LU.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "linear/block_solver.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

using ColumnMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

class SparseLuBlockSolver final : public BlockSolverBackend {
public:
    void factor(const CsrMatrix& block, int) override {
        const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, std::int64_t>> rows(
            block.rows, block.cols, block.nonzeros(), block.row_start.data(), block.col_index.data(),
            block.values.data());
        const ColumnMatrix columns(rows);
        lu_.analyzePattern(columns);
        lu_.factorize(columns);
        require(lu_.info() == Eigen::Success, "sparse LU failed: " + lu_.lastErrorMessage());
        size_ = block.rows;
    }

    void solve(const double* r, double* z) override {
        Eigen::Map<Eigen::VectorXd>(z, size_) = lu_.solve(Eigen::Map<const Eigen::VectorXd>(r, size_));
    }

private:
    Eigen::SparseLU<ColumnMatrix> lu_;
    std::int64_t size_ = 0;
};

}  // namespace

std::unique_ptr<BlockSolverBackend> make_sparse_lu_block_solver() { return std::make_unique<SparseLuBlockSolver>(); }

}  // namespace mesotherm
