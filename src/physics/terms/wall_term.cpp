#include "physics/terms/wall_term.hpp"

#include <string>

#include "mesotherm/error.hpp"

namespace mesotherm {

WallTerm::WallTerm(std::vector<WallParams> walls, std::vector<int> ids) : walls_(std::move(walls)), ids_(std::move(ids)) {
    for (WallParams& wall : walls_) {
        wall.validate();
        wall.normal.normalize();
    }
}

double WallTerm::distance(const TermState& state, const WallParams& wall, int i) const {
    double h = 0.0;
    for (int axis = 0; axis < state.x.rows(); ++axis)
        h += (state.x(axis, i) - wall.point[axis] - wall.velocity[axis] * state.t) * wall.normal[axis];
    if (wall.potential == WallPotential::Lj93 && h <= 0.0) {
        // Infinite energy behind a 9-3 wall: a trial state there comes from a step too large.
        throw StepTooLarge("wall: particle " + std::to_string(ids_.empty() ? i : ids_[std::size_t(i)]) +
                           " is on or behind a lj93 wall (distance " + std::to_string(h) + ")");
    }
    return h;
}

void WallTerm::evaluate(const TermState& state, TermOutputs& out) {
    for (const WallParams& wall : walls_) {
        for (int i = 0; i < static_cast<int>(state.x.cols()); ++i) {
            const double h = distance(state, wall, i);
            if (h >= wall.cutoff) continue;
            const WallEnergy e = wall.energy(h);
            for (int axis = 0; axis < state.x.rows(); ++axis) out.force(axis, i) -= e.slope * wall.normal[axis];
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
            const double h = distance(state, wall, i);
            if (h >= wall.cutoff) continue;
            const double k = wall.energy(h).curvature;
            for (int c = 0; c < dim; ++c)
                for (int r = 0; r < dim; ++r) block[c * dim + r] = -k * wall.normal[r] * wall.normal[c];
            sink.add(Output::Force, Block::Position, i, i, block);
        }
    }
}

void WallTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    const int dim = static_cast<int>(state.x.rows());
    for (const WallParams& wall : walls_) {
        for (int i = 0; i < static_cast<int>(state.x.cols()); ++i) {
            const double h = distance(state, wall, i);
            if (h >= wall.cutoff) continue;
            double along = 0.0;  // n . dx_i
            for (int axis = 0; axis < dim; ++axis) along += wall.normal[axis] * direction.dx(axis, i);
            const double k = wall.energy(h).curvature;
            for (int axis = 0; axis < dim; ++axis) d.force(axis, i) -= k * along * wall.normal[axis];
        }
    }
}

double WallTerm::external_power(const TermState& state) const {
    const int dim = static_cast<int>(state.x.rows());
    double power = 0.0;
    for (const WallParams& wall : walls_) {
        if (wall.velocity.isZero(0.0)) continue;
        double normal_speed = 0.0;  // w . n
        for (int axis = 0; axis < dim; ++axis) normal_speed += wall.velocity[axis] * wall.normal[axis];
        for (int i = 0; i < state.owned; ++i) {
            const double h = distance(state, wall, i);
            if (h < wall.cutoff) power -= wall.energy(h).slope * normal_speed;  // F_i . w
        }
    }
    return power;
}

}  // namespace mesotherm
