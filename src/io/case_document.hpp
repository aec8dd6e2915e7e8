#pragma once
/// @file case_document.hpp
/// @brief Private to the case-file reader: the parsed TOML of one case, its `--set`
/// overrides, and one-line error messages that point at a file, line and key.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <toml.hpp>

namespace mesotherm {

/// A TOML value with keys kept in sorted order, so reading and reporting are deterministic.
using TomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;

/// The parsed text of a case file plus the overrides applied on top of it.
class CaseDocument {
public:
    /// Parses @p text; @p name stands for the file in messages. Throws mesotherm::Error
    /// with a one-line "name:line: malformed TOML: ..." message on a syntax error.
    CaseDocument(const std::string& text, const std::string& name);

    /// Applies one `section.key=value` override (value parsed as TOML, a bare word taken
    /// as a string; for a key @p takes_text says is a string, any value that is not a TOML
    /// string is taken as the string itself). Throws mesotherm::Error on a malformed assignment.
    void apply_override(const std::string& assignment,
                        const std::function<bool(const std::string& section, const std::string& key)>&
                            takes_text = {});


    /// The name used for the file in messages.
    const std::string& name() const { return name_; }
    /// The top-level table.
    const TomlValue::table_type& top_level() const { return root_.as_table(); }
    /// The value of top-level entry @p section, or nullptr when there is none.
    const TomlValue* find_section(const std::string& section) const;

    /// Throws mesotherm::Error "file[:line]: <what> [(from --set ...)]: <problem>".
    /// @p what is usually a dotted key; @p value, when given, supplies the line number.
    [[noreturn]] void fail(const std::string& what, const TomlValue* value,
                           const std::string& problem) const;

private:
    std::string name_;
    TomlValue root_;
    std::map<std::string, std::string> override_of_key_;  ///< "section.key" -> the --set text
};

/// @p value on one line (arrays and tables inline) at full precision, as TOML.
std::string toml_inline_text(const TomlValue& value);
/// @p key as a TOML key: bare when it can be, quoted otherwise.
std::string toml_key_text(const std::string& key);

}  // namespace mesotherm
