#include "io/case_document.hpp"

#include <cmath>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "io/toml_nesting.hpp"
#include "io/utf8.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

// toml11 must never see text that is not UTF-8 (see io/utf8.hpp).
void require_utf8(const std::string& text, const std::string& name) {
    const auto fault = first_invalid_utf8(text);
    if (!fault) return;
    throw Error(fmt::format("{}:{}: malformed TOML: byte 0x{:02X} at offset {} is not valid UTF-8 "
                            "(TOML text must be UTF-8)",
                            name, fault->line, fault->byte, fault->offset));
}

// toml11 recurses once per nesting level (see io/toml_nesting.hpp).
void require_shallow_nesting(const std::string& text, const std::string& name) {
    const auto line = first_too_deep_nesting(text);
    if (!line) return;
    throw Error(fmt::format("{}:{}: malformed TOML: arrays or inline tables nested deeper than {} levels", name,
                            *line, max_toml_nesting));
}

TomlValue parse_toml(const std::string& text, const std::string& name) {
    std::istringstream stream(text);
    return toml::parse<toml::discard_comments, std::map, std::vector>(stream, name);
}

// toml11 reports "[error] toml::parse_key: an invalid key appeared.\n --> file\n | ..."
// over several lines; keep the first line without its prefixes, plus the offending line.
std::string condensed_syntax_error(const toml::syntax_error& error) {
    std::string first_line = error.what();
    first_line = first_line.substr(0, first_line.find('\n'));
    // Compiled once: building a std::regex costs more than parsing a small case.
    static const std::regex error_tag(R"(^\[error\]\s*)"), toml_function(R"(^toml::\w+:\s*)"),
        bad_format(R"(^bad format:\s*)");
    first_line = std::regex_replace(first_line, error_tag, "");
    first_line = std::regex_replace(first_line, toml_function, "");
    first_line = std::regex_replace(first_line, bad_format, "");
    std::string message = first_line;
    const std::string source_line = error.location().line_str();
    if (!source_line.empty()) message += " near `" + source_line + "`";
    return message;
}

bool is_bare_word(const std::string& text) {
    static const std::regex bare_word(R"([A-Za-z_][A-Za-z0-9_+-]*)");
    return std::regex_match(text, bare_word);
}

bool is_key_part(const std::string& text) {
    static const std::regex key_part(R"([A-Za-z0-9_-]+)");
    return std::regex_match(text, key_part);
}

}  // namespace

CaseDocument::CaseDocument(const std::string& text, const std::string& name) : name_(name) {
    require_utf8(text, name_);
    require_shallow_nesting(text, name_);
    try {
        root_ = parse_toml(text, name);
    } catch (const toml::syntax_error& error) {
        throw Error(name_ + ":" + std::to_string(error.location().line()) +
                    ": malformed TOML: " + condensed_syntax_error(error));
    }
}

void CaseDocument::apply_override(const std::string& assignment,
                                  const std::function<bool(const std::string&, const std::string&)>& takes_text) {
    const auto bad = [&](const std::string& problem) {
        throw Error(name_ + ": bad --set '" + assignment + "': " + problem);
    };
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos) bad("expected section.key=value");
    const std::string key = assignment.substr(0, equals);
    const std::string value_text = assignment.substr(equals + 1);
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) bad("the key must be section.key, e.g. system.spacing");
    const std::string section = key.substr(0, dot);
    const std::string leaf = key.substr(dot + 1);
    if (!is_key_part(section) || !is_key_part(leaf))
        bad("the key must be section.key with letters, digits, '_' or '-'");
    if (value_text.empty()) bad("the value is empty");
    if (first_invalid_utf8(value_text)) bad("the value is not valid UTF-8");
    if (first_too_deep_nesting(value_text)) bad("the value is nested too deep");

    TomlValue value;
    try {
        value = parse_toml("value = " + value_text + "\n", "--set").at("value");
        if (!value.is_string() && takes_text && takes_text(section, leaf)) value = TomlValue(value_text);
    } catch (const toml::syntax_error&) {
        // A string option takes any text as itself (run.output=out/a.h5 needs no quotes).
        if (takes_text && takes_text(section, leaf)) value = TomlValue(value_text);
    }
    if (value.is_uninitialized()) {
        // Shells make quoting strings awkward, so a bare word stands for itself.
        if (!is_bare_word(value_text))
            bad("the value is not valid TOML (a string with spaces needs quotes: key='some text')");
        value = TomlValue(value_text);
    }

    auto& top = root_.as_table();
    auto found = top.find(section);
    if (found == top.end()) found = top.emplace(section, TomlValue::table_type{}).first;
    if (!found->second.is_table()) bad("'" + section + "' is not a [section] table");
    found->second.as_table()[leaf] = value;
    override_of_key_[key] = assignment;
}

namespace {

// Shortest text that reads back to the same double, kept a TOML float ("1.0", not "1").
std::string float_text(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", value);
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
}

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04X}", static_cast<int>(c));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::string key_text(const std::string& key) { return is_key_part(key) ? key : quoted(key); }

// One value on one line: arrays and tables inline.
std::string inline_text(const TomlValue& value) {
    switch (value.type()) {
        case toml::value_t::boolean: return value.as_boolean() ? "true" : "false";
        case toml::value_t::integer: return std::to_string(value.as_integer());
        case toml::value_t::floating: return float_text(value.as_floating());
        case toml::value_t::string: return quoted(value.as_string().str);
        case toml::value_t::array: {
            std::string text = "[";
            for (const TomlValue& entry : value.as_array())
                text += (text.size() > 1 ? ", " : "") + inline_text(entry);
            return text + "]";
        }
        case toml::value_t::table: {
            std::string text;
            for (const auto& [key, entry] : value.as_table())
                text += (text.empty() ? "" : ", ") + key_text(key) + " = " + inline_text(entry);
            return "{" + text + "}";
        }
        default: return toml::format(value);
    }
}

}  // namespace

std::string toml_inline_text(const TomlValue& value) { return inline_text(value); }
std::string toml_key_text(const std::string& key) { return key_text(key); }

const TomlValue* CaseDocument::find_section(const std::string& section) const {
    const auto& top = root_.as_table();
    const auto found = top.find(section);
    return found == top.end() ? nullptr : &found->second;
}

void CaseDocument::fail(const std::string& what, const TomlValue* value,
                        const std::string& problem) const {
    const auto overridden = override_of_key_.find(what);
    if (overridden != override_of_key_.end())
        throw Error(name_ + ": " + what + " (from --set " + overridden->second + "): " + problem);
    std::string where = name_;
    if (value != nullptr && value->location().file_name() == name_)
        where += ":" + std::to_string(value->location().line());
    throw Error(where + ": " + what + ": " + problem);
}

}  // namespace mesotherm
