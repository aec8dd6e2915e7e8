#pragma once
/// @file sparse.hpp
/// @brief A compressed-sparse-row matrix whose pattern is kept between pattern changes.

#include <cstdint>
#include <vector>

namespace mesotherm {

/// CSR matrix: row r holds columns col_index[row_start[r] .. row_start[r+1]) (sorted) with
/// values at the same positions. Index type matches SUNDIALS' sunindextype (int64).
struct CsrMatrix {
    std::int64_t rows = 0;                   ///< number of rows
    std::int64_t cols = 0;                   ///< number of columns
    std::vector<std::int64_t> row_start{0};  ///< rows + 1 offsets into col_index and values; last = nonzeros()
    std::vector<std::int64_t> col_index;     ///< column of each stored entry, sorted within a row
    std::vector<double> values;              ///< value of each stored entry, parallel to col_index

    /// Number of stored entries (the pattern size, explicit zeros included).
    std::int64_t nonzeros() const { return static_cast<std::int64_t>(col_index.size()); }
    /// y = A x.
    void multiply(const double* x, double* y) const;
    /// Position of (row, col) in values, or -1 when it is not in the pattern.
    std::int64_t find(std::int64_t row, std::int64_t col) const;
};

}  // namespace mesotherm
