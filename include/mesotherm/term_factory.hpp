#pragma once
/// @file term_factory.hpp
/// @brief How a model gets its terms: a list of factories, each building one term for the
///        particles a model holds (OpenMM's Force::createImpl). The built-in terms come from
///        builtin_term_factories(); a host's terms join the same list, so a model rebuilt for
///        another set of particles (a process's part under MPI, after migration) gets them too.

#include <functional>
#include <memory>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

/// What a factory sees when it builds its term.
struct TermContext {
    /// The particles of the model being built (on one process: the whole system; under MPI this
    /// process's particles followed by ghost copies of its neighbours' particles).
    const System& system;
    const ModelOptions& options;  ///< the model's options (validated)
    /// Particle id (column of the whole system) of each particle of @p system.
    const std::vector<int>& particle_ids;
    /// The terms built so far for this model, in evaluation order (a term may read one of them).
    const std::vector<std::unique_ptr<Term>>& built;
};

/// Builds one term for @p context, or returns null when the options ask for none. Called once
/// per model the term serves: it must not keep state between calls that a second model would see.
using TermFactory = std::function<std::unique_ptr<Term>(const TermContext& context)>;

/// The built-in terms, in evaluation order: conservative potential, dissipation, conduction,
/// external loads (group forces, gravity), smooth walls, kinematics (each factory returns null
/// when the options leave its term out).
std::vector<TermFactory> builtin_term_factories();

/// The first term of @p context.built that is a @p T, or null.
template <class T>
T* find_built_term(const TermContext& context) {
    for (const std::unique_ptr<Term>& term : context.built)
        if (auto* found = dynamic_cast<T*>(term.get())) return found;
    return nullptr;
}

}  // namespace mesotherm
