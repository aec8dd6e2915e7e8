// libFuzzer target: case-file text -> mesotherm::Case or mesotherm::Error, nothing else, and
// a Case's as-run text reads back to the same text.
// Any other exception, a crash, a sanitizer report, a hang or a leak is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include <toml.hpp>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
// The reader's own guards, private to it: toml11 must not see what they refuse.
#include "io/toml_nesting.hpp"
#include "io/utf8.hpp"

namespace {

// A lattice of millions of particles is valid input, but building it and its neighbour list
// takes longer under the sanitizers than libFuzzer's timeout allows: a hang report with
// nothing wrong (CI at stop 17, cells = [100000, 10]). The reader is what is fuzzed, so such
// systems are skipped; products above the reader's own limit (1e7) still reach its error.
constexpr double largest_fuzzed_cell_product = 1000.0;
constexpr double reader_lattice_limit = 1e7;

bool builds_a_large_lattice(const std::string& text) {
    if (mesotherm::first_invalid_utf8(text) || mesotherm::first_too_deep_nesting(text)) return false;
    try {
        std::istringstream stream(text);
        const toml::value document = toml::parse(stream, "fuzz-input");
        const toml::array& cells = toml::find(document, "system", "cells").as_array();
        double product = 1.0;
        for (const toml::value& count : cells) product *= double(count.as_integer());
        return product > largest_fuzzed_cell_product && product <= reader_lattice_limit;
    } catch (...) {
        return false;  // not TOML, or no integer cells: the reader's business
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    if (builds_a_large_lattice(text)) return 0;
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
