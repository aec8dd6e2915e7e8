// libFuzzer target: case-file text -> mesotherm::Case or mesotherm::Error, nothing else, and
// a Case's as-run text reads back to the same text.
// Any other exception, a crash, a sanitizer report, a hang or a leak is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    // A name in a directory that does not exist: relative paths in the text
    // (system.initial_state) cannot reach real files.
    const std::string name = "/nonexistent-fuzz-dir/case.toml";
    mesotherm::Case parsed;
    try {
        parsed = mesotherm::parse_case(text, name);
    } catch (const mesotherm::Error&) {
        return 0;  // the contract: bad text is a mesotherm::Error
    }
    // The as-run text (every option resolved, from the schema) must read back to itself.
    try {
        if (mesotherm::parse_case(parsed.run_text, name).run_text != parsed.run_text) std::abort();
    } catch (const mesotherm::Error&) {
        std::abort();
    }
    return 0;
}
