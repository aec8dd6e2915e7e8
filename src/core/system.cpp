#include "mesotherm/system.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"

namespace mesotherm {

bool Region::contains(const double* x, int dim) const {
    for (int a = 0; a < dim; ++a) {
        if (x[a] < lo[a] || x[a] > hi[a]) return false;
    }
    return true;
}

System::System(const Box& box) : System(box, Matrix(box.dim, 0)) {}

System::System(const Box& box, const Matrix& positions)
    : box_(box),
      positions_(positions),
      velocities_(Matrix::Zero(positions.rows(), positions.cols())),
      temperatures_(Vector::Zero(positions.cols())),
      masses_(Vector::Ones(positions.cols())) {
    box_.validate();
    require(positions.rows() == box.dim, "system: positions must have one row per dimension");
}

System System::from_lattice(const LatticeSpec& spec) {
    Lattice lattice = make_lattice(spec);
    return System(lattice.box, lattice.positions);
}

void System::set_uniform_mass(double mass) {
    require(mass > 0.0 && std::isfinite(mass), "system: mass must be positive");
    masses_.setConstant(mass);
}

void System::set_uniform_temperature(double temperature) {
    require(temperature >= 0.0 && std::isfinite(temperature), "system: temperature must be non-negative");
    temperatures_.setConstant(temperature);
}

const Group& System::add_group(const std::string& name, const Region& region) {
    std::vector<int> members;
    for (int i = 0; i < size(); ++i) {
        if (region.contains(positions_.col(i).data(), dim())) members.push_back(i);
    }
    return add_group(name, std::move(members));
}

const Group& System::add_group(const std::string& name, std::vector<int> members) {
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    for (int m : members) {
        require(m >= 0 && m < size(), "group '" + name + "': particle index out of range");
    }
    for (Group& g : groups_) {
        if (g.name == name) {
            g.members = std::move(members);
            return g;
        }
    }
    groups_.push_back(Group{name, std::move(members)});
    return groups_.back();
}

const Group& System::group(const std::string& name) const {
    for (const Group& g : groups_) {
        if (g.name == name) return g;
    }
    throw Error("no group named '" + name + "'");
}

void System::validate(double min_distance) const {
    const int n = size();
    require(velocities_.rows() == dim() && velocities_.cols() == n, "system: velocities have the wrong shape");
    require(temperatures_.size() == n && masses_.size() == n, "system: temperatures or masses have the wrong size");
    require(positions_.allFinite(), "system: a position is not finite");
    require(velocities_.allFinite(), "system: a velocity is not finite");
    require(temperatures_.allFinite() && (temperatures_.array() >= 0.0).all(),
            "system: temperatures must be finite and non-negative");
    require(masses_.allFinite() && (masses_.array() > 0.0).all(), "system: masses must be positive");
    if (min_distance <= 0.0 || n < 2) return;
    NeighborList close(min_distance, 1e-9 * min_distance);
    close.build(box_, positions_);
    for (const NeighborPair& p : close.pairs()) {
        const double r = box_.displacement(positions_.col(p.i).data(), positions_.col(p.j).data()).norm();
        throw Error("particles " + std::to_string(p.i) + " and " + std::to_string(p.j) +
                    " overlap: distance " + std::to_string(r) + " is below " + std::to_string(min_distance));
    }
}

}  // namespace mesotherm
