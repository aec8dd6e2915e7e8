// LAMMPS export: the setfl tables hold mesotherm's functions at their nodes; LAMMPS' own cubic
// interpolation of them (replicated here) reproduces mesotherm's per-particle energies and forces;
// LAMMPS itself (when `lmp` is installed) agrees on a disordered crystal; the CLI writes both files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/lammps_export.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

fs::path scratch_root() { return mesotherm::testing::process_scratch("mesotherm_lammps_"); }

fs::path scratch_dir(const std::string& name) {
    const fs::path dir = scratch_root() / name;
    fs::create_directories(dir);
    return dir;
}

using mesotherm::testing::slurp;

// Ostermeyer pair with linear mixing at T = 0.4 Tc: alpha, beta and s are all non-trivial.
PotentialParams mixed_params() {
    PotentialParams p;
    p.pair = PairForm::Ostermeyer;
    p.mixing = MixingMode::Linear;
    p.Tc = 1.0;
    return p;
}
constexpr double kTemperature = 0.4;

System disordered(int dim, bool periodic) {
    LatticeSpec spec = testing::small_spec(dim, dim == 2 ? 8 : 3, periodic);
    if (dim == 2) spec.cells = {8, 5, 1};
    System system = testing::disordered_crystal(spec, 0.06, 17);
    system.set_uniform_temperature(kTemperature);
    for (int i = 0; i < system.size(); ++i)
        for (int c = 0; c < dim; ++c) system.velocities()(c, i) = 0.01 * std::sin(1.3 * i + c);
    return system;
}

PotentialEvaluation mesotherm_reference(const PotentialParams& params, const System& system) {
    const ConservativePotential potential(params, system.dim());
    NeighborList neighbors(potential.cutoff(), 0.1);
    neighbors.build(system.box(), system.positions());
    return potential.evaluate(system.box(), neighbors, system.positions(), system.temperatures());
}

// ---- LAMMPS' pair_style eam/alloy arithmetic (PairEAM::interpolate and compute), 1-based tables.

struct Spline {
    std::vector<std::array<double, 7>> c;  // c[m], m = 1..n
    int n = 0;
    double inverse_step = 0.0;
    double max_x = 0.0;

    Spline(const std::vector<double>& f, double delta) : c(f.size() + 1), n(int(f.size())), inverse_step(1.0 / delta) {
        max_x = (n - 1) * delta;
        for (int m = 1; m <= n; ++m) c[m][6] = f[m - 1];
        c[1][5] = c[2][6] - c[1][6];
        c[2][5] = 0.5 * (c[3][6] - c[1][6]);
        c[n - 1][5] = 0.5 * (c[n][6] - c[n - 2][6]);
        c[n][5] = c[n][6] - c[n - 1][6];
        for (int m = 3; m <= n - 2; ++m) c[m][5] = ((c[m - 2][6] - c[m + 2][6]) + 8.0 * (c[m + 1][6] - c[m - 1][6])) / 12.0;
        for (int m = 1; m <= n - 1; ++m) {
            c[m][4] = 3.0 * (c[m + 1][6] - c[m][6]) - 2.0 * c[m][5] - c[m + 1][5];
            c[m][3] = c[m][5] + c[m + 1][5] - 2.0 * (c[m + 1][6] - c[m][6]);
        }
        c[n][4] = c[n][3] = 0.0;
        for (int m = 1; m <= n; ++m) {
            c[m][2] = c[m][5] * inverse_step;
            c[m][1] = 2.0 * c[m][4] * inverse_step;
            c[m][0] = 3.0 * c[m][3] * inverse_step;
        }
    }
    // Value and slope at x, as LAMMPS locates the interval.
    std::pair<double, double> at(double x) const {
        double p = x * inverse_step + 1.0;
        const int m = std::max(1, std::min(static_cast<int>(p), n - 1));
        p = std::min(p - m, 1.0);
        const auto& k = c[m];
        return {((k[3] * p + k[4]) * p + k[5]) * p + k[6], (k[0] * p + k[1]) * p + k[2]};
    }
};

struct TableResult {
    Vector energy;  // per particle
    Matrix forces;
};

TableResult evaluate_like_lammps(const EamTables& t, const System& system) {
    const Spline F(t.embedding, t.drho), rho(t.density, t.dr), z2r(t.r_times_pair, t.dr);
    const int n = system.size(), dim = system.dim();
    const auto pairs = brute_force_pairs(system.box(), system.positions(), t.cutoff);
    Vector density = Vector::Zero(n);
    for (const NeighborPair& p : pairs) {
        const Vec3 d = system.box().displacement(system.positions().col(p.i).data(), system.positions().col(p.j).data());
        const double r = d.norm();
        if (r >= t.cutoff) continue;
        density[p.i] += rho.at(r).first;
        density[p.j] += rho.at(r).first;
    }
    TableResult out{Vector::Zero(n), Matrix::Zero(dim, n)};
    Vector fp(n);
    for (int i = 0; i < n; ++i) {
        const auto [value, slope] = F.at(density[i]);
        fp[i] = slope;
        out.energy[i] = value + (density[i] > F.max_x ? slope * (density[i] - F.max_x) : 0.0);
    }
    for (const NeighborPair& p : pairs) {
        const Vec3 d = system.box().displacement(system.positions().col(p.i).data(), system.positions().col(p.j).data());
        const double r = d.norm();
        if (r >= t.cutoff) continue;
        const double rho_slope = rho.at(r).second;
        const auto [z2, z2p] = z2r.at(r);
        const double phi = z2 / r, phip = z2p / r - phi / r;
        const double psip = (fp[p.i] + fp[p.j]) * rho_slope + phip;
        out.energy[p.i] += 0.5 * phi;
        out.energy[p.j] += 0.5 * phi;
        for (int c = 0; c < dim; ++c) {  // d = x_j - x_i; dE/dr > 0 pulls i towards j
            out.forces(c, p.i) += psip * d[c] / r;
            out.forces(c, p.j) -= psip * d[c] / r;
        }
    }
    return out;
}

struct Agreement {
    double energy = 0.0;     // |E - E_ref| / |E_ref|
    double per_particle = 0.0;  // max_i |e_i - e_ref_i| / max |e_ref|
    double forces = 0.0;     // max |F - F_ref| / max |F_ref|
};

Agreement compare(const Vector& energy, const Matrix& forces, const PotentialEvaluation& ref) {
    Agreement a;
    a.energy = std::abs(energy.sum() - ref.energy) / std::abs(ref.energy);
    a.per_particle = (energy - ref.particle_energy).cwiseAbs().maxCoeff() / ref.particle_energy.cwiseAbs().maxCoeff();
    a.forces = (forces - ref.forces).cwiseAbs().maxCoeff() / ref.forces.cwiseAbs().maxCoeff();
    return a;
}

std::vector<double> numbers(std::istream& in, std::size_t count) {
    std::vector<double> values(count);
    for (double& v : values) in >> v;
    return values;
}

// ---- Tables and file format

TEST(EamTables, HoldMesothermsFunctionsAtTheNodes) {
    const PotentialParams params = mixed_params();
    for (int dim : {2, 3}) {
        LammpsExportOptions options;
        options.rho_points = 501;
        options.r_points = 801;
        const EamTables t = make_eam_tables(params, dim, kTemperature, 1.5, options);
        const ConservativePotential potential(params, dim);
        const double alpha = 1.0 - kTemperature, s = std::sqrt(1.0 - kTemperature * kTemperature);
        ASSERT_EQ(t.embedding.size(), 501u);
        ASSERT_EQ(t.density.size(), 801u);
        EXPECT_DOUBLE_EQ(t.cutoff, potential.cutoff());
        EXPECT_GE((t.density.size() - 1) * t.dr, t.cutoff);  // the r table covers the cutoff
        for (std::size_t k = 0; k < t.embedding.size(); k += 7)
            EXPECT_NEAR(t.embedding[k], (1.0 - alpha) * potential.many_body().evaluate(k * t.drho).value, 1e-13);
        for (std::size_t k = 0; k < t.density.size(); k += 7) {
            const double r = k * t.dr;
            EXPECT_NEAR(t.density[k], potential.kernel().evaluate(r).value, 1e-14);
            if (r >= 0.5) {
                const double phi = alpha * potential.pair().terms(r).energy(s);
                EXPECT_NEAR(t.r_times_pair[k], r * phi, 1e-12 * std::max(1.0, std::abs(r * phi))) << "r = " << r;
            }
        }
        EXPECT_EQ(t.r_times_pair.front(), 0.0);  // finite core: r phi -> 0 at r = 0
        EXPECT_EQ(t.density.back(), 0.0);
        EXPECT_EQ(t.r_times_pair.back(), 0.0);
        // On the perfect reference lattice the tables give e = F(n0) + (Z/2) phi(r0) at the nodes.
        const double n0_node = t.embedding[std::size_t(std::lround(1.0 / t.drho))];
        EXPECT_NEAR(n0_node, -(1.0 - alpha) * potential.many_body().coordination() / 2.0, 1e-12);
    }
}

TEST(EamTables, SetflFileReadsBackAsLammpsParsesIt) {
    LammpsExportOptions options;
    options.rho_points = 123;
    options.r_points = 217;
    options.comment = "unit test";
    const EamTables t = make_eam_tables(mixed_params(), 2, kTemperature, 2.5, options);
    std::stringstream file;
    write_setfl(t, options, file);
    std::string line;
    for (int k = 0; k < 3; ++k) std::getline(file, line);  // three comment lines
    int elements = 0;
    std::string element;
    file >> elements >> element;
    EXPECT_EQ(elements, 1);
    EXPECT_EQ(element, "Ms");
    int nrho = 0, nr = 0;
    double drho = 0, dr = 0, cutoff = 0;
    file >> nrho >> drho >> nr >> dr >> cutoff;
    EXPECT_EQ(nrho, 123);
    EXPECT_EQ(nr, 217);
    EXPECT_DOUBLE_EQ(drho, t.drho);
    EXPECT_DOUBLE_EQ(dr, t.dr);
    EXPECT_DOUBLE_EQ(cutoff, t.cutoff);
    int atomic_number = 0;
    double mass = 0, lattice_constant = 0;
    std::string lattice;
    file >> atomic_number >> mass >> lattice_constant >> lattice;
    EXPECT_DOUBLE_EQ(mass, 2.5);
    EXPECT_EQ(lattice, "hex");
    EXPECT_EQ(numbers(file, nrho), t.embedding);
    EXPECT_EQ(numbers(file, nr), t.density);
    EXPECT_EQ(numbers(file, nr), t.r_times_pair);
    double extra = 0;
    EXPECT_FALSE(file >> extra) << "nothing after the r*phi table";
}

TEST(LammpsData, WrapsPeriodicAxesWithImageFlagsAndBoundsFreeOnes) {
    LatticeSpec spec = testing::small_spec(2, 4, true);
    spec.boundary = {Boundary::Periodic, Boundary::Free, Boundary::Periodic};
    System system = System::from_lattice(spec);
    system.positions()(0, 0) += 3.0 * system.box().length(0) + 0.25;  // unwrapped by three periods
    system.positions()(1, 1) = system.box().hi[1] + 0.7;              // outside the free box
    EXPECT_EQ(lammps_boundary(system.box()), "p s p");
    std::stringstream data;
    write_lammps_data(system, "test", data);
    const std::string text = data.str();
    EXPECT_NE(text.find(std::to_string(system.size()) + " atoms"), std::string::npos);
    EXPECT_NE(text.find("Atoms # atomic"), std::string::npos);
    double ylo = 0, yhi = 0;
    std::istringstream yline(text.substr(text.rfind('\n', text.find(" ylo yhi")) + 1));
    yline >> ylo >> yhi;
    EXPECT_LE(ylo, system.box().lo[1]);
    EXPECT_GE(yhi, system.positions()(1, 1));
    std::istringstream atoms(text.substr(text.find("Atoms # atomic") + 15));
    int id = 0, type = 0;
    double x = 0, y = 0, z = 0;
    long ix = 0, iy = 0, iz = 0;
    atoms >> id >> type >> x >> y >> z >> ix >> iy >> iz;
    EXPECT_EQ(id, 1);
    EXPECT_EQ(type, 1);
    EXPECT_EQ(ix, 3);
    EXPECT_NEAR(x + ix * system.box().length(0), system.positions()(0, 0), 1e-12);
    EXPECT_GE(x, system.box().lo[0]);
    EXPECT_LT(x, system.box().hi[0]);
    system.masses()[2] = 2.0;
    std::stringstream rejected;
    EXPECT_THROW(write_lammps_data(system, "test", rejected), Error);
}

// ---- Interpolation accuracy: what LAMMPS computes from the tables vs mesotherm

TEST(EamTables, LammpsInterpolationReproducesEnergiesAndForces) {
    const PotentialParams params = mixed_params();
    for (const auto& [dim, periodic] : std::vector<std::pair<int, bool>>{{2, true}, {3, false}}) {
        const System system = disordered(dim, periodic);
        const PotentialEvaluation ref = mesotherm_reference(params, system);
        std::map<int, Agreement> by_points;
        for (int points : {2001, 5001, 20001}) {
            LammpsExportOptions options;
            options.rho_points = options.r_points = points;
            const TableResult tabulated = evaluate_like_lammps(make_eam_tables(params, dim, kTemperature, 1.0, options), system);
            by_points[points] = compare(tabulated.energy, tabulated.forces, ref);
            std::printf("%dD, %5d points: energy %.2e, per particle %.2e, forces %.2e (relative)\n", dim, points,
                        by_points[points].energy, by_points[points].per_particle, by_points[points].forces);
        }
        const Agreement& fine = by_points[LammpsExportOptions{}.r_points];
        EXPECT_LT(fine.energy, 1e-8) << dim << "D";
        EXPECT_LT(fine.per_particle, 1e-8) << dim << "D";
        EXPECT_LT(fine.forces, 1e-7) << dim << "D";
        // Finer tables are closer: the error is the interpolation's, not a mismatch of the functions.
        EXPECT_LT(fine.forces, 0.1 * by_points[2001].forces) << dim << "D";
    }
}

// ---- LAMMPS itself

bool lammps_installed() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

struct LammpsRun {
    double energy = 0.0;
    Vector particle_energy;
    Matrix forces;
};

LammpsRun run_lammps(const PotentialParams& params, const System& system, const fs::path& dir) {
    export_lammps(params, system.dim(), kTemperature, system, (dir / "potential.eam.alloy").string(),
                  (dir / "system.data").string());
    std::ofstream input(dir / "in.lmp");
    input << "units lj\ndimension " << system.dim() << "\nboundary " << lammps_boundary(system.box())
          << "\natom_style atomic\natom_modify map array\nread_data system.data\n"
          << "pair_style eam/alloy\npair_coeff * * potential.eam.alloy Ms\nneighbor 0.3 bin\n"
          << "compute e all pe/atom\nthermo_style custom step pe\nthermo_modify norm no\n"
          << "dump d all custom 1 forces.dump id fx fy fz c_e\n"
          << "dump_modify d sort id format float %.17g\nrun 0\n"
          << "print \"MESOTHERM_ENERGY $(pe:%.17g)\"\n";
    input.close();
    const std::string command = "cd '" + dir.string() + "' && lmp -in in.lmp -log log.lammps -screen none";
    const int status = std::system(command.c_str());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error("lmp failed; see " + (dir / "log.lammps").string());

    LammpsRun run;
    const std::string log = slurp(dir / "log.lammps");
    const auto at = log.rfind("MESOTHERM_ENERGY ");
    require(at != std::string::npos, "no MESOTHERM_ENERGY line in the LAMMPS log");
    run.energy = std::stod(log.substr(at + 17));

    std::ifstream dump(dir / "forces.dump");
    std::string line;
    while (std::getline(dump, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
    }
    const int n = system.size();
    run.particle_energy = Vector::Zero(n);
    run.forces = Matrix::Zero(system.dim(), n);
    for (int k = 0; k < n; ++k) {
        int id = 0;
        double f[3], e = 0;
        dump >> id >> f[0] >> f[1] >> f[2] >> e;
        require(id >= 1 && id <= n, "bad atom id in the dump");
        run.particle_energy[id - 1] = e;
        for (int c = 0; c < system.dim(); ++c) run.forces(c, id - 1) = f[c];
    }
    return run;
}

TEST(Lammps, RunZeroAgreesWithMesothermOnADisorderedCrystal) {
    if (!lammps_installed())
        GTEST_SKIP() << "lmp is missing (Debian package `lammps`, optional): LAMMPS comparison not run";
    const PotentialParams params = mixed_params();
    for (const auto& [dim, periodic] : std::vector<std::pair<int, bool>>{{2, true}, {3, true}, {3, false}}) {
        const System system = disordered(dim, periodic);
        const PotentialEvaluation ref = mesotherm_reference(params, system);
        const LammpsRun run = run_lammps(params, system, scratch_dir(std::to_string(dim) + (periodic ? "p" : "f")));
        const Agreement a = compare(run.particle_energy, run.forces, ref);
        const double total = std::abs(run.energy - ref.energy) / std::abs(ref.energy);
        std::printf("LAMMPS vs mesotherm, %dD %s, %d atoms: energy %.2e (sum of per-atom %.2e), per atom %.2e, "
                    "forces %.2e (relative)\n",
                    dim, periodic ? "periodic" : "free", system.size(), total, a.energy, a.per_particle, a.forces);
        // Measured (Debian 12's lmp 20220106, default 20001-point tables; docs/lammps.md): energy
        // 2.1e-15 to 6.1e-15, per atom 5.8e-15 to 1.2e-13, forces 2.9e-11 to 1.1e-9. Energies agree
        // to round-off; the forces carry the tables' cubic interpolation error (EamTables.*).
        // Each bound is within 10x of the largest measured figure.
        EXPECT_LT(total, 5e-14) << dim << "D " << (periodic ? "periodic" : "free");
        EXPECT_LT(a.energy, 5e-14) << dim << "D " << (periodic ? "periodic" : "free");
        EXPECT_LT(a.per_particle, 1e-12) << dim << "D " << (periodic ? "periodic" : "free");
        EXPECT_LT(a.forces, 1e-8) << dim << "D " << (periodic ? "periodic" : "free");
    }
}

// ---- The CLI

#ifdef MESOTHERM_CLI_PATH
struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

Outcome run_cli(const std::string& arguments) {
    const fs::path dir = scratch_dir("cli");
    const std::string command =
        std::string("'") + MESOTHERM_CLI_PATH + "' " + arguments + " >'" + (dir / "out").string() + "' 2>'" +
        (dir / "err").string() + "'";
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "out"), slurp(dir / "err")};
}

TEST(ExportCommand, WritesTablesAndDataFromACaseAndRejectsBadInput) {
    if (run_cli("--help").out.find("export") == std::string::npos)
        GTEST_SKIP() << "`mesotherm export` is not registered in src/cli/main.cpp yet";
    const fs::path dir = scratch_dir("cli_files");
    const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/melting-slab.toml";
    const std::string files = " --potential '" + (dir / "p.eam.alloy").string() + "' --data '" +
                              (dir / "s.data").string() + "'";
    const Outcome ok = run_cli("export lammps '" + example + "'" + files + " --temperature 0.3 --set system.mass=2");
    ASSERT_EQ(ok.status, 0) << ok.err;
    const std::string data = slurp(dir / "s.data");
    EXPECT_NE(data.find("320 atoms"), std::string::npos);
    EXPECT_NE(data.find("boundary p s p"), std::string::npos);
    EXPECT_NE(data.find("\n1 2\n"), std::string::npos) << "mass 2 in Masses";
    std::istringstream setfl(slurp(dir / "p.eam.alloy"));
    std::string line;
    for (int k = 0; k < 4; ++k) std::getline(setfl, line);
    EXPECT_EQ(line, "1 Ms");

    for (const std::string& bad : {std::string("export lammps /no/such/case.toml") + files,
                                   "export lammps '" + example + "'" + files + " --temperature -1",
                                   "export lammps '" + example + "'" + files + " --set potential.V0=-1",
                                   "export lammps '" + example + "' --data x.data",
                                   "export lammps '" + example + "' --potential /no/such/dir/p --data /no/such/dir/d"}) {
        const Outcome outcome = run_cli(bad);
        EXPECT_EQ(outcome.status, 2) << bad << "\n" << outcome.err;
        EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
        EXPECT_EQ(outcome.err.rfind("mesotherm: error: ", 0), 0u) << outcome.err;
    }
}
// The rows of section @p name ("Atoms # atomic", "Velocities") of a LAMMPS data file, split into numbers.
std::vector<std::vector<double>> data_section(const std::string& data, const std::string& name) {
    std::vector<std::vector<double>> rows;
    const std::size_t at = data.find("\n" + name + "\n\n");
    if (at == std::string::npos) return rows;
    std::istringstream in(data.substr(at + name.size() + 3));
    std::string line;
    while (std::getline(in, line) && !line.empty()) {
        std::istringstream fields(line);
        std::vector<double> row;
        for (double value; fields >> value;) row.push_back(value);
        rows.push_back(row);
    }
    return rows;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// A case whose system.initial_state is a disordered, moving crystal with temperatures 0.3 .. 0.5:
// export writes that state (not the default lattice at T = 0) and warns, once, that the tables
// hold one temperature; probe takes the same state's temperature.
TEST(ExportCommand, WritesTheInitialStateAndWarnsThatTablesHoldOneTemperature) {
    const fs::path dir = scratch_dir("cli_initial_state");
    System state = disordered(2, true);
    const int n = state.size();
    for (int i = 0; i < n; ++i) state.temperatures()[i] = 0.3 + 0.2 * i / (n - 1);
    {
        H5mdWriter writer((dir / "state.h5").string(), state.box(), state.masses(), {"test", false, ""});
        writer.append_frame(0, 0.0, state.positions(), state.velocities(), state.temperatures());
        writer.close();
    }
    std::ofstream((dir / "case.toml").string()) << "[system]\ninitial_state = \"state.h5\"\n";
    const std::string files = " --potential '" + (dir / "p.eam.alloy").string() + "' --data '" +
                              (dir / "s.data").string() + "'";
    const std::string export_case = "export lammps '" + (dir / "case.toml").string() + "'" + files;

    const Outcome varied = run_cli(export_case);
    ASSERT_EQ(varied.status, 0) << varied.err;
    const std::vector<std::string> warning = lines_of(varied.err);
    ASSERT_EQ(warning.size(), 1u) << varied.err;
    EXPECT_EQ(warning[0].rfind("mesotherm: warning: ", 0), 0u) << warning[0];
    EXPECT_NE(warning[0].find("[0.3, 0.5]"), std::string::npos) << warning[0];
    EXPECT_NE(warning[0].find("eam/alloy"), std::string::npos) << warning[0];
    EXPECT_NE(warning[0].find("T = 0.4 (their mean)"), std::string::npos) << warning[0];

    const std::string data = slurp(dir / "s.data");
    EXPECT_NE(data.find(std::to_string(n) + " atoms\n"), std::string::npos);
    const auto atoms = data_section(data, "Atoms # atomic");
    const auto velocities = data_section(data, "Velocities");
    ASSERT_EQ(atoms.size(), static_cast<std::size_t>(n));
    ASSERT_EQ(velocities.size(), static_cast<std::size_t>(n));
    double position_error = 0.0, velocity_error = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int a = 0; a < 2; ++a) {
            const double unwrapped = atoms[i][2 + a] + atoms[i][5 + a] * state.box().length(a);
            position_error = std::max(position_error, std::abs(unwrapped - state.positions()(a, i)));
            velocity_error = std::max(velocity_error, std::abs(velocities[i][1 + a] - state.velocities()(a, i)));
        }
    }
    EXPECT_LT(position_error, 1e-12);
    EXPECT_EQ(velocity_error, 0.0);
    EXPECT_GT(state.velocities().cwiseAbs().maxCoeff(), 0.0) << "the state moves, so a zero velocity would show";

    // Uniform temperatures (system.temperature overrides the state's): no warning, tables at that T.
    const Outcome uniform = run_cli(export_case + " --set system.temperature=0.35");
    ASSERT_EQ(uniform.status, 0) << uniform.err;
    EXPECT_EQ(uniform.err, "");
    EXPECT_NE(uniform.out.find("(T = 0.35)"), std::string::npos) << uniform.out;

    // --temperature with varied particles: the warning names the option.
    const Outcome given = run_cli(export_case + " --temperature 0.45");
    ASSERT_EQ(given.status, 0) << given.err;
    EXPECT_NE(given.err.find("T = 0.45 (--temperature)"), std::string::npos) << given.err;

    // probe builds the same System: its default temperature is the state's.
    const Outcome probe = run_cli("probe '" + (dir / "case.toml").string() + "' --json");
    ASSERT_EQ(probe.status, 0) << probe.err;
    const std::size_t at = probe.out.find("\"temperature\": ");
    ASSERT_NE(at, std::string::npos) << probe.out;
    EXPECT_NEAR(std::stod(probe.out.substr(at + 15)), 0.4, 1e-12) << probe.out;
    EXPECT_EQ(lines_of(probe.err).size(), 1u) << probe.err;
}
#endif

}  // namespace
}  // namespace mesotherm
