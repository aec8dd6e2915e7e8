#pragma once
/// @file case_schema.hpp
/// @brief What every case-file option is, from its one declaration: the reference tables of
///        docs/case-files.md and the case as run with every option resolved.

#include <string>
#include <vector>

#include "mesotherm/io/case_file.hpp"

namespace mesotherm {

/// One case-file option as documented.
struct CaseOptionInfo {
    std::string section;       ///< "system", ...; "group" for the keys of every [[group]]
    std::string key;           ///< key inside the section
    std::string type;          ///< e.g. "number", "array of D integers"
    std::string default_text;  ///< e.g. "1", "`potential.r0`"
    std::string range_text;    ///< e.g. "> 0", "`\"hex\"`, `\"square\"`"; empty: any value of the type
    std::string doc;           ///< what it means, one line
};

/// Every option a case file takes, sections in reading order
/// (potential, system, dissipation, heat, group, integrator, run).
std::vector<CaseOptionInfo> case_options();

/// The Markdown table (header and one row per key) of @p section's options.
/// Throws mesotherm::Error for a section that has no options.
std::string case_options_markdown(const std::string& section);

/// @p markdown with the text between each `<!-- schema:begin SECTION -->` line and the next
/// `<!-- schema:end -->` line replaced by case_options_markdown(SECTION); docs/case-files.md
/// is kept that way. Throws mesotherm::Error on an unclosed marker or an unknown section.
std::string with_case_option_tables(const std::string& markdown);

/// The case as run with every option resolved: each section with every key that applies,
/// at its value in @p c (defaults written out, paths absolute, the checkpoint path
/// resolved), at full precision. Parsing it again gives the same Case, and the same text.
std::string resolved_case_text(const Case& c);

}  // namespace mesotherm
