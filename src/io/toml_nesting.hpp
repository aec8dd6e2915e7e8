#pragma once
/// @file toml_nesting.hpp
/// @brief Private to the case-file reader: finds arrays and inline tables nested too deep.
///
/// toml11 3.7 parses nested arrays and inline tables by recursion, one level per bracket, and
/// overflows the stack on a value nested some thousand deep (found by fuzz_case_file), so the
/// reader refuses deep nesting before toml11 sees the text.

#include <cstddef>
#include <optional>
#include <string_view>

namespace mesotherm {

/// Deepest nesting of '[' and '{' the case reader accepts (table headers count 1 or 2).
inline constexpr int max_toml_nesting = 64;

/// The 1-based line of the first bracket that opens level max_toml_nesting + 1 (strings and
/// comments skipped), or nothing when the text stays within the limit.
std::optional<std::size_t> first_too_deep_nesting(std::string_view text);

}  // namespace mesotherm
