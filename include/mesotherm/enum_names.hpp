#pragma once
/// @file enum_names.hpp
/// @brief The names of an enum's values, written once: each enum whose values appear in case files,
///        the CLI, Python or messages has one table of {value, "name"} entries next to it, and
///        to_string, the parse functions, the case schema's allowed values, the CLI and Python all
///        read that table through these helpers.
///
///     inline constexpr EnumName<Boundary> boundary_names[] = {
///         {Boundary::Periodic, "periodic"}, {Boundary::Free, "free"}};
///     name_of(boundary_names, Boundary::Free)                   // "free"
///     parse_enum(boundary_names, "wall", "boundary")            // throws: unknown boundary 'wall' (known: periodic, free)
///
/// Each value has exactly one entry of Spelling::Name (what to_string gives, in the documented
/// order); Spelling::Alias entries are further spellings parse_enum accepts (e.g. "lennard-jones"
/// for "lj") and no list shows.

#include <cstddef>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"

namespace mesotherm {

/// Whether a table entry is a value's name or another accepted spelling of it.
enum class Spelling {
    Name,  ///< the value's one name: to_string gives it, lists show it
    Alias  ///< also accepted by parse_enum; never written
};

/// One entry of an enum's name table.
template <class Enum>
struct EnumName {
    Enum value;                           ///< the enumerator
    const char* name;                     ///< its spelling in case files, on the command line and in Python
    Spelling spelling = Spelling::Name;   ///< Alias: accepted when reading only
};

/// The name of @p value in @p table; throws mesotherm::Error for a value the table lacks.
template <class Enum, std::size_t N>
const char* name_of(const EnumName<Enum> (&table)[N], Enum value) {
    for (const EnumName<Enum>& entry : table)
        if (entry.value == value && entry.spelling == Spelling::Name) return entry.name;
    throw Error("unknown enumerator value " + std::to_string(static_cast<long long>(value)));
}

/// The names of @p table (aliases left out), in table order.
template <class Enum, std::size_t N>
std::vector<std::string> enum_names(const EnumName<Enum> (&table)[N]) {
    std::vector<std::string> names;
    for (const EnumName<Enum>& entry : table)
        if (entry.spelling == Spelling::Name) names.emplace_back(entry.name);
    return names;
}

/// The value named (or aliased) @p name in @p table; otherwise throws mesotherm::Error
/// "unknown <what> '<name>' (known: a, b, c)", listing the names (not the aliases).
template <class Enum, std::size_t N>
Enum parse_enum(const EnumName<Enum> (&table)[N], const std::string& name, const char* what) {
    for (const EnumName<Enum>& entry : table)
        if (name == entry.name) return entry.value;
    std::string known;
    for (const std::string& each : enum_names(table)) known += (known.empty() ? "" : ", ") + each;
    throw Error("unknown " + std::string(what) + " '" + name + "' (known: " + known + ")");
}

}  // namespace mesotherm
