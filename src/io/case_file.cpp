#include "mesotherm/io/case_file.hpp"

#include <fstream>
#include <sstream>

#include "io/case_document.hpp"
#include "io/case_section_reader.hpp"
#include "io/case_sections.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

/// A section this version reads, in reading order (later readers may use earlier results).
struct SectionEntry {
    const char* name;
    void (*read)(SectionReader&, Case&);
};

constexpr SectionEntry known_sections[] = {
    {"potential", read_potential_section},
    {"system", read_system_section},
};

/// Sections of the full case-file format that this version does not read yet.
constexpr const char* planned_sections[] = {"dissipation", "heat", "group", "integrator", "run"};

std::string known_section_list() {
    std::string list;
    for (const SectionEntry& entry : known_sections)
        list += (list.empty() ? "[" : ", [") + std::string(entry.name) + "]";
    return list;
}

bool is_known(const std::string& name) {
    for (const SectionEntry& entry : known_sections)
        if (name == entry.name) return true;
    return false;
}

bool is_planned(const std::string& name) {
    for (const char* planned : planned_sections)
        if (name == planned) return true;
    return false;
}

void reject_unknown_sections(const CaseDocument& document) {
    for (const auto& entry : document.top_level()) {
        const std::string& name = entry.first;
        if (is_known(name)) continue;
        const TomlValue& value = entry.second;
        const bool array_of_tables = value.is_array() && !value.as_array().empty() &&
                                     value.as_array().front().is_table();
        const std::string shown = array_of_tables ? "[[" + name + "]]" : "[" + name + "]";
        if (!value.is_table() && !array_of_tables)
            document.fail(name, &value,
                          "top-level keys are not allowed; put it in a section such as " +
                              known_section_list());
        if (is_planned(name))
            document.fail(shown, &value,
                          "section not supported by this version of mesotherm yet (it reads " +
                              known_section_list() + ")");
        document.fail(shown, &value, "unknown section (known: " + known_section_list() + ")");
    }
}

}  // namespace

std::string Case::annotated_text() const {
    std::string text = source_text;
    if (!text.empty() && text.back() != '\n') text += '\n';
    if (!overrides.empty()) {
        text += "\n# Overrides applied on top of this file (--set):\n";
        for (const std::string& assignment : overrides) text += "#   " + assignment + "\n";
    }
    return text;
}

Case parse_case(const std::string& toml_text, const std::string& name,
                const std::vector<std::string>& overrides) {
    CaseDocument document(toml_text, name);
    for (const std::string& assignment : overrides) document.apply_override(assignment);
    reject_unknown_sections(document);

    Case result;
    result.name = name;
    result.source_text = toml_text;
    result.overrides = overrides;
    for (const SectionEntry& entry : known_sections) {
        SectionReader section(document, entry.name);
        entry.read(section, result);
    }
    return result;
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream file(path, std::ios::binary);
    require(static_cast<bool>(file), path + ": cannot open case file");
    std::ostringstream text;
    text << file.rdbuf();
    require(!file.bad(), path + ": cannot read case file");
    return parse_case(text.str(), path, overrides);
}

}  // namespace mesotherm
