#pragma once
// Internal: watches every accepted step of a run for a blow-up (a non-finite value, a
// particle flown far out of the box) and keeps the last state that passed, so that a run
// that blows up can still checkpoint a good state.

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "mesotherm/simulation.hpp"

namespace mesotherm {

/// A state that passed every check, with what its checkpoint needs.
struct GoodState {
    double time = 0.0;
    std::int64_t step = 0;   ///< H5MD step number
    Vector y;                ///< [x, v, T]
    EnergyFlows flows;       ///< the model's flows at that step
};

class BlowUpDetector {
public:
    /// A particle farther than this many edge lengths beyond the box on a free axis has flown
    /// away: no mesotherm case lets matter travel that far from where it started.
    static constexpr double runaway_box_lengths = 2.0;

    /// Takes the current state of @p simulation (H5MD step @p first_step) as the first good one.
    BlowUpDetector(const Simulation& simulation, std::int64_t first_step);

    /// Checks the accepted step (t, y); throws mesotherm::Error ("blow-up at t = ...: cause")
    /// when it has blown up, else records it as the last good state.
    void check(double t, const double* y);

    /// Takes the new layout after particles migrated between processes (Simulation::rebalances
    /// changed); call after every advance.
    void follow_migration(const Simulation& simulation);

    /// The last state that passed (for the thread that calls check()).
    const GoodState& last_good() const { return good_; }
    /// A copy of the last state that passed, safe from any thread.
    GoodState last_good_copy() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return good_;
    }

private:
    std::string find_blow_up(const double* y) const;

    const Simulation& simulation_;
    StateLayout layout_;
    Box box_;
    std::vector<int> ids_;  // particle id of each particle in the state (this process's, when distributed)
    GoodState good_;
    std::int64_t rebalances_ = 0;  // the simulation's re-cuts the layout belongs to
    mutable std::mutex mutex_;  // good_ is read by the stop watchdog's thread
};

}  // namespace mesotherm
