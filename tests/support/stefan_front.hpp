#pragma once
// The one-phase Stefan problem's pieces the hot-wall melting tests share (2D and 3D): the law's
// lambda, the lattice's layers normal to the wall, the melt front between them and the
// least-squares fit s = s0 + B sqrt(t).

#include <vector>

#include "mesotherm/types.hpp"

namespace mesotherm::testing {

/// The root of lambda exp(lambda^2) erf(lambda) = St / sqrt(pi), by bisection (the left side
/// increases from 0).
double stefan_lambda(double stefan_number);

/// Layers of the initial lattice normal to @p axis: particle indices grouped by their initial
/// coordinate along it (to 1e-3), lowest first.
std::vector<std::vector<int>> layers_along(const Matrix& positions, int axis);

/// Where the layer-mean temperature first falls below @p Tm, going up from the wall, linearly
/// interpolated between layer heights (along @p axis); measured from the top layer of the wall
/// (the first @p wall_layers layers). NaN when no layer is below Tm.
double front_position(const std::vector<std::vector<int>>& layers, int wall_layers, int axis, const Matrix& x,
                      const Vector& T, double Tm);

/// The least-squares line s = offset + slope sqrt(t) through (t_k, s_k).
struct RootTimeFit {
    double offset = 0.0;
    double slope = 0.0;
};
RootTimeFit fit_root_time(const std::vector<double>& t, const std::vector<double>& s);

}  // namespace mesotherm::testing
