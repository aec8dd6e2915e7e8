// Writes the LAMMPS eam/alloy tables and data file of the 2D benchmark crystal (bench_rhs'
// "conservative/2d/100000"), so scripts/bench can time LAMMPS on the same configuration.
// Usage: lammps_bench_files DIR [PARTICLES]
#include <cstdio>
#include <exception>
#include <string>

#include "bench_configurations.hpp"
#include "mesotherm/io/lammps_export.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s DIR [PARTICLES]\n", argv[0]);
        return 2;
    }
    try {
        const std::string dir = argv[1];
        const double particles = argc > 2 ? std::stod(argv[2]) : 1e5;
        const mesotherm::System system = mesotherm::bench::benchmark_crystal(2, particles);
        mesotherm::LammpsExportOptions options;
        options.comment = "mesotherm benchmark crystal";
        mesotherm::export_lammps(mesotherm::bench::benchmark_potential(), 2, mesotherm::bench::kBenchTemperature,
                                 system, dir + "/bench.eam.alloy", dir + "/bench.data", options);
        std::printf("%d\n", system.size());
    } catch (const std::exception& error) {
        std::fprintf(stderr, "lammps_bench_files: %s\n", error.what());
        return 1;
    }
    return 0;
}
