#pragma once
// Internal: makes a run the only writer of its output file. The lock is an flock() on
// "<output>.lock" next to the output, so it vanishes with the process however the process
// ends (a stale lock file left by a killed run does not block the next run); the file is
// removed when the run ends normally.

#include <string>

namespace mesotherm {

class OutputLock {
public:
    /// Takes the lock for @p output; throws mesotherm::Error naming the file when another
    /// process holds it (another run writes the same output) or the lock file cannot be made.
    explicit OutputLock(const std::string& output);
    ~OutputLock();
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;

    /// Removes the lock file and releases the lock now (the destructor then does nothing).
    void release();
    /// The lock file's path for @p output.
    static std::string path_for(const std::string& output);

private:
    std::string path_;
    int descriptor_ = -1;
};

}  // namespace mesotherm
