// libFuzzer target: case-file text -> mesotherm::Case or mesotherm::Error, nothing else.
// Any other exception, a crash, a sanitizer report, a hang or a leak is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // A name in a directory that does not exist: relative paths in the text
        // (system.initial_state) cannot reach real files.
        const mesotherm::Case parsed = mesotherm::parse_case(text, "/nonexistent-fuzz-dir/case.toml");
        (void)parsed;
    } catch (const mesotherm::Error&) {
        // The contract: bad text is a mesotherm::Error.
    }
    return 0;
}
