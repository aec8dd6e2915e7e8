#pragma once
/// @file case_option_builders.hpp
/// @brief Private to the case-file reader: declare an option of a plain struct member in
/// one line. The default is the member's value in a default-constructed Case (the struct's
/// own default), so it is written nowhere else.
///
///     real_option("potential", "V0", MESOTHERM_CASE_FIELD(potential.V0), Range::positive(),
///                 "well depth of the pair potential", "2.0")

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/case_schema.hpp"
#include "mesotherm/enum_names.hpp"

/// The member at @p path of a Case, as a generic accessor (const Case gives a const reference).
#define MESOTHERM_CASE_FIELD(path) [](auto& c) -> auto& { return c.path; }

namespace mesotherm {

/// A number for the docs: shortest round-trip text, exponents without padding ("1e-6").
std::string doc_number(double value);
/// The docs' form of @p range: "> 0", "[0, 1]", "" for any number.
std::string doc_range(const Range& range);
/// `"a"`, `"b"`, `"c"` for the docs.
std::string doc_choices(const std::vector<std::string>& names);
/// The declared section's own defaults: a Case nobody has read into.
const Case& default_case();

/// A number (integers accepted) inside @p range.
template <class Field>
OptionSpec real_option(std::string section, std::string key, Field field, Range range, std::string doc,
                       std::string example) {
    OptionSpec option{std::move(section), key, "number", doc_number(field(default_case())), doc_range(range),
                      std::move(doc), false, std::move(example), {}, {}, {}};
    option.read = [key, field, range](SectionReader& reader, Case& c) {
        field(c) = reader.real(key, field(c), range);
    };
    option.value = [field](const Case& c, std::size_t) { return std::optional<TomlValue>(TomlValue(field(c))); };
    return option;
}

/// An integer inside @p range (the member may be any integer type).
template <class Field>
OptionSpec integer_option(std::string section, std::string key, Field field, Range range, std::string doc,
                          std::string example) {
    OptionSpec option{std::move(section), key, "integer",
                      std::to_string(static_cast<long long>(field(default_case()))), doc_range(range),
                      std::move(doc), false, std::move(example), {}, {}, {}};
    option.read = [key, field, range](SectionReader& reader, Case& c) {
        using Integer = std::remove_reference_t<decltype(field(c))>;
        field(c) = static_cast<Integer>(reader.integer(key, static_cast<int>(field(c)), range));
    };
    option.value = [field](const Case& c, std::size_t) {
        return std::optional<TomlValue>(TomlValue(static_cast<std::int64_t>(field(c))));
    };
    return option;
}

/// true or false.
template <class Field>
OptionSpec boolean_option(std::string section, std::string key, Field field, std::string doc) {
    const bool fallback = field(default_case());
    OptionSpec option{std::move(section), key, "boolean", fallback ? "true" : "false", "", std::move(doc),
                      false, fallback ? "false" : "true", {}, {}, {}};
    option.read = [key, field](SectionReader& reader, Case& c) { field(c) = reader.boolean(key, field(c)); };
    option.value = [field](const Case& c, std::size_t) { return std::optional<TomlValue>(TomlValue(field(c))); };
    return option;
}

/// One of the names in @p names, the enum's table (include/mesotherm/enum_names.hpp): the docs list
/// its names, the value is written by name. @p parse reads the text (it words the error message).
template <class Field, class Enum, std::size_t N, class Parse>
OptionSpec choice_option(std::string section, std::string key, Field field, const EnumName<Enum> (&names)[N],
                         Parse parse, std::string doc, std::string example) {
    const auto name = [&names](Enum value) { return std::string(name_of(names, value)); };
    OptionSpec option{std::move(section), key, "string", "`\"" + name(field(default_case())) + "\"`",
                      doc_choices(enum_names(names)), std::move(doc), true, std::move(example), {}, {}, {}};
    option.read = [key, field, name, parse](SectionReader& reader, Case& c) {
        field(c) = reader.choice(key, name(field(c)), parse);
    };
    option.value = [field, name](const Case& c, std::size_t) {
        return std::optional<TomlValue>(TomlValue(name(field(c))));
    };
    return option;
}

/// Any string.
template <class Field>
OptionSpec text_option(std::string section, std::string key, Field field, std::string doc, std::string example) {
    const std::string fallback = field(default_case());
    OptionSpec option{std::move(section), key, "string", fallback.empty() ? "`\"\"`" : "`\"" + fallback + "\"`",
                      "", std::move(doc), true, std::move(example), {}, {}, {}};
    option.read = [key, field](SectionReader& reader, Case& c) { field(c) = reader.text(key, field(c)); };
    option.value = [field](const Case& c, std::size_t) { return std::optional<TomlValue>(TomlValue(field(c))); };
    return option;
}

/// An option whose reading and writing need code of their own (relations with other keys,
/// computed defaults, inline tables); the docs' texts are given.
inline OptionSpec custom_option(std::string section, std::string key, std::string type, std::string default_text,
                                std::string range_text, std::string doc, std::string example,
                                std::function<void(SectionReader&, Case&)> read,
                                std::function<std::optional<TomlValue>(const Case&, std::size_t)> value) {
    return OptionSpec{std::move(section), std::move(key), std::move(type), std::move(default_text),
                      std::move(range_text), std::move(doc), false, std::move(example), {},
                      std::move(read), std::move(value)};
}

/// A TOML array of the first @p count entries of @p values.
template <class Values>
TomlValue toml_array(const Values& values, std::size_t count) {
    TomlValue::array_type entries;
    for (std::size_t k = 0; k < count; ++k) entries.emplace_back(values[k]);
    return TomlValue(entries);
}

}  // namespace mesotherm
