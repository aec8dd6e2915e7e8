#include "integrators/backends.hpp"

#include "mesotherm/error.hpp"

namespace mesotherm {

const std::vector<IntegratorBackend>& integrator_backends() {
    // A function-local const: built once (thread-safe), read-only after, shared by every simulation.
    static const std::vector<IntegratorBackend> table = [] {
        std::vector<IntegratorBackend> all;
        for (auto contribute : {cvode_backends, erkstep_backends, arkstep_backends, verlet_backends})
            for (const IntegratorBackend& entry : contribute()) all.push_back(entry);
        return all;
    }();
    return table;
}

const IntegratorBackend& integrator_backend(Method method) {
    for (const IntegratorBackend& entry : integrator_backends())
        if (entry.method == method) return entry;
    throw Error("no integrator back end for method " + std::to_string(static_cast<int>(method)));
}

}  // namespace mesotherm
