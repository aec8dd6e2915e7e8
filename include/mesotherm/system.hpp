#pragma once
/// @file system.hpp
/// @brief What is simulated: particles (position, velocity, temperature, mass), the box and named groups.

#include <string>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// An axis-aligned region; a particle is inside when lo <= x <= hi on each of the first dim axes.
struct Region {
    Vec3 lo = Vec3::Constant(-1e300);  ///< lower corner (default: unbounded)
    Vec3 hi = Vec3::Constant(1e300);   ///< upper corner (default: unbounded)
    /// True when point @p x (dim entries) lies inside.
    bool contains(const double* x, int dim) const;
};

/// A named set of particle indices (sorted, unique).
struct Group {
    std::string name;          ///< name used by group conditions and add_group/group
    std::vector<int> members;  ///< particle indices (columns of the arrays), sorted, unique
};

/// Particles in a box. Arrays are column-major D x N (see types.hpp).
class System {
public:
    /// An empty system in @p box.
    explicit System(const Box& box);
    /// Particles at @p positions (D x N) in @p box, at rest, unit mass, temperature 0.
    System(const Box& box, const Matrix& positions);
    /// A perfect crystal from @p spec.
    static System from_lattice(const LatticeSpec& spec);

    int dim() const { return box_.dim; }  ///< D, 2 or 3 (from the box)
    int size() const { return static_cast<int>(positions_.cols()); }  ///< N, the number of particles
    const Box& box() const { return box_; }  ///< bounds and boundary kinds

    const Matrix& positions() const { return positions_; }    ///< D x N positions (unwrapped)
    const Matrix& velocities() const { return velocities_; }  ///< D x N velocities
    const Vector& temperatures() const { return temperatures_; }  ///< N temperatures (>= 0)
    const Vector& masses() const { return masses_; }  ///< N masses (> 0)
    Matrix& positions() { return positions_; }    ///< D x N positions, writable (keep the size)
    Matrix& velocities() { return velocities_; }  ///< D x N velocities, writable (keep the size)
    Vector& temperatures() { return temperatures_; }  ///< N temperatures, writable (keep the size)
    Vector& masses() { return masses_; }  ///< N masses, writable (keep the size)

    /// Sets every mass to @p mass (must be positive).
    void set_uniform_mass(double mass);
    /// Sets every temperature to @p temperature (must be non-negative).
    void set_uniform_temperature(double temperature);

    /// Adds (or replaces) group @p name holding the particles inside @p region; returns it.
    const Group& add_group(const std::string& name, const Region& region);
    /// Adds (or replaces) group @p name holding @p members.
    const Group& add_group(const std::string& name, std::vector<int> members);
    /// The group called @p name; throws mesotherm::Error if there is none.
    const Group& group(const std::string& name) const;
    /// Every group, in the order added.
    const std::vector<Group>& groups() const { return groups_; }

    /// Throws mesotherm::Error on inconsistent sizes, non-finite values, non-positive
    /// masses, negative temperatures, or two particles closer than @p min_distance.
    void validate(double min_distance = 0.0) const;

private:
    Box box_;
    Matrix positions_;
    Matrix velocities_;
    Vector temperatures_;
    Vector masses_;
    std::vector<Group> groups_;
};

}  // namespace mesotherm
