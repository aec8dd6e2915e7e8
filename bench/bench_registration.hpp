#pragma once
// Registration of the whole-run benchmarks of bench/: one iteration each, timed by the program
// (SetIterationTime) and reported in seconds.

#include <benchmark/benchmark.h>

#include <string>
#include <utility>

namespace mesotherm::bench {

template <class Function, class... Arguments>
void register_whole_run(const std::string& name, Function&& function, Arguments&&... arguments) {
    benchmark::RegisterBenchmark(name.c_str(), std::forward<Function>(function), std::forward<Arguments>(arguments)...)
        ->UseManualTime()
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
}

}  // namespace mesotherm::bench
