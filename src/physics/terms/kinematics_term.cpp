#include "physics/terms/kinematics_term.hpp"

namespace mesotherm {

TermParts KinematicsTerm::parts() const {
    TermParts p;
    p.position_rate = part_;
    return p;
}

void KinematicsTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    const int dim = static_cast<int>(state.x.rows());
    static constexpr double identity3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    static constexpr double identity2[4] = {1, 0, 0, 1};
    const double* identity = dim == 2 ? identity2 : identity3;
    for (Eigen::Index i = 0; i < state.x.cols(); ++i)
        sink.add(Output::PositionRate, Block::Velocity, static_cast<int>(i), static_cast<int>(i), identity);
}

}  // namespace mesotherm
