#include "mesotherm/physics/conduction.hpp"

#include <cmath>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"
#include "core/threading.hpp"

namespace mesotherm {

double conduction_kernel(double r, double support, double r0) {
    return compact_bump(r, support) / compact_bump(r0, support);
}

double conduction_kernel_derivative(double r, double support, double r0) {
    return compact_bump_derivative(r, support) / compact_bump(r0, support);
}

void require_particle_conductivities(const HeatParams& params, int particles) {
    require_that(params.particle_conductivity.empty() || params.particle_conductivity.size() == std::size_t(particles),
                 [&] {
                     return "conduction: particle_conductivity has " +
                            std::to_string(params.particle_conductivity.size()) + " entries for " +
                            std::to_string(particles) + " particles";
                 });
}

namespace {

/// Checks sizes and calls @p visit(i, j, d_ij, r_ij) for every pair inside the kernel.
template <typename Visit>
void for_each_bond(const HeatParams& params, double r0, const Box& box, const ConstMatrixRef& x,
                   const ConstVectorRef& T, const NeighborList& list, Visit visit) {
    params.validate();
    require(r0 > 0.0 && std::isfinite(r0), "conduction: r0 must be positive");
    require(x.rows() == box.dim && T.size() == x.cols(),
            "conduction: positions must be D x N with one temperature per particle");
    require_particle_conductivities(params, static_cast<int>(x.cols()));
    const double support = params.radius * r0;
    require_that(list.cutoff() >= support * (1.0 - 1e-12), [&] {
        return "conduction: neighbour cutoff " + std::to_string(list.cutoff()) +
               " is shorter than the conduction radius " + std::to_string(support);
    });
    for (const NeighborPair& pair : list.pairs()) {
        const Vec3 d = box.displacement(x.col(pair.i).data(), x.col(pair.j).data());
        const double r = d.norm();
        if (r < support && r > 0.0) visit(pair.i, pair.j, d, r);
    }
}

}  // namespace

void add_conduction(const HeatParams& params, double r0, const PairGeometry& pairs, const double* T,
                    double* heat) {
    const double support = params.radius * r0;
    require(pairs.range >= support * (1.0 - 1e-12),
            "conduction: the pair geometry's range is shorter than the conduction radius");
    const int n = pairs.particles;
    require_particle_conductivities(params, n);
    // Psi(r) = bump(r) / bump(r0): the bump's normalisation once, not per bond. With one
    // material the conductivity too is taken out of the bond loop.
    const bool uniform = params.particle_conductivity.empty();
    const double conductance = (uniform ? params.conductivity : 1.0) / compact_bump(r0, support);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        double q = 0.0;
        for (std::int64_t e = pairs.offsets[i]; e < pairs.offsets[i + 1]; ++e) {
            const double r = pairs.distance[e];
            if (!(r < support)) continue;
            const int j = pairs.neighbors[e];
            const double kappa = uniform ? 1.0 : params.bond_conductivity_of(i, j);
            q += kappa * compact_bump(r, support) * (T[j] - T[i]);
        }
        heat[i] += conductance * q;
    }
}

ConductionResult conduct(const HeatParams& params, double r0, const Box& box,
                         const ConstMatrixRef& positions, const ConstVectorRef& temperatures,
                         const NeighborList& neighbors, const std::vector<bool>& held) {
    require(held.empty() || static_cast<Eigen::Index>(held.size()) == temperatures.size(),
            "conduction: held mask must be empty or have one flag per particle");
    params.validate();
    require(r0 > 0.0 && std::isfinite(r0), "conduction: r0 must be positive");
    require(positions.rows() == box.dim && temperatures.size() == positions.cols(),
            "conduction: positions must be D x N with one temperature per particle");
    const double support = params.radius * r0;
    require(neighbors.cutoff() >= support * (1.0 - 1e-12),
            "conduction: neighbour cutoff " + std::to_string(neighbors.cutoff()) +
                " is shorter than the conduction radius " + std::to_string(support));
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, positions, support);
    const Vector T = temperatures;
    ConductionResult out;
    out.heat = Vector::Zero(temperatures.size());
    add_conduction(params, r0, geometry.view(), T.data(), out.heat.data());
    for (std::size_t i = 0; i < held.size(); ++i)
        if (held[i]) out.into_held += out.heat[static_cast<Eigen::Index>(i)];
    return out;
}

void add_conduction_jacobian(const HeatParams& params, double r0, const Box& box,
                             const ConstMatrixRef& positions, const ConstVectorRef& temperatures,
                             const NeighborList& neighbors, JacobianSink& sink) {
    const double support = params.radius * r0;
    const bool position_blocks_wanted = sink.wants(Output::Heat, Block::Position);
    for_each_bond(params, r0, box, positions, temperatures, neighbors,
                  [&](int i, int j, const Vec3& d, double r) {
                      // flux f = kappa Psi(r) (T_j - T_i) enters Q_i with +, Q_j with -.
                      const double kappa = params.bond_conductivity_of(i, j);
                      const double g = kappa * conduction_kernel(r, support, r0);
                      const double plus = g, minus = -g;
                      sink.add(Output::Heat, Block::Temperature, i, j, &plus);
                      sink.add(Output::Heat, Block::Temperature, i, i, &minus);
                      sink.add(Output::Heat, Block::Temperature, j, i, &plus);
                      sink.add(Output::Heat, Block::Temperature, j, j, &minus);
                      if (!position_blocks_wanted) return;
                      const double slope = kappa *
                                           conduction_kernel_derivative(r, support, r0) *
                                           (temperatures[j] - temperatures[i]) / r;
                      const Vec3 df_dxj = slope * d;  // dr/dx_j = d_ij / r
                      const Vec3 df_dxi = -df_dxj;
                      sink.add(Output::Heat, Block::Position, i, j, df_dxj.data());
                      sink.add(Output::Heat, Block::Position, i, i, df_dxi.data());
                      sink.add(Output::Heat, Block::Position, j, j, df_dxi.data());
                      sink.add(Output::Heat, Block::Position, j, i, df_dxj.data());
                  });
}

Vector effective_capacities(HeatClosure closure, const ConstVectorRef& capacities,
                            const ConstVectorRef& temperature_gradient) {
    const bool consistent = closure == HeatClosure::Consistent;
    require(!consistent || temperature_gradient.size() == capacities.size(),
            "heat closure: need one dE/dT per particle for the consistent closure");
    Vector effective = capacities;
    if (consistent) effective += temperature_gradient;
    for (Eigen::Index i = 0; i < effective.size(); ++i) {
        require(std::isfinite(effective[i]) && effective[i] > 0.0,
                "heat closure: effective heat capacity of particle " + std::to_string(i) + " is " +
                    std::to_string(effective[i]) +
                    " (must be positive; c + dE/dT under the consistent closure)");
    }
    return effective;
}

Vector temperature_rates(HeatClosure closure, const ConstVectorRef& capacities,
                         const ConstVectorRef& temperature_gradient, const ConstVectorRef& heating,
                         const ConstVectorRef& conduction) {
    require(heating.size() == capacities.size() && conduction.size() == capacities.size(),
            "heat closure: heating and conduction need one value per particle");
    const Vector effective = effective_capacities(closure, capacities, temperature_gradient);
    return ((heating + conduction).array() / effective.array()).matrix();
}

}  // namespace mesotherm
