#pragma once
// Private to compare_*.cpp: the reference solution of a comparison, computed or read from its cache.

#include <string>

#include "mesotherm/compare.hpp"

namespace mesotherm::detail {

/// The reference solution of compare_integrators and where it came from.
struct LoadedReference {
    ReferenceState state;
    std::string key;
    bool from_cache = false;
    int computations = 0;
};

/// Integrates @p system with @p reference options to @p t_end, or reads the result from
/// @p cache_path when that file holds the same key; writes the cache after computing.
LoadedReference load_or_compute_reference(const System& system, const ModelOptions& model,
                                          const IntegratorOptions& reference, double t_end,
                                          const std::string& cache_path);

}  // namespace mesotherm::detail
