#include "run/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mesotherm/error.hpp"

namespace mesotherm {

std::string OutputLock::path_for(const std::string& output) { return output + ".lock"; }

OutputLock::OutputLock(const std::string& output) : path_(path_for(output)) {
    descriptor_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (descriptor_ < 0)
        throw Error("run.output '" + output + "': cannot create the lock file '" + path_ + "': " + std::strerror(errno));
    if (::flock(descriptor_, LOCK_EX | LOCK_NB) != 0) {
        const int saved = errno;
        ::close(descriptor_);
        descriptor_ = -1;
        if (saved == EWOULDBLOCK)
            throw Error("run.output '" + output + "' is being written by another run (it holds the lock '" + path_ +
                        "'); give this run another output");
        throw Error("run.output '" + output + "': cannot lock '" + path_ + "': " + std::strerror(saved));
    }
}

OutputLock::~OutputLock() { release(); }

void OutputLock::release() {
    if (descriptor_ < 0) return;
    ::unlink(path_.c_str());  // while still holding the lock, so no other run is using this file
    ::close(descriptor_);
    descriptor_ = -1;
}

}  // namespace mesotherm
