// The schema of case files: the declarations of every section (each case_<section>.cpp
// declares its own options next to the code that reads them), looked up by the readers,
// printed as the docs' tables and written back as the resolved case.
#include "io/case_schema.hpp"

#include <map>
#include <regex>

#include <fmt/format.h>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_schema.hpp"

namespace mesotherm {
namespace {

std::vector<OptionSpec> all_declarations() {
    std::vector<OptionSpec> all;
    for (auto declare : {potential_options, system_options, dissipation_options, heat_options, material_options, body_options, group_options,
                         wall_options, integrator_options, run_options})
        for (OptionSpec& option : declare()) all.push_back(std::move(option));
    return all;
}

// The section's options as TOML lines "key = value" (those that apply to @p c).
std::string option_lines(const Case& c, const std::string& section, std::size_t entry) {
    std::string text;
    for (const OptionSpec& option : case_schema()) {
        if (option.section != section) continue;
        const std::optional<TomlValue> value = option.value(c, entry);
        if (value) text += toml_key_text(option.key) + " = " + toml_inline_text(*value) + "\n";
    }
    return text;
}

std::vector<std::string> sections_in_order() {
    std::vector<std::string> sections;
    for (const OptionSpec& option : case_schema())
        if (sections.empty() || sections.back() != option.section) sections.push_back(option.section);
    return sections;
}

// A table cell holds no line break and no unescaped '|'.
std::string cell(const std::string& text) {
    std::string out;
    for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
    return out;
}

}  // namespace

std::string doc_number(double value) {
    static const std::regex padded_exponent(R"(e([+-]?)0*(\d))");
    std::string text = std::regex_replace(fmt::format("{}", value), padded_exponent, "e$1$2");
    return std::regex_replace(text, std::regex(R"(e\+)"), "e");
}

std::string doc_range(const Range& range) {
    if (range.lo < -1e307 && range.hi > 1e307) return "";
    const std::string requirement = range.requirement();
    const std::string prefix = "must be ";
    std::string text = requirement.rfind(prefix, 0) == 0 ? requirement.substr(prefix.size()) : requirement;
    if (text.rfind("in ", 0) == 0) text = text.substr(3);
    return text;
}

std::string doc_choices(const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + ("`\"" + name + "\"`");
    return text;
}

const Case& default_case() {
    static const Case defaults;
    return defaults;
}

const std::vector<OptionSpec>& case_schema() {
    static const std::vector<OptionSpec> schema = all_declarations();
    return schema;
}

const OptionSpec* find_option(const std::string& section, const std::string& key) {
    for (const OptionSpec& option : case_schema())
        if (option.section == section && option.key == key) return &option;
    return nullptr;
}

bool is_declared_section(const std::string& section) {
    for (const OptionSpec& option : case_schema())
        if (option.section == section) return true;
    return false;
}

void read_declared_options(const std::string& section_name, SectionReader& section, Case& result) {
    for (const OptionSpec& option : case_schema())
        if (option.section == section_name) option.read(section, result);
}

std::vector<CaseOptionInfo> case_options() {
    std::vector<CaseOptionInfo> options;
    for (const OptionSpec& option : case_schema())
        options.push_back({option.section, option.key, option.type, option.default_text, option.range_text, option.doc});
    return options;
}

std::string case_options_markdown(const std::string& section) {
    require(is_declared_section(section), "the case schema has no section '" + section + "'");
    std::string text = "| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
    for (const OptionSpec& option : case_schema())
        if (option.section == section)
            text += fmt::format("| `{}` | {} | {} | {} | {} |\n", option.key, cell(option.type), cell(option.default_text),
                                cell(option.range_text), cell(option.doc));
    return text;
}

std::string with_case_option_tables(const std::string& markdown) {
    static const std::regex begin(R"(<!-- schema:begin ([a-z_]+) -->)");
    const std::string end_marker = "<!-- schema:end -->";
    std::string out;
    std::smatch match;
    std::string rest = markdown;
    while (std::regex_search(rest, match, begin)) {
        const std::string section = match[1];
        const std::size_t line_end = rest.find('\n', match.position(0));
        require(line_end != std::string::npos, "schema marker for '" + section + "' ends the file");
        const std::size_t end = rest.find(end_marker, line_end);
        require(end != std::string::npos, "<!-- schema:begin " + section + " --> has no " + end_marker);
        out += rest.substr(0, line_end + 1) + case_options_markdown(section);
        rest = rest.substr(end);
    }
    return out + rest;
}

std::string resolved_case_text(const Case& c) {
    std::string text;
    for (const std::string& section : sections_in_order()) {
        if (section == "group" || section == "body" || section == "wall" || section == "material") {
            const std::size_t entries = section == "group"      ? c.groups.size()
                                        : section == "body"     ? c.bodies.size()
                                        : section == "material" ? c.materials.size()
                                                                : c.model.walls.size();
            for (std::size_t k = 0; k < entries; ++k)
                text += (text.empty() ? "" : "\n") + ("[[" + section + "]]\n") + option_lines(c, section, k);
            continue;
        }
        text += (text.empty() ? "" : "\n") + ("[" + section + "]\n") + option_lines(c, section, 0);
    }
    return text;
}

}  // namespace mesotherm
