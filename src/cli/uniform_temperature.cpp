// The single temperature of commands whose output holds one (export lammps, probe), and the
// warning when the case's particles have a spread of temperatures.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "command.hpp"

namespace mesotherm::cli {

double uniform_temperature(const Case& c, const System& system, const double* given, const std::string& what) {
    if (given != nullptr && (!std::isfinite(*given) || *given < 0.0))
        throw InputError(fmt::format("--temperature: must be >= 0, got {}", *given));
    const Vector& temperatures = system.temperatures();
    if (temperatures.size() == 0) return given != nullptr ? *given : c.system.temperature;
    const double lowest = temperatures.minCoeff();
    const double highest = temperatures.maxCoeff();
    const double temperature = given != nullptr ? *given : lowest == highest ? lowest : temperatures.mean();
    if (lowest != highest)
        std::cerr << fmt::format("mesotherm: warning: {}: particle temperatures span [{:.6g}, {:.6g}] but {} holds one "
                                 "temperature for all particles: T = {:.6g}{}\n",
                                 c.name, lowest, highest, what, temperature,
                                 given != nullptr ? " (--temperature)" : " (their mean)");
    return temperature;
}

}  // namespace mesotherm::cli
