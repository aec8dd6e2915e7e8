#pragma once
/// @file case_section_reader.hpp
/// @brief Private to the case-file reader: typed, range-checked access to one section.
///
/// A reader of a top-level section or a [[group]] entry may only ask for keys declared in
/// the schema (io/case_schema.hpp); finish() rejects every other key of the case.

#include <set>
#include <string>
#include <vector>

#include "io/case_document.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {

/// An allowed interval for a number, with a readable description for messages.
struct Range {
    double lo = -1e308;    ///< lower bound (-1e308: none)
    double hi = 1e308;     ///< upper bound (1e308: none)
    bool lo_open = false;  ///< lo itself excluded
    bool hi_open = false;  ///< hi itself excluded

    /// Every finite number.
    static Range any() { return {}; }
    /// value > 0
    static Range positive() { return {0.0, 1e308, true, false}; }
    /// value >= 0
    static Range non_negative() { return {0.0, 1e308, false, false}; }
    /// value >= @p lo
    static Range at_least(double lo) { return {lo, 1e308, false, false}; }
    /// value > @p lo
    static Range above(double lo) { return {lo, 1e308, true, false}; }
    /// @p lo <= value <= @p hi
    static Range between(double lo, double hi) { return {lo, hi, false, false}; }

    /// True when @p value lies in the interval.
    bool contains(double value) const;
    /// E.g. "must be > 0" or "must be in [0, 1]".
    std::string requirement() const;
};

/// Reads one `[section]` of a case. Each accessor returns the fallback when the key is
/// absent, checks type and range otherwise, and records the key as known.
class SectionReader {
public:
    /// Reader for top-level table @p section of @p document (absent: every key defaults).
    SectionReader(const CaseDocument& document, std::string section);
    /// Reader for @p table (may be null: every key defaults), named @p section in messages;
    /// used for entries of `[[group]]` (@p schema_section "group": only its declared keys)
    /// and inline tables such as `system.thermal_velocity` (@p schema_section empty).
    SectionReader(const CaseDocument& document, std::string section, const TomlValue* table,
                  std::string schema_section = "");

    /// A reader of the inline table at @p key (named "section.key"); absent: every key defaults.
    SectionReader table(const std::string& key);
    /// The raw value at @p key (recorded as known), or nullptr when absent.
    const TomlValue* raw(const std::string& key) { return lookup(key); }

    /// The section name, e.g. "system".
    const std::string& section() const { return section_; }
    /// True when the section (or inline table) is in the case at all.
    bool present() const { return table_ != nullptr; }
    /// The case document being read.
    const CaseDocument& document() const { return document_; }
    /// True when the case sets @p key (it is recorded as known).
    bool has(const std::string& key);

    /// A finite number (integers accepted) inside @p range.
    double real(const std::string& key, double fallback, const Range& range = Range::any());
    /// An integer inside @p range.
    int integer(const std::string& key, int fallback, const Range& range = Range::any());
    /// A boolean.
    bool boolean(const std::string& key, bool fallback);
    /// An array of finite numbers (integers accepted); with @p allow_infinite, +-inf too.
    std::vector<double> reals(const std::string& key, const std::vector<double>& fallback,
                              bool allow_infinite = false);
    /// A string.
    std::string text(const std::string& key, const std::string& fallback);
    /// An array of integers, each inside @p range.
    std::vector<int> integers(const std::string& key, const std::vector<int>& fallback,
                              const Range& range = Range::any());
    /// An array of strings.
    std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& fallback);

    /// A string turned into an enum by @p parse (e.g. parse_lattice_kind); a
    /// mesotherm::Error from @p parse is re-thrown naming the file and key.
    template <class Parse>
    auto choice(const std::string& key, const std::string& fallback, Parse parse)
        -> decltype(parse(std::string())) {
        const std::string name = text(key, fallback);
        try {
            return parse(name);
        } catch (const Error& error) {
            fail(key, error.what());
        }
    }

    /// Throws mesotherm::Error naming the file, line and `section.key` with @p problem
    /// (an empty @p key names the whole section).
    [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
    /// Throws for the first key of the section that no accessor asked for.
    void finish() const;

private:
    const TomlValue* lookup(const std::string& key);
    std::string dotted(const std::string& key) const { return section_ + "." + key; }

    const CaseDocument& document_;
    std::string section_;
    const TomlValue* table_ = nullptr;
    std::string schema_section_;  ///< declared section whose keys alone may be asked for; empty: any
    std::set<std::string> known_keys_;
};

}  // namespace mesotherm
