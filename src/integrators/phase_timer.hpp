#pragma once
/// @file phase_timer.hpp
/// @brief Adds the wall time of a scope to a seconds counter (integrator phase timings).

#include <chrono>

namespace mesotherm {

/// RAII: on destruction adds the elapsed wall time to @p seconds.
class ScopedPhaseTimer {
public:
    /// Starts timing; the elapsed time is added to @p seconds when the scope ends.
    explicit ScopedPhaseTimer(double& seconds)
        : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}
    ~ScopedPhaseTimer() {
        seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    ScopedPhaseTimer(const ScopedPhaseTimer&) = delete;
    ScopedPhaseTimer& operator=(const ScopedPhaseTimer&) = delete;

private:
    double& seconds_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace mesotherm
