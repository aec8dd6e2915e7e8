#include "physics/terms/conduction_term.hpp"

#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

/// dQ_i = sum_j kappa [Psi(r) (dT_j - dT_i) + Psi'(r) (T_j - T_i) d.(dx_j - dx_i) / r], owner computes.
template <int Dim>
void conduction_product(const HeatParams& params, double conductance, double support, const PairGeometry& g,
                        const double* T, const double* dx, const double* dT, double* dheat) {
    const bool uniform = params.particle_conductivity.empty();
    const int n = g.particles;
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        double q = 0.0;
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (!(r < support)) continue;
            const int j = g.neighbors[e];
            const double* d = g.displacement + e * Dim;
            double dr = 0.0;
            for (int a = 0; a < Dim; ++a) dr += d[a] * (dx[std::int64_t(j) * Dim + a] - dx[std::int64_t(i) * Dim + a]);
            const double kappa = uniform ? 1.0 : params.bond_conductivity_of(i, j);
            q += kappa * (compact_bump(r, support) * (dT[j] - dT[i]) +
                          compact_bump_derivative(r, support) * (T[j] - T[i]) * dr / r);
        }
        dheat[i] += conductance * q;
    }
}

}  // namespace

ConductionTerm::ConductionTerm(const HeatParams& params, double r0) : params_(params), r0_(r0) { params_.validate(); }

TermParts ConductionTerm::parts() const {
    TermParts p;
    p.heat = SplitPart::Implicit;
    return p;
}

void ConductionTerm::evaluate(const TermState& state, TermOutputs& out) {
    add_conduction(params_, r0_, state.pairs, state.T.data(), out.heat.data());
}

void ConductionTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    add_conduction_jacobian(params_, r0_, state.box, state.x, state.T, state.list, sink);
}

void ConductionTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    const double support = params_.radius * r0_;
    require_particle_conductivities(params_, state.pairs.particles);
    const bool uniform = params_.particle_conductivity.empty();
    const double conductance = (uniform ? params_.conductivity : 1.0) / compact_bump(r0_, support);
    if (state.pairs.dim == 2)
        conduction_product<2>(params_, conductance, support, state.pairs, state.T.data(), direction.dx.data(),
                              direction.dT.data(), d.heat.data());
    else
        conduction_product<3>(params_, conductance, support, state.pairs, state.T.data(), direction.dx.data(),
                              direction.dT.data(), d.heat.data());
}

}  // namespace mesotherm
