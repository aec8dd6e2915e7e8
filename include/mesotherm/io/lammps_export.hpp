#pragma once
/// @file lammps_export.hpp
/// @brief The conservative potential at one uniform temperature as a LAMMPS `eam/alloy` (setfl)
///        file, and a System as a LAMMPS `atom_style atomic` data file (docs/lammps.md).
///
/// At uniform T every particle shares alpha, beta and s, so E = sum_i [F(n_i) + (1/2) sum_j phi(r_ij)]
/// with density function rho(r) = K(r), embedding F(rho) = beta(T) V*(rho) and pair term
/// phi(r) = alpha(T) [R(r) - s(T) A(r)]: exactly the EAM form. Units are mesotherm's (lengths in
/// r0's, energies in V0's, masses as in the System): use LAMMPS `units lj`.

#include <iosfwd>
#include <string>
#include <vector>

#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm {

/// Resolution and labels of the exported tables.
///
/// LAMMPS interpolates each table with its own cubic (Hermite values, five-point slopes), whose
/// error goes as dr^4 in energy and dr^3 in force. The defaults (20001 points) keep energies and
/// forces within about 1e-8 relative of mesotherm's (measured in tests/test_lammps_export.cpp).
struct LammpsExportOptions {
    int rho_points = 20001;         ///< Nrho: density nodes 0, drho, ..., rho_max
    double rho_max = 4.0;           ///< largest tabulated density, in units of n0 (LAMMPS extrapolates F linearly above)
    int r_points = 20001;           ///< Nr: distance nodes 0, dr, ..., past the cutoff
    /// Below this distance (units of r0) phi is continued by its second-order Taylor polynomial at
    /// that point, so the table stays finite at r = 0; no physical state comes this close.
    double core_radius = 0.5;
    std::string element = "Ms";     ///< element name used in `pair_coeff * * FILE Ms`
    std::string comment;            ///< free text for the first comment line (e.g. the case file)
};

/// The four setfl tables of one element, on uniform grids starting at 0.
struct EamTables {
    double drho = 0.0;                 ///< density step
    double dr = 0.0;                   ///< distance step
    double cutoff = 0.0;               ///< LAMMPS cutoff: the potential's largest range
    double mass = 1.0;                 ///< mass written in the element block
    double lattice_constant = 1.0;     ///< informative: r0 (hex) or the fcc cube edge sqrt(2) r0
    std::string lattice_type;          ///< informative: "hex" or "fcc"
    std::vector<double> embedding;     ///< F(k drho), k = 0 .. Nrho-1
    std::vector<double> density;       ///< rho(k dr) = K(k dr), k = 0 .. Nr-1
    std::vector<double> r_times_pair;  ///< (k dr) phi(k dr), k = 0 .. Nr-1
};

/// Tabulates the potential of @p params in dimension @p dim at uniform @p temperature.
/// Throws mesotherm::Error on invalid parameters or options.
EamTables make_eam_tables(const PotentialParams& params, int dim, double temperature, double mass,
                          const LammpsExportOptions& options = {});

/// Writes @p tables in setfl format (three comment lines, element line, grid line, element
/// block, F table, rho table, r*phi table; five values per line, 17 significant digits).
void write_setfl(const EamTables& tables, const LammpsExportOptions& options, std::ostream& out);

/// Writes @p system as a LAMMPS data file for `atom_style atomic`: one atom type, ids 1..N in
/// state order, positions wrapped into the box on periodic axes with image flags, velocities.
/// 2D systems get z bounds [-0.5, 0.5] (use `dimension 2`, z periodic). Requires a uniform mass.
void write_lammps_data(const System& system, const std::string& title, std::ostream& out);

/// The LAMMPS `boundary` letters for @p box: `p` periodic, `s` (shrink-wrapped) free, z `p` in 2D.
std::string lammps_boundary(const Box& box);

/// make_eam_tables + write_setfl into @p eam_path and write_lammps_data into @p data_path, with the
/// mass of @p system (which must be uniform). Throws mesotherm::Error naming a file it cannot write.
void export_lammps(const PotentialParams& params, int dim, double temperature, const System& system,
                   const std::string& eam_path, const std::string& data_path,
                   const LammpsExportOptions& options = {});

}  // namespace mesotherm
