#include "mesotherm/box.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

void Box::minimum_image(double* d) const {
    for (int a = 0; a < dim; ++a) {
        if (!periodic(a)) continue;
        const double edge = length(a);
        d[a] -= edge * std::nearbyint(d[a] / edge);
    }
}

Vec3 Box::displacement(const double* x_i, const double* x_j) const {
    Vec3 d = Vec3::Zero();
    for (int a = 0; a < dim; ++a) d[a] = x_j[a] - x_i[a];
    minimum_image(d.data());
    return d;
}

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
