// A scalar block shared by the D velocity components, applied component by component.

#include "linear/block_solver.hpp"

namespace mesotherm {

void solve_by_component(BlockSolverBackend& scalar, int dim, int particles, const double* r, double* z,
                        std::vector<double>& scratch) {
    scratch.resize(2 * std::size_t(particles));
    double* in = scratch.data();
    double* out = in + particles;
    for (int c = 0; c < dim; ++c) {
        for (int i = 0; i < particles; ++i) in[i] = r[std::size_t(i) * dim + c];
        scalar.solve(in, out);
        for (int i = 0; i < particles; ++i) z[std::size_t(i) * dim + c] = out[i];
    }
}

}  // namespace mesotherm
