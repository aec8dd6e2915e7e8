// libFuzzer target: the bytes of an H5MD file -> frames, observables and parameters, or a
// mesotherm::Error. The bytes go to a scratch file (the reader opens paths), private to
// this process.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace {

std::string scratch_path() {
    const char* directory = std::getenv("TMPDIR");
    return std::string(directory ? directory : "/tmp") + "/mesotherm-fuzz-h5md-" + std::to_string(::getpid()) + ".h5";
}

void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
    std::fclose(file);
}

void read_everything(const std::string& path) {
    const mesotherm::H5mdReader reader(path);
    (void)reader.box();
    (void)reader.masses();
    (void)reader.steps();
    (void)reader.times();
    for (std::int64_t i = 0; i < reader.frame_count(); ++i) (void)reader.read_frame(i);
    for (const std::string& name : reader.observable_names()) (void)reader.observable(name);
    (void)reader.case_text();
    (void)reader.solver_statistics();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = scratch_path();
    write_bytes(path, data, size);
    try {
        read_everything(path);
    } catch (const mesotherm::Error&) {
        // The contract: a damaged file is a mesotherm::Error.
    }
    std::remove(path.c_str());
    return 0;
}
