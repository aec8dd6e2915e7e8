#include "mesotherm/box.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

std::string to_string(Boundary boundary) { return name_of(boundary_names, boundary); }
Boundary parse_boundary(const std::string& name) { return parse_enum(boundary_names, name, "boundary"); }

double Box::volume() const {
    double v = 1.0;
    for (int a = 0; a < dim; ++a) v *= length(a);
    return v;
}

void Box::validate() const {
    require(dim == 2 || dim == 3, "box: dimension must be 2 or 3, got " + std::to_string(dim));
    for (int a = 0; a < dim; ++a) {
        require(std::isfinite(lo[a]) && std::isfinite(hi[a]) && hi[a] > lo[a],
                "box: edge " + std::to_string(a) + " must be finite and positive");
    }
}

}  // namespace mesotherm
