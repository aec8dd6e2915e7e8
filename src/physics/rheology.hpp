#pragma once
// Private: the rheology of the dissipation function, Q(S) = eta |dev S|^2 + (zeta/2) (tr S)^2, its
// stress and its friction blocks, shared by the evaluation, the Jacobian and the row assembly.

#include <Eigen/Dense>

#include "mesotherm/physics/dissipation_params.hpp"

namespace mesotherm {

/// Q(S), sigma = dQ/dS and the blocks of C for strain rate S in Dim dimensions.
template <int Dim>
struct Rheology {
    using Mat = Eigen::Matrix<double, Dim, Dim>;
    using Vec = Eigen::Matrix<double, Dim, 1>;

    double eta;
    double zeta;

    double form(const Mat& S) const {
        const double tr = S.trace();
        const Mat dev = S - (tr / Dim) * Mat::Identity();
        return eta * dev.squaredNorm() + 0.5 * zeta * tr * tr;
    }
    /// sigma is linear in S, so it also maps a strain-rate change to a stress change.
    Mat stress(const Mat& S) const {
        const double tr = S.trace();
        return 2.0 * eta * (S - (tr / Dim) * Mat::Identity()) + zeta * tr * Mat::Identity();
    }
    /// Block (s, t) of C per unit weight: d^2 Q / dv_s dv_t, for stencil coefficients c_s, c_t.
    Mat block(const Vec& cs, const Vec& ct) const {
        return eta * (cs.dot(ct) * Mat::Identity() + ct * cs.transpose()) + (zeta - 2.0 * eta / Dim) * cs * ct.transpose();
    }
};

/// The rheology of particle @p i: its own (eta, zeta) when particles differ in material.
template <int Dim>
Rheology<Dim> rheology_of(const DissipationParams& p, int i) {
    if (p.particle_eta.empty()) return {p.eta, p.zeta};
    return {p.particle_eta[std::size_t(i)], p.particle_zeta[std::size_t(i)]};
}

}  // namespace mesotherm
