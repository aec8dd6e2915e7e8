#pragma once
/// @file h5md_names.hpp
/// @brief Private to the H5MD writer and reader: the H5MD 1.1 spellings of the box's boundary
///        kinds ("periodic" | "none"), which differ from the case file's (boundary_names).

#include "mesotherm/box.hpp"
#include "mesotherm/enum_names.hpp"

namespace mesotherm {

/// The values of /particles/<group>/box's `boundary` attribute (H5MD 1.1).
inline constexpr EnumName<Boundary> h5md_boundary_names[] = {{Boundary::Periodic, "periodic"},
                                                             {Boundary::Free, "none"}};

/// The attribute of /parameters/solver that lists the statistics' names: the reader opens each
/// by name, since iterating a damaged attribute table crashes libhdf5 1.10 (docs/hardening.md).
inline constexpr const char* h5md_statistic_names_attribute = "names";

/// The statistics `mesotherm run` wrote before the names attribute existed (files of earlier
/// versions carry these, and only these are read from them).
inline constexpr const char* h5md_legacy_statistic_names[] = {
    "steps", "failed_steps", "error_test_failures", "convergence_failures", "refused_states", "trial_rebuilds",
    "rhs_evaluations", "jacobian_setups", "preconditioner_setups", "preconditioner_rescales",
    "preconditioner_solves", "newton_iterations", "linear_iterations", "jacobian_products", "neighbor_rebuilds",
    "model_evaluations", "klu_symbolic_analyses", "rhs_seconds", "jacobian_seconds", "linear_solve_seconds",
    "jacobian_product_seconds", "preconditioner_solve_seconds", "total_seconds"};

}  // namespace mesotherm
