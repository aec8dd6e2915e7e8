#include "run/stop_watchdog.hpp"

#include <chrono>
#include <utility>

namespace mesotherm {

StopWatchdog::StopWatchdog(const std::atomic<bool>& flag, double grace_seconds, StopArbiter& arbiter,
                           std::function<void()> take_over)
    : flag_(flag), grace_seconds_(grace_seconds), arbiter_(arbiter), take_over_(std::move(take_over)),
      thread_([this] { watch(); }) {}

StopWatchdog::~StopWatchdog() {
    arbiter_.claim_for_run();  // fails only when a take-over is under way: join() then waits for the exit
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        finished_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void StopWatchdog::wait_for_process_end() {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}

void StopWatchdog::watch() {
    // A signal handler may only set the flag (no notify), so the flag is polled.
    constexpr auto poll = std::chrono::milliseconds(20);
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, poll, [this] { return finished_ || flag_.load(); })) {
    }
    if (finished_) return;
    const auto grace = std::chrono::duration<double>(grace_seconds_);
    if (wake_.wait_for(lock, grace, [this] { return finished_; })) return;
    lock.unlock();
    if (arbiter_.claim_for_watchdog()) take_over_();
}

}  // namespace mesotherm
