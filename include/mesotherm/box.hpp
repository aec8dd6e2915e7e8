#pragma once
/// @file box.hpp
/// @brief The simulation box: bounds and per-axis boundary kind, with minimum-image displacements.

#include <array>
#include <cmath>
#include <string>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Boundary kind of one axis.
enum class Boundary { Free, Periodic };

/// The names of the boundary kinds (case key system.boundary, Python Box and System); H5MD files
/// spell them their own way (src/io/h5md_names.hpp).
inline constexpr EnumName<Boundary> boundary_names[] = {{Boundary::Periodic, "periodic"}, {Boundary::Free, "free"}};
/// The name of @p boundary in boundary_names.
std::string to_string(Boundary boundary);
/// The value named @p name in boundary_names; throws mesotherm::Error listing the known names.
Boundary parse_boundary(const std::string& name);

/// An axis-aligned box in D = 2 or 3 dimensions. Positions are stored unwrapped; only
/// displacements are folded back by the minimum-image convention on periodic axes.
struct Box {
    int dim = 2;                                               ///< 2 or 3
    Vec3 lo = Vec3::Zero();                                    ///< lower corner
    Vec3 hi = Vec3::Ones();                                    ///< upper corner
    /// Boundary kind of each axis; entries past dim are unused.
    std::array<Boundary, 3> boundary{Boundary::Free, Boundary::Free, Boundary::Free};

    /// Edge length along @p axis.
    double length(int axis) const { return hi[axis] - lo[axis]; }
    /// True when @p axis is periodic.
    bool periodic(int axis) const { return boundary[axis] == Boundary::Periodic; }
    /// Folds displacement @p d (first dim entries used) to its minimum image in place.
    void minimum_image(double* d) const;
    /// x_j - x_i folded to the minimum image; entries past dim are zero.
    Vec3 displacement(const double* x_i, const double* x_j) const;
    /// Volume (area in 2D) of the box.
    double volume() const;
    /// Throws mesotherm::Error unless dim is 2 or 3 and every edge is positive.
    void validate() const;
};

// Defined here: every pair loop calls them.
inline void Box::minimum_image(double* d) const {
    for (int a = 0; a < dim; ++a) {
        if (!periodic(a)) continue;
        const double edge = length(a);
        if (std::abs(d[a]) > 0.5 * edge) d[a] -= edge * std::nearbyint(d[a] / edge);
    }
}

inline Vec3 Box::displacement(const double* x_i, const double* x_j) const {
    Vec3 d = Vec3::Zero();
    for (int a = 0; a < dim; ++a) d[a] = x_j[a] - x_i[a];
    minimum_image(d.data());
    return d;
}

}  // namespace mesotherm
