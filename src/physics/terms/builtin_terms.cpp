// The built-in terms as factories: the one place a built-in term is added to every model.
#include "mesotherm/term_factory.hpp"

#include "mesotherm/error.hpp"
#include "physics/terms/conduction_term.hpp"
#include "physics/terms/conservative_term.hpp"
#include "physics/terms/dissipation_term.hpp"
#include "physics/terms/kinematics_term.hpp"
#include "physics/terms/load_term.hpp"
#include "physics/terms/wall_term.hpp"

namespace mesotherm {
namespace {

std::unique_ptr<Term> conservative(const TermContext& c) {
    return std::make_unique<ConservativeTerm>(c.options.potential, c.system.dim());
}

std::unique_ptr<Term> dissipation(const TermContext& c) {
    const ModelOptions& o = c.options;
    if (!o.dissipates()) return nullptr;
    const ConservativeTerm* weights_from = find_built_term<ConservativeTerm>(c);
    require_invariant(weights_from != nullptr, "the dissipation term is built after the conservative term");
    return std::make_unique<DissipationTerm>(o.dissipation, o.heat.heating, o.potential.r0, o.potential.V0,
                                             *weights_from);
}

std::unique_ptr<Term> conduction(const TermContext& c) {
    if (!c.options.conducts()) return nullptr;
    return std::make_unique<ConductionTerm>(c.options.heat, c.options.potential.r0);
}

/// The components no condition holds: 1 free, 0 held (a later condition may hold more axes).
Matrix free_components(const TermContext& c) {
    const int dim = c.system.dim();
    Matrix free = Matrix::Ones(dim, c.system.size());
    for (const GroupCondition& condition : c.options.conditions) {
        if (!condition.hold_velocity) continue;
        for (int i : c.system.group(condition.group).members)
            for (int axis = 0; axis < dim; ++axis)
                if (condition.hold_axes[std::size_t(axis)]) free(axis, i) = 0.0;
    }
    return free;
}

/// The [[group]] forces (constant or scheduled) and the body force m_i g, on free components.
std::unique_ptr<Term> loads(const TermContext& c) {
    const int dim = c.system.dim();
    Matrix free = free_components(c);
    Matrix force = Matrix::Zero(dim, c.system.size());
    std::vector<LoadTerm::ScheduledLoad> scheduled;
    for (const GroupCondition& condition : c.options.conditions) {
        if (!condition.has_force()) continue;
        const std::vector<int>& members = c.system.group(condition.group).members;
        if (!condition.force_schedule.empty()) {
            scheduled.push_back({condition.force_schedule, members});
            continue;
        }
        for (int i : members) force.col(i) += condition.force.head(dim);
    }
    const Vector& masses = c.system.masses();
    for (int i = 0; i < c.system.size(); ++i) force.col(i) += masses[i] * c.options.gravity.head(dim);
    force = force.cwiseProduct(free);
    if (force.isZero(0.0) && scheduled.empty()) return nullptr;
    return std::make_unique<LoadTerm>(std::move(force), std::move(free), std::move(scheduled));
}

/// The [[wall]] potentials, each fitting the box (check_wall_fits).
std::unique_ptr<Term> walls(const TermContext& c) {
    if (c.options.walls.empty()) return nullptr;
    for (const WallParams& wall : c.options.walls) check_wall_fits(wall, c.system.box());
    return std::make_unique<WallTerm>(c.options.walls, c.particle_ids, c.system.box());
}

std::unique_ptr<Term> kinematics(const TermContext& c) {
    return std::make_unique<KinematicsTerm>(c.options.implicit_kinematics ? SplitPart::Implicit : SplitPart::Explicit);
}

}  // namespace

std::vector<TermFactory> builtin_term_factories() { return {conservative, dissipation, conduction, loads, walls, kinematics}; }

}  // namespace mesotherm
