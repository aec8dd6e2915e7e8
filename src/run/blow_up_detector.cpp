#include "run/blow_up_detector.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

}  // namespace

BlowUpDetector::BlowUpDetector(const Simulation& simulation, std::int64_t first_step)
    : simulation_(simulation), layout_(simulation.layout()), box_(simulation.system().box()),
      ids_(simulation.particle_ids()) {
    good_.time = simulation.time();
    good_.step = first_step;
    good_.y = Eigen::Map<const Vector>(simulation.state(), layout_.size());
    good_.flows = simulation.flows();
    rebalances_ = simulation.rebalances();
}

void BlowUpDetector::follow_migration(const Simulation& simulation) {
    if (simulation.rebalances() == rebalances_) return;
    // The particles moved between processes at the state the simulation stands at, which
    // passed the last check: it is the last good state, in the new layout.
    rebalances_ = simulation.rebalances();
    const std::lock_guard<std::mutex> lock(mutex_);
    layout_ = simulation.layout();
    ids_ = simulation.particle_ids();
    good_.time = simulation.time();
    good_.y = Eigen::Map<const Vector>(simulation.state(), layout_.size());
}

std::string BlowUpDetector::find_blow_up(const double* y) const {
    const std::int64_t n = layout_.size();
    for (std::int64_t i = 0; i < n; ++i) {
        if (std::isfinite(y[i])) continue;
        return fmt::format("the {} of particle {} is not finite ({})", block_long_name(layout_.block_of(i)),
                           ids_[std::size_t(layout_.particle_of(i))], y[i]);
    }
    for (int axis = 0; axis < layout_.dim; ++axis) {
        if (box_.periodic(axis)) continue;
        const double margin = runaway_box_lengths * box_.length(axis);
        const double lo = box_.lo[axis] - margin, hi = box_.hi[axis] + margin;
        for (int p = 0; p < layout_.particles; ++p) {
            const double x = y[layout_.index(Block::Position, p, axis)];
            if (x >= lo && x <= hi) continue;
            return fmt::format("particle {} flew out of the box: {} = {:.6g} lies more than {} box lengths ({:.6g}) "
                               "beyond the box [{:.6g}, {:.6g}] on the free axis {}",
                               ids_[p], axis_name(axis), x, runaway_box_lengths, margin, box_.lo[axis], box_.hi[axis],
                               axis_name(axis));
        }
    }
    return {};
}

void BlowUpDetector::check(double t, const double* y) {
    const std::string cause = find_blow_up(y);
    const std::int64_t step = good_.step + 1;
    const auto fail_on_blow_up = [&] {
        if (!cause.empty())
            throw Error(fmt::format("blow-up at t = {} (step {}): {}; the last good state is at t = {} (step {})", t,
                                    step, cause, good_.time, good_.step));
    };
    // Every process keeps the same last good step, so all fail together.
    simulation_.model().agree_on_failure(fail_on_blow_up);
    const EnergyFlows flows = simulation_.flows();
    const std::lock_guard<std::mutex> lock(mutex_);
    good_.time = t;
    good_.step = step;
    good_.y = Eigen::Map<const Vector>(y, layout_.size());
    good_.flows = flows;
}

}  // namespace mesotherm
