#pragma once
// When a per-particle loop is worth an OpenMP team.

namespace mesotherm {

/// Loops over fewer particles run on the calling thread alone. Below this a fork/join costs
/// more than it saves, and on a loaded machine (ctest -j2, two simulations at once) a team
/// waits on a descheduled member: a 100-particle implicit run took 25x longer with 2 threads.
inline constexpr int min_particles_for_threads = 1024;

inline bool worth_threading(int particles) { return particles >= min_particles_for_threads; }

}  // namespace mesotherm
