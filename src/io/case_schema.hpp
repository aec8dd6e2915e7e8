#pragma once
/// @file case_schema.hpp
/// @brief Private to the case-file reader: the one declaration of every case-file option.
///
/// Each OptionSpec says once what a key is (section, key, type, default, range, one-line
/// doc, an example value) and how it is read into a Case and written back from one. The
/// section readers (case_<section>.cpp) read their keys by looping over these declarations;
/// a SectionReader refuses to look up an undeclared key; `--set` knows from here which keys
/// take text; resolved_case_text() writes every option from here; and the tables of
/// docs/case-files.md are generated from here (case_options_markdown). The declarations
/// live in case_options.cpp, in reading order.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/case_section_reader.hpp"
#include "mesotherm/io/case_file.hpp"

namespace mesotherm {

/// One declared case-file option.
struct OptionSpec {
    std::string section;        ///< "system", ...; "group" for the entries of [[group]]
    std::string key;            ///< key inside the section
    std::string type;           ///< for the docs: "number", "array of D integers", ...
    std::string default_text;   ///< for the docs: the default (generated from the structs' defaults)
    std::string range_text;     ///< for the docs: the allowed values (generated from the Range or choices)
    std::string doc;            ///< one line: what the option means
    bool takes_text = false;    ///< the value is a string: `--set key=some/path.h5` needs no quotes
    /// A valid value (TOML) other than the default; the round-trip test sets it.
    std::string example;
    /// `section.key=value` assignments the example needs (e.g. a method that takes a dt).
    std::vector<std::string> example_context;
    /// Reads the key from @p section into the Case (the key absent: its default). For
    /// [[group]] options the target is the last entry of Case::groups.
    std::function<void(SectionReader& section, Case& result)> read;
    /// The value as run, or nothing when the option does not apply (e.g. system.cells with an
    /// initial_state); @p entry indexes Case::groups for [[group]] options.
    std::function<std::optional<TomlValue>(const Case& c, std::size_t entry)> value;

    /// Docs' texts and example context that the builders cannot derive (chainable).
    OptionSpec&& with_default(std::string text) && { default_text = std::move(text); return std::move(*this); }
    OptionSpec&& with_range(std::string text) && { range_text = std::move(text); return std::move(*this); }
    OptionSpec&& with_context(std::vector<std::string> context) && {
        example_context = std::move(context);
        return std::move(*this);
    }
};

/// Every declared option, sections in reading order, keys in reading order within a section.
const std::vector<OptionSpec>& case_schema();
/// The declaration of `section.key` (section "group" for [[group]] entries), or nullptr.
const OptionSpec* find_option(const std::string& section, const std::string& key);
/// True when @p section has declared options.
bool is_declared_section(const std::string& section);

/// Reads every declared option of @p section_name from @p section, in declaration order.
void read_declared_options(const std::string& section_name, SectionReader& section, Case& result);

}  // namespace mesotherm
