#pragma once
// Private: the rigid groups of a model (GroupCondition::rigid). On a rigid axis every member's
// velocity rate is the body's acceleration, (sum over members of F_axis) / (sum of their masses),
// so the members' velocity components stay equal and the group translates as one.

#include <array>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/types.hpp"
#include "model/neighbourhoods.hpp"

namespace mesotherm {

/// One rigid group: its members and the axes it moves as one on.
struct RigidBody {
    std::vector<int> members;       // sorted particle indices
    double mass = 0.0;              // sum of the members' masses
    std::array<bool, 3> axes{};     // rigid_on(axis) of its condition
    int leader = -1;                // the member whose Jacobian row is assembled (the others copy it)
};

class RigidBodies {
public:
    RigidBodies() = default;
    /// The rigid groups of @p conditions. @p velocity_holder (D x N, the condition holding each
    /// component, -1: free) must leave their rigid axes free. Throws mesotherm::Error naming the
    /// group when a particle is in two rigid groups or another condition holds a rigid axis.
    RigidBodies(const System& system, const std::vector<GroupCondition>& conditions,
                const std::vector<int>& velocity_holder);

    bool empty() const { return bodies_.empty(); }
    const std::vector<RigidBody>& bodies() const { return bodies_; }
    /// The body whose rigid axis @p axis particle @p i moves on, or -1.
    int body_of(int i, int axis) const { return empty() ? -1 : body_[std::size_t(i) * dim_ + axis]; }

    /// Each body's acceleration on its rigid axes (D x bodies; 0 on the others): sum of @p force
    /// over its members / its mass.
    Matrix accelerations(const Matrix& force) const;
    /// Writes each body's acceleration into its members' rigid components of @p rates (D x N).
    void set_member_rates(const Matrix& force, MatrixMap rates) const;
    /// Sets the members' rigid components of @p velocities to their body's mass-weighted mean.
    void equalize(const Vector& masses, MatrixMap velocities) const;
    /// Gives every member of a body the union of the members' neighbourhoods (its Jacobian rows
    /// then hold the sum of the members' force rows, column for column).
    void merge_neighbourhoods(Neighbourhoods& hoods) const;

private:
    int dim_ = 0;
    std::vector<RigidBody> bodies_;
    std::vector<int> body_;  // D x N: body of each component, -1: none
};

}  // namespace mesotherm
