#include "physics/terms/wall_term.hpp"

#include <cmath>
#include <string>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

// h and dh/dx of particle i from a plane wall (unit normal); its Hessian is zero.
SurfaceDistance plane_distance(const TermState& state, const WallParams& wall, int i) {
    SurfaceDistance d;
    for (int axis = 0; axis < state.x.rows(); ++axis) {
        d.value += (state.x(axis, i) - wall.point[axis] - wall.velocity[axis] * state.t) * wall.normal[axis];
        d.gradient[axis] = wall.normal[axis];
    }
    return d;
}

// h, dh/dx and d2h/dx2 of particle i from a shape wall: the signed distance of the particle
// from the translated shape's surface, positive on the side the particles are kept on. Along a
// periodic axis the position is folded into the box, where the shape lies (a translation by
// whole periods: the derivatives are unchanged).
SurfaceDistance shape_distance(const TermState& state, const WallParams& wall, const Box& box, int i) {
    Vec3 x = Vec3::Zero();  // the particle in the frame where the shape is at rest
    for (int axis = 0; axis < state.x.rows(); ++axis) {
        x[axis] = state.x(axis, i) - wall.velocity[axis] * state.t;
        if (box.periodic(axis)) x[axis] -= box.length(axis) * std::floor((x[axis] - box.lo[axis]) / box.length(axis));
    }
    SurfaceDistance d = wall.shape->signed_distance(x);
    if (wall.side == WallSide::Inside) {
        d.value = -d.value;
        d.gradient = -d.gradient;
        d.hessian = -d.hessian;
    }
    return d;
}

}  // namespace

WallTerm::WallTerm(std::vector<WallParams> walls, std::vector<int> ids, const Box& box)
    : walls_(std::move(walls)), ids_(std::move(ids)), box_(box) {
    for (WallParams& wall : walls_) {
        wall.validate();
        wall.normal.normalize();
    }
}

SurfaceDistance WallTerm::distance(const TermState& state, const WallParams& wall, int i) const {
    const SurfaceDistance d = wall.shape ? shape_distance(state, wall, box_, i) : plane_distance(state, wall, i);
    if (wall.potential == WallPotential::Lj93 && d.value <= 0.0) {
        // Infinite energy behind a 9-3 wall: a trial state there comes from a step too large.
        throw StepTooLarge("wall: particle " + std::to_string(ids_.empty() ? i : ids_[std::size_t(i)]) +
                           " is on or behind a lj93 wall (distance " + std::to_string(d.value) + ")");
    }
    return d;
}

void WallTerm::evaluate(const TermState& state, TermOutputs& out) {
    for (const WallParams& wall : walls_) {
        for (int i = 0; i < static_cast<int>(state.x.cols()); ++i) {
            const SurfaceDistance h = distance(state, wall, i);
            if (h.value >= wall.cutoff) continue;
            const WallEnergy e = wall.energy(h.value);
            for (int axis = 0; axis < state.x.rows(); ++axis) out.force(axis, i) -= e.slope * h.gradient[axis];
            if (i < state.owned) out.potential_energy += e.energy;
        }
    }
}

void WallTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    if (!sink.wants(Output::Force, Block::Position)) return;
    const int dim = static_cast<int>(state.x.rows());
    double block[9];
    for (const WallParams& wall : walls_) {
        for (int i = 0; i < static_cast<int>(state.x.cols()); ++i) {
            const SurfaceDistance h = distance(state, wall, i);
            if (h.value >= wall.cutoff) continue;
            const WallEnergy e = wall.energy(h.value);
            for (int c = 0; c < dim; ++c)
                for (int r = 0; r < dim; ++r)
                    block[c * dim + r] = -e.curvature * h.gradient[r] * h.gradient[c] - e.slope * h.hessian(r, c);
            sink.add(Output::Force, Block::Position, i, i, block);
        }
    }
}

void WallTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    const int dim = static_cast<int>(state.x.rows());
    for (const WallParams& wall : walls_) {
        for (int i = 0; i < static_cast<int>(state.x.cols()); ++i) {
            const SurfaceDistance h = distance(state, wall, i);
            if (h.value >= wall.cutoff) continue;
            Vec3 dx = Vec3::Zero();
            for (int axis = 0; axis < dim; ++axis) dx[axis] = direction.dx(axis, i);
            const WallEnergy e = wall.energy(h.value);
            const Vec3 change = -e.curvature * h.gradient.dot(dx) * h.gradient - e.slope * (h.hessian * dx);
            for (int axis = 0; axis < dim; ++axis) d.force(axis, i) += change[axis];
        }
    }
}

double WallTerm::external_power(const TermState& state) const {
    double power = 0.0;
    for (const WallParams& wall : walls_) {
        if (wall.velocity.isZero(0.0)) continue;
        for (int i = 0; i < state.owned; ++i) {
            const SurfaceDistance h = distance(state, wall, i);
            // F_i . w with F_i = -U'(h) grad h
            if (h.value < wall.cutoff) power -= wall.energy(h.value).slope * h.gradient.dot(wall.velocity);
        }
    }
    return power;
}

}  // namespace mesotherm
