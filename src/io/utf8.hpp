#pragma once
/// @file utf8.hpp
/// @brief Private to the case-file reader: finds the first byte that is not well-formed UTF-8.
///
/// TOML text must be UTF-8. Debian's toml11 3.7 reads past its buffer when a literal string
/// ('...' or '''...''') holds an invalid sequence (parse_literal_string rewinds a copy of the
/// string's text with an iterator into the whole file), so the reader rejects such text before
/// toml11 sees it.

#include <cstddef>
#include <optional>
#include <string_view>

namespace mesotherm {

/// Where @p text first breaks well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates,
/// nothing above U+10FFFF, the rule toml11 applies), or nothing when all of it is well formed.
struct Utf8Fault {
    std::size_t offset = 0;  ///< byte offset of the sequence's first byte
    std::size_t line = 1;    ///< 1-based line of that byte
    unsigned char byte = 0;  ///< that first byte
};
std::optional<Utf8Fault> first_invalid_utf8(std::string_view text);

}  // namespace mesotherm
