#pragma once
// Internal: which process owns which particle (spatial domain decomposition).

#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Position @p x on @p axis folded into the box when the axis is periodic (unchanged when free).
double folded_coordinate(const Box& box, int axis, double x);

/// The owner rank (0 .. ranks - 1) of every particle (column of @p x, D x N): recursive
/// coordinate bisection. Each cut runs across the longest extent of its part (folded into the
/// box on periodic axes) and splits the particles in proportion to the ranks on either side,
/// so counts differ by at most one per level. Ties are broken by particle index: the result
/// depends on the positions alone, and every rank computes the same from the same input.
/// Throws mesotherm::Error when there are fewer particles than ranks.
std::vector<int> bisect_by_count(const Box& box, const Matrix& x, int ranks);

}  // namespace mesotherm
