#include "mesotherm/io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <ostream>

#include <fmt/format.h>

#include "mesotherm/error.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"

namespace mesotherm {
namespace {

// Nodes kept past the cutoff (all zero) so LAMMPS' five-point slopes are centred everywhere inside it.
constexpr int kNodesPastCutoff = 5;

void validate(const LammpsExportOptions& options) {
    require(options.rho_points >= 10, fmt::format("LAMMPS export: rho_points must be >= 10, got {}", options.rho_points));
    require(options.r_points >= 10 + kNodesPastCutoff,
            fmt::format("LAMMPS export: r_points must be >= {}, got {}", 10 + kNodesPastCutoff, options.r_points));
    require(std::isfinite(options.rho_max) && options.rho_max > 1.0,
            fmt::format("LAMMPS export: rho_max must exceed the reference density 1, got {}", options.rho_max));
    require(std::isfinite(options.core_radius) && options.core_radius > 0.0 && options.core_radius < 1.0,
            fmt::format("LAMMPS export: core_radius must lie in (0, 1) (units of r0), got {}", options.core_radius));
    require(!options.element.empty() && options.element.find_first_of(" \t\n") == std::string::npos,
            "LAMMPS export: element must be one word");
}

// phi(r) = alpha [R - s A], continued below the core radius by its Taylor polynomial there.
double pair_energy(const PairPotential& pair, double alpha, double s, double core, double r) {
    if (r >= core) return alpha * pair.terms(r).energy(s);
    const PairTerms at = pair.terms(core);
    const double d = r - core;
    return alpha * (at.energy(s) + at.first(s) * d + 0.5 * at.second(s) * d * d);
}

void write_table(const std::vector<double>& values, std::ostream& out) {
    for (std::size_t k = 0; k < values.size(); ++k)
        out << fmt::format("{:.16e}", values[k]) << ((k % 5 == 4 || k + 1 == values.size()) ? '\n' : ' ');
}

double uniform_mass(const System& system) {
    require(system.size() > 0, "LAMMPS export: the system has no particles");
    const double mass = system.masses()[0];
    for (int i = 1; i < system.size(); ++i)
        require(std::abs(system.masses()[i] - mass) <= 1e-12 * mass,
                fmt::format("LAMMPS export: one atom type needs a uniform mass, particle {} has {} (particle 0: {})", i,
                            system.masses()[i], mass));
    return mass;
}

std::ofstream open_output(const std::string& path) {
    std::ofstream out(path);
    require(static_cast<bool>(out), "LAMMPS export: cannot write " + path);
    return out;
}

}  // namespace

EamTables make_eam_tables(const PotentialParams& params, int dim, double temperature, double mass,
                          const LammpsExportOptions& options) {
    validate(options);
    require(std::isfinite(temperature) && temperature >= 0.0,
            fmt::format("LAMMPS export: temperature must be >= 0, got {}", temperature));
    require(std::isfinite(mass) && mass > 0.0, fmt::format("LAMMPS export: mass must be positive, got {}", mass));
    const ConservativePotential potential(params, dim);
    const double alpha = pair_weight(params, temperature).value;
    const double beta = 1.0 - alpha;
    const double s = attraction_scale(params, temperature).value;

    EamTables t;
    t.cutoff = potential.cutoff();
    t.mass = mass;
    t.lattice_type = to_string(reference_lattice(dim));
    t.lattice_constant = dim == 2 ? params.r0 : std::sqrt(2.0) * params.r0;
    t.drho = options.rho_max * potential.kernel().reference_density() / (options.rho_points - 1);
    t.dr = t.cutoff / (options.r_points - 1 - kNodesPastCutoff);

    t.embedding.resize(static_cast<std::size_t>(options.rho_points));
    // "+ 0.0" turns -0 (beta = 0 times a negative V*) into 0 in the file.
    for (int k = 0; k < options.rho_points; ++k)
        t.embedding[k] = beta * potential.many_body().evaluate(k * t.drho).value + 0.0;

    const double core = options.core_radius * params.r0;
    t.density.resize(static_cast<std::size_t>(options.r_points));
    t.r_times_pair.resize(static_cast<std::size_t>(options.r_points));
    for (int k = 0; k < options.r_points; ++k) {
        const double r = k * t.dr;
        t.density[k] = potential.kernel().evaluate(r).value;
        t.r_times_pair[k] = r * pair_energy(potential.pair(), alpha, s, core, r);
    }
    return t;
}

void write_setfl(const EamTables& tables, const LammpsExportOptions& options, std::ostream& out) {
    // LAMMPS reads a "UNITS:" tag on the first line and refuses the file under other units.
    out << "UNITS: lj mesotherm conservative potential as eam/alloy, lengths r0, energies V0"
        << (options.comment.empty() ? "" : ": " + options.comment) << '\n';
    out << "F(rho) = beta(T) V*(rho); rho(r) = Lucy kernel normalised to n0 = 1; phi(r) = alpha(T) phi_T(r)\n";
    out << fmt::format("Nrho {} drho {} Nr {} dr {} cutoff {} (see docs/lammps.md)\n", tables.embedding.size(),
                       tables.drho, tables.density.size(), tables.dr, tables.cutoff);
    out << "1 " << options.element << '\n';
    out << fmt::format("{} {:.16e} {} {:.16e} {:.16e}\n", tables.embedding.size(), tables.drho, tables.density.size(),
                       tables.dr, tables.cutoff);
    out << fmt::format("1 {:.16e} {:.16e} {}\n", tables.mass, tables.lattice_constant, tables.lattice_type);
    write_table(tables.embedding, out);
    write_table(tables.density, out);
    write_table(tables.r_times_pair, out);
}

std::string lammps_boundary(const Box& box) {
    std::string letters;
    for (int a = 0; a < 3; ++a) {
        if (a > 0) letters += ' ';
        letters += (a >= box.dim || box.periodic(a)) ? 'p' : 's';
    }
    return letters;
}

void write_lammps_data(const System& system, const std::string& title, std::ostream& out) {
    const double mass = uniform_mass(system);
    const Box& box = system.box();
    const int dim = system.dim();
    const int n = system.size();

    // Periodic axes: wrap into [lo, hi) and keep the image count; free axes: bounds that hold every atom.
    Eigen::Matrix<double, 3, Eigen::Dynamic> x = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n);
    Eigen::Matrix<long, 3, Eigen::Dynamic> image = Eigen::Matrix<long, 3, Eigen::Dynamic>::Zero(3, n);
    Vec3 lo(-0.5, -0.5, -0.5), hi(0.5, 0.5, 0.5);
    for (int a = 0; a < dim; ++a) {
        lo[a] = box.lo[a];
        hi[a] = box.hi[a];
        const double length = box.length(a);
        for (int i = 0; i < n; ++i) {
            double xi = system.positions()(a, i);
            if (box.periodic(a)) {
                long k = static_cast<long>(std::floor((xi - box.lo[a]) / length));
                xi -= k * length;
                if (xi >= box.hi[a]) {  // round-off at the upper edge
                    xi -= length;
                    ++k;
                }
                image(a, i) = k;
            } else {
                lo[a] = std::min(lo[a], xi);
                hi[a] = std::max(hi[a], xi);
            }
            x(a, i) = xi;
        }
    }

    out << "LAMMPS data file from mesotherm: " << title << " (" << dim << "D, boundary " << lammps_boundary(box)
        << ")\n\n";
    out << n << " atoms\n1 atom types\n\n";
    const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
        out << fmt::format("{:.17g} {:.17g} {}lo {}hi\n", lo[a], hi[a], axis[a], axis[a]);
    out << fmt::format("\nMasses\n\n1 {:.17g}\n\nAtoms # atomic\n\n", mass);
    for (int i = 0; i < n; ++i)
        out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {} {} {}\n", i + 1, x(0, i), x(1, i), x(2, i), image(0, i),
                           image(1, i), image(2, i));
    out << "\nVelocities\n\n";
    for (int i = 0; i < n; ++i) {
        const double vz = dim == 3 ? system.velocities()(2, i) : 0.0;
        out << fmt::format("{} {:.17g} {:.17g} {:.17g}\n", i + 1, system.velocities()(0, i),
                           system.velocities()(1, i), vz);
    }
}

void export_lammps(const PotentialParams& params, int dim, double temperature, const System& system,
                   const std::string& eam_path, const std::string& data_path, const LammpsExportOptions& options) {
    require(system.dim() == dim,
            fmt::format("LAMMPS export: potential for dimension {} but the system is {}D", dim, system.dim()));
    const EamTables tables = make_eam_tables(params, dim, temperature, uniform_mass(system), options);
    {
        std::ofstream out = open_output(eam_path);
        write_setfl(tables, options, out);
        require(static_cast<bool>(out), "LAMMPS export: writing " + eam_path + " failed");
    }
    std::ofstream out = open_output(data_path);
    write_lammps_data(system, options.comment.empty() ? fmt::format("T = {}", temperature) : options.comment, out);
    require(static_cast<bool>(out), "LAMMPS export: writing " + data_path + " failed");
}

}  // namespace mesotherm
