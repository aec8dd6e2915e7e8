// Writes the LAMMPS eam/alloy tables and data file of a benchmark configuration, so scripts/bench
// can time LAMMPS on exactly what mesotherm is timed on (docs/performance.md):
//
//   lammps_bench_files crystal DIR DIM PARTICLES
//       the crystal of bench_rhs (bench_configurations.hpp: benchmark_crystal(DIM, PARTICLES) with
//       benchmark_potential() at kBenchTemperature) as DIR/bench.eam.alloy and DIR/bench.data;
//   lammps_bench_files case CASE.toml DIR [section.key=value ...]
//       the initial System of a conservative case as `mesotherm run` builds it (build_system: lattice,
//       thermal velocities) as DIR/case.eam.alloy and DIR/case.data. `mesotherm export lammps`
//       writes the bare lattice without the thermal velocities, so the run would not be the same.
//
// Prints one line "atoms N dimension D boundary X Y Z temperature T dt DT" for the LAMMPS input.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench_configurations.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/lammps_export.hpp"

namespace {

using namespace mesotherm;

void print_summary(const System& system, double temperature, double dt) {
    std::printf("atoms %d dimension %d boundary %s temperature %.17g dt %.17g\n", system.size(), system.dim(),
                lammps_boundary(system.box()).c_str(), temperature, dt);
}

int write_crystal(const std::string& dir, int dim, double particles) {
    if (dim != 2 && dim != 3) throw Error("crystal: DIM must be 2 or 3, got " + std::to_string(dim));
    if (!(particles >= 1.0)) throw Error("crystal: PARTICLES must be >= 1");
    const System system = bench::benchmark_crystal(dim, particles);
    LammpsExportOptions options;
    options.comment = "mesotherm benchmark crystal";
    export_lammps(bench::benchmark_potential(), dim, bench::kBenchTemperature, system, dir + "/bench.eam.alloy",
                  dir + "/bench.data", options);
    print_summary(system, bench::kBenchTemperature, 0.0);
    return 0;
}

// The LAMMPS run is the same dynamics only for a purely conservative case at one uniform temperature.
void require_conservative(const Case& c, const System& system) {
    const std::string where = c.name + ": ";
    if (c.model.dissipation_enabled) throw Error(where + "dissipation is on; LAMMPS eam/alloy has none");
    if (c.model.heat.conductivity > 0.0) throw Error(where + "heat.conductivity > 0; LAMMPS eam/alloy has no heat");
    if (!c.model.conditions.empty()) throw Error(where + "groups hold or push particles; the benchmark has none");
    if (c.integrator.method != Method::Verlet) throw Error(where + "integrator.method must be verlet (LAMMPS fix nve)");
    const Vector& T = system.temperatures();
    for (int i = 1; i < system.size(); ++i)
        if (T[i] != T[0]) throw Error(where + "the temperature is not uniform; eam/alloy is the potential at one T");
}

int write_case(const std::string& case_path, const std::string& dir, const std::vector<std::string>& overrides) {
    const Case c = load_case(case_path, overrides);
    const System system = build_system(c);
    require_conservative(c, system);
    const double temperature = system.size() > 0 ? system.temperatures()[0] : 0.0;
    LammpsExportOptions options;
    options.comment = c.name + ", T = " + std::to_string(temperature);
    export_lammps(c.potential, system.dim(), temperature, system, dir + "/case.eam.alloy", dir + "/case.data",
                  options);
    print_summary(system, temperature, c.integrator.dt);
    return 0;
}

int usage(const char* program) {
    std::fprintf(stderr,
                 "usage: %s crystal DIR DIM PARTICLES\n"
                 "       %s case CASE.toml DIR [section.key=value ...]\n",
                 program, program);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "crystal" && argc == 5) return write_crystal(argv[2], std::stoi(argv[3]), std::stod(argv[4]));
        if (mode == "case" && argc >= 4) return write_case(argv[2], argv[3], std::vector<std::string>(argv + 4, argv + argc));
        return usage(argv[0]);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "lammps_bench_files: error: %s\n", error.what());
        return 1;
    }
}
