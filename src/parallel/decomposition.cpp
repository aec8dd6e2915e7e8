#include "parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

struct Bisection {
    const Box& box;
    const Matrix& x;
    std::vector<int>& owner;

    double coordinate(int particle, int axis) const { return folded_coordinate(box, axis, x(axis, particle)); }

    int longest_axis(const int* begin, const int* end) const {
        int best = 0;
        double best_extent = -1.0;
        for (int axis = 0; axis < box.dim; ++axis) {
            double lo = INFINITY, hi = -INFINITY;
            for (const int* p = begin; p != end; ++p) {
                const double c = coordinate(*p, axis);
                lo = std::min(lo, c);
                hi = std::max(hi, c);
            }
            if (hi - lo > best_extent) best = axis, best_extent = hi - lo;
        }
        return best;
    }

    void split(int* begin, int* end, int first_rank, int ranks) {
        if (ranks == 1) {
            for (int* p = begin; p != end; ++p) owner[*p] = first_rank;
            return;
        }
        const int axis = longest_axis(begin, end);
        const int left_ranks = ranks / 2;
        const auto count = end - begin;
        const auto left_count = static_cast<std::ptrdiff_t>(std::llround(double(count) * left_ranks / ranks));
        int* middle = begin + left_count;
        std::nth_element(begin, middle, end, [&](int a, int b) {
            const double ca = coordinate(a, axis), cb = coordinate(b, axis);
            return ca < cb || (ca == cb && a < b);
        });
        split(begin, middle, first_rank, left_ranks);
        split(middle, end, first_rank + left_ranks, ranks - left_ranks);
    }
};

}  // namespace

double folded_coordinate(const Box& box, int axis, double x) {
    if (!box.periodic(axis)) return x;
    const double length = box.length(axis);
    double folded = std::fmod(x - box.lo[axis], length);
    if (folded < 0.0) folded += length;
    return box.lo[axis] + folded;
}

std::vector<int> bisect_by_count(const Box& box, const Matrix& x, int ranks) {
    const int n = static_cast<int>(x.cols());
    require(ranks >= 1, "domain decomposition: needs at least one process");
    require(n >= ranks, fmt::format("domain decomposition: {} particles cannot be shared by {} processes (each "
                                    "needs at least one)",
                                    n, ranks));
    std::vector<int> owner(n, 0), order(n);
    std::iota(order.begin(), order.end(), 0);
    Bisection bisection{box, x, owner};
    bisection.split(order.data(), order.data() + n, 0, ranks);
    return owner;
}

}  // namespace mesotherm
