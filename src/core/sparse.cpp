#include "mesotherm/sparse.hpp"

#include <algorithm>

namespace mesotherm {

void CsrMatrix::multiply(const double* x, double* y) const {
    for (std::int64_t r = 0; r < rows; ++r) {
        double sum = 0.0;
        for (std::int64_t k = row_start[r]; k < row_start[r + 1]; ++k) sum += values[k] * x[col_index[k]];
        y[r] = sum;
    }
}

std::int64_t CsrMatrix::find(std::int64_t row, std::int64_t col) const {
    const auto first = col_index.begin() + row_start[row];
    const auto last = col_index.begin() + row_start[row + 1];
    const auto it = std::lower_bound(first, last, col);
    return (it != last && *it == col) ? std::int64_t(it - col_index.begin()) : -1;
}

}  // namespace mesotherm
