#include "support/stefan_front.hpp"

#include <cmath>
#include <functional>
#include <map>

namespace mesotherm::testing {
namespace {

double layer_mean(const std::vector<int>& layer, const std::function<double(int)>& value) {
    double sum = 0.0;
    for (int i : layer) sum += value(i);
    return sum / layer.size();
}

}  // namespace

double stefan_lambda(double stefan_number) {
    const auto f = [&](double l) { return l * std::exp(l * l) * std::erf(l) - stefan_number / std::sqrt(M_PI); };
    double lo = 0.0, hi = 4.0;
    for (int it = 0; it < 200; ++it) (f(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
}

std::vector<std::vector<int>> layers_along(const Matrix& positions, int axis) {
    std::map<long, std::vector<int>> layers;
    for (int i = 0; i < positions.cols(); ++i) layers[std::lround(positions(axis, i) * 1000.0)].push_back(i);
    std::vector<std::vector<int>> out;
    for (auto& layer : layers) out.push_back(layer.second);
    return out;
}

double front_position(const std::vector<std::vector<int>>& layers, int wall_layers, int axis, const Matrix& x,
                      const Vector& T, double Tm) {
    const auto height_of = [&](std::size_t k) { return layer_mean(layers[k], [&](int i) { return x(axis, i); }); };
    const auto T_of = [&](std::size_t k) { return layer_mean(layers[k], [&](int i) { return T[i]; }); };
    for (std::size_t k = 1; k < layers.size(); ++k) {
        if (T_of(k) >= Tm) continue;
        const double f = (Tm - T_of(k - 1)) / (T_of(k) - T_of(k - 1));
        return height_of(k - 1) + f * (height_of(k) - height_of(k - 1)) - height_of(wall_layers - 1);
    }
    return NAN;
}

RootTimeFit fit_root_time(const std::vector<double>& t, const std::vector<double>& s) {
    const double n = s.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        const double x = std::sqrt(t[k]);
        sx += x, sy += s[k], sxx += x * x, sxy += x * s[k];
    }
    RootTimeFit fit;
    fit.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    fit.offset = (sy - fit.slope * sx) / n;
    return fit;
}

}  // namespace mesotherm::testing
