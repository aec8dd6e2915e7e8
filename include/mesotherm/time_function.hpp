#pragma once
/// @file time_function.hpp
/// @brief A prescribed value that changes in time: piecewise-linear through knots (t_k, value_k),
///        constant before the first knot and after the last (a ramp is two knots).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Piecewise-linear function of time with values of type @p Value (double or Vec3). Empty: no
/// schedule (the owner's constant value applies).
template <class Value>
struct PiecewiseLinear {
    std::vector<double> times;   ///< strictly increasing knot times
    std::vector<Value> values;   ///< one value per knot

    /// Linear from @p from at @p start to @p to at @p start + @p duration (duration > 0).
    static PiecewiseLinear ramp(const Value& from, const Value& to, double duration, double start = 0.0) {
        return PiecewiseLinear{{start, start + duration}, {from, to}};
    }

    bool empty() const { return times.empty(); }

    /// The value at @p t (the first value before the first knot, the last after the last).
    Value value(double t) const {
        require_invariant(!empty(), "PiecewiseLinear::value of an empty schedule");
        if (t <= times.front()) return values.front();
        if (t >= times.back()) return values.back();
        const std::size_t k = segment(t);
        const double s = (t - times[k]) / (times[k + 1] - times[k]);
        return values[k] + s * (values[k + 1] - values[k]);
    }

    /// d value / dt at @p t: the slope of the segment holding t (the right-hand one at a knot),
    /// zero outside the knots.
    Value rate(double t) const {
        require_invariant(!empty(), "PiecewiseLinear::rate of an empty schedule");
        if (t < times.front() || t >= times.back()) return values.front() * 0.0;
        const std::size_t k = segment(t);
        return (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
    }

    /// Throws mesotherm::Error (prefixed with @p what) unless the knots are finite, as many as
    /// the values, and their times strictly increase.
    void validate(const std::string& what) const {
        require(times.size() == values.size(), what + ": one value per knot time");
        for (std::size_t k = 0; k < times.size(); ++k) {
            require(std::isfinite(times[k]) && finite(values[k]), what + ": knots must be finite");
            require(k == 0 || times[k] > times[k - 1], what + ": knot times must strictly increase");
        }
    }

private:
    // The k with times[k] <= t < times[k + 1] (times.front() <= t < times.back()).
    std::size_t segment(double t) const {
        const auto after = std::upper_bound(times.begin(), times.end(), t);
        return static_cast<std::size_t>(after - times.begin()) - 1;
    }
    static bool finite(double x) { return std::isfinite(x); }
    static bool finite(const Vec3& x) { return x.allFinite(); }
};

/// A scalar schedule (a reservoir temperature).
using TimeFunction = PiecewiseLinear<double>;
/// A vector schedule (a held velocity, a group force); unused components are zero.
using VectorTimeFunction = PiecewiseLinear<Vec3>;

}  // namespace mesotherm
