#pragma once
// Internal: answers a stop request that the run's own thread cannot answer in time because it
// is inside one long library call (a sparse factorisation at 1e4 particles takes a minute and
// cannot be interrupted). After a grace period a second thread takes over the run's ending.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace mesotherm {

/// Who ends a stopped run: the run's own thread or the watchdog. Exactly one of them does.
class StopArbiter {
public:
    /// Claims the ending for the run's own thread; false when the watchdog has it already.
    bool claim_for_run() { return claim(Owner::Run); }
    /// Claims the ending for the watchdog; false when the run's thread has it already.
    bool claim_for_watchdog() { return claim(Owner::Watchdog); }

private:
    enum class Owner { None, Run, Watchdog };
    bool claim(Owner who) {
        Owner expected = Owner::None;
        return owner_.compare_exchange_strong(expected, who) || expected == who;
    }
    std::atomic<Owner> owner_{Owner::None};
};

/// Watches @p flag from a thread of its own. Once the flag has been raised for
/// @p grace_seconds and the arbiter still has no owner, it claims the ending and calls
/// @p take_over (which ends the process). The destructor stops the thread.
class StopWatchdog {
public:
    StopWatchdog(const std::atomic<bool>& flag, double grace_seconds, StopArbiter& arbiter,
                 std::function<void()> take_over);
    /// Claims the ending for the run's thread (unless the watchdog has it) and stops the thread.
    ~StopWatchdog();
    /// For the run's thread once the watchdog has taken over: waits for the process to end.
    [[noreturn]] static void wait_for_process_end();
    StopWatchdog(const StopWatchdog&) = delete;
    StopWatchdog& operator=(const StopWatchdog&) = delete;

private:
    void watch();

    const std::atomic<bool>& flag_;
    double grace_seconds_;
    StopArbiter& arbiter_;
    std::function<void()> take_over_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool finished_ = false;
    std::thread thread_;  // last: starts after every member it reads
};

}  // namespace mesotherm
