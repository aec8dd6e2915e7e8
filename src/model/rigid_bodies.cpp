#include "model/rigid_bodies.hpp"

#include <algorithm>

#include "mesotherm/error.hpp"

namespace mesotherm {

RigidBodies::RigidBodies(const System& system, const std::vector<GroupCondition>& conditions,
                         const std::vector<int>& velocity_holder)
    : dim_(system.dim()) {
    const int n = system.size();
    std::vector<int> in_body(std::size_t(n), -1);  // condition of the rigid group holding each particle
    for (std::size_t k = 0; k < conditions.size(); ++k) {
        const GroupCondition& c = conditions[k];
        if (!c.rigid) continue;
        const std::string name = "group '" + c.group + "'";
        RigidBody body;
        for (int axis = 0; axis < dim_; ++axis) body.axes[std::size_t(axis)] = c.rigid_on(axis);
        require(std::find(body.axes.begin(), body.axes.end(), true) != body.axes.end(),
                name + ": rigid on no axis of the system (every rigid axis is held)");
        body.members = system.group(c.group).members;
        std::sort(body.members.begin(), body.members.end());
        if (body.members.empty()) continue;  // no body to move (a model of a few particles, as for a range probe)
        for (int i : body.members) {
            if (in_body[std::size_t(i)] >= 0)
                throw Error(name + ": particle " + std::to_string(i) + " is also in rigid group '" +
                            conditions[std::size_t(in_body[std::size_t(i)])].group + "'");
            in_body[std::size_t(i)] = static_cast<int>(k);
            for (int axis = 0; axis < dim_; ++axis) {
                const int holder = velocity_holder[std::size_t(i) * dim_ + axis];
                if (body.axes[std::size_t(axis)] && holder >= 0)
                    throw Error(name + ": group '" + conditions[std::size_t(holder)].group + "' holds the velocity of "
                                "member " + std::to_string(i) + " on rigid axis " + std::to_string(axis));
            }
            body.mass += system.masses()[i];
        }
        body.leader = body.members.front();
        bodies_.push_back(std::move(body));
    }
    if (bodies_.empty()) return;
    body_.assign(std::size_t(n) * dim_, -1);
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        for (int i : bodies_[b].members)
            for (int axis = 0; axis < dim_; ++axis)
                if (bodies_[b].axes[std::size_t(axis)]) body_[std::size_t(i) * dim_ + axis] = static_cast<int>(b);
}

Matrix RigidBodies::accelerations(const Matrix& force) const {
    Matrix a = Matrix::Zero(dim_, Eigen::Index(bodies_.size()));
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        const RigidBody& body = bodies_[b];
        for (int axis = 0; axis < dim_; ++axis) {
            if (!body.axes[std::size_t(axis)]) continue;
            double sum = 0.0;
            for (int i : body.members) sum += force(axis, i);
            a(axis, Eigen::Index(b)) = sum / body.mass;
        }
    }
    return a;
}

void RigidBodies::set_member_rates(const Matrix& force, MatrixMap rates) const {
    if (empty()) return;
    const Matrix a = accelerations(force);
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        for (int i : bodies_[b].members)
            for (int axis = 0; axis < dim_; ++axis)
                if (bodies_[b].axes[std::size_t(axis)]) rates(axis, i) = a(axis, Eigen::Index(b));
}

void RigidBodies::equalize(const Vector& masses, MatrixMap velocities) const {
    for (const RigidBody& body : bodies_) {
        Vec3 momentum = Vec3::Zero();
        for (int i : body.members) momentum.head(dim_) += masses[i] * velocities.col(i);
        for (int i : body.members)
            for (int axis = 0; axis < dim_; ++axis)
                if (body.axes[std::size_t(axis)]) velocities(axis, i) = momentum[axis] / body.mass;
    }
}

void RigidBodies::merge_neighbourhoods(Neighbourhoods& hoods) const {
    if (empty()) return;
    const int n = hoods.particles();
    std::vector<std::vector<int>> merged(bodies_.size());
    std::vector<int> body_of_particle(std::size_t(n), -1);
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        std::vector<int>& hood = merged[b];
        for (int i : bodies_[b].members) {
            body_of_particle[std::size_t(i)] = static_cast<int>(b);
            hood.insert(hood.end(), hoods.members.begin() + hoods.start[i], hoods.members.begin() + hoods.start[i + 1]);
        }
        std::sort(hood.begin(), hood.end());
        hood.erase(std::unique(hood.begin(), hood.end()), hood.end());
    }
    Neighbourhoods out;
    out.start.assign(1, 0);
    for (int i = 0; i < n; ++i) {
        const int b = body_of_particle[std::size_t(i)];
        if (b >= 0)
            out.members.insert(out.members.end(), merged[std::size_t(b)].begin(), merged[std::size_t(b)].end());
        else
            out.members.insert(out.members.end(), hoods.members.begin() + hoods.start[i],
                               hoods.members.begin() + hoods.start[i + 1]);
        out.start.push_back(std::int64_t(out.members.size()));
    }
    hoods = std::move(out);
}

}  // namespace mesotherm
