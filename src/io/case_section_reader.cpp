#include "io/case_section_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>
#include <stdexcept>

#include "io/case_schema.hpp"

namespace mesotherm {
namespace {

std::string describe_type(const TomlValue& value) {
    switch (value.type()) {
        case toml::value_t::boolean: return "a boolean";
        case toml::value_t::integer: return "an integer";
        case toml::value_t::floating: return "a floating-point number";
        case toml::value_t::string: return "a string";
        case toml::value_t::array: return "an array";
        case toml::value_t::table: return "a table";
        default: return "a date or time";
    }
}

std::string show(const TomlValue& value) {
    return value.is_table() ? "a table" : describe_type(value) + " (" + toml::format(value) + ")";
}

// Edit distance, to suggest the key a typo was meant to be.
std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string format_number(double value) { return fmt::format("{}", value); }

}  // namespace

bool Range::contains(double value) const {
    const bool above_lo = lo_open ? value > lo : value >= lo;
    const bool below_hi = hi_open ? value < hi : value <= hi;
    return above_lo && below_hi;
}

std::string Range::requirement() const {
    const bool bounded_below = lo > -1e307;
    const bool bounded_above = hi < 1e307;
    if (bounded_below && bounded_above)
        return fmt::format("must be in {}{}, {}{}", lo_open ? "(" : "[", format_number(lo),
                           format_number(hi), hi_open ? ")" : "]");
    if (bounded_below) return fmt::format("must be {} {}", lo_open ? ">" : ">=", format_number(lo));
    if (bounded_above) return fmt::format("must be {} {}", hi_open ? "<" : "<=", format_number(hi));
    return "must be a number";
}

SectionReader::SectionReader(const CaseDocument& document, std::string section)
    : document_(document), section_(std::move(section)) {
    if (is_declared_section(section_)) schema_section_ = section_;
    table_ = document_.find_section(section_);
    if (table_ != nullptr && !table_->is_table())
        document_.fail(section_, table_, "expected a [" + section_ + "] table, got " + show(*table_));
}

SectionReader::SectionReader(const CaseDocument& document, std::string section, const TomlValue* table,
                             std::string schema_section)
    : document_(document), section_(std::move(section)), table_(table), schema_section_(std::move(schema_section)) {
    if (table_ != nullptr && !table_->is_table())
        document_.fail(section_, table_, "expected a table, got " + show(*table_));
}

SectionReader SectionReader::table(const std::string& key) {
    const TomlValue* value = lookup(key);
    if (value != nullptr && !value->is_table())
        fail(key, "expected a table such as {key = value, ...}, got " + show(*value));
    return SectionReader(document_, dotted(key), value);
}

bool SectionReader::boolean(const std::string& key, bool fallback) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_boolean()) fail(key, "expected true or false, got " + show(*value));
    return value->as_boolean();
}

std::vector<double> SectionReader::reals(const std::string& key, const std::vector<double>& fallback,
                                         bool allow_infinite) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_array()) fail(key, "expected an array of numbers, got " + show(*value));
    std::vector<double> numbers;
    for (const TomlValue& entry : value->as_array()) {
        double number = 0.0;
        if (entry.is_floating()) {
            number = entry.as_floating();
        } else if (entry.is_integer()) {
            number = static_cast<double>(entry.as_integer());
        } else {
            fail(key, "expected an array of numbers, but an entry is " + show(entry));
        }
        if (std::isnan(number) || (!allow_infinite && std::isinf(number)))
            fail(key, "every entry must be a finite number, got " + format_number(number));
        numbers.push_back(number);
    }
    return numbers;
}

const TomlValue* SectionReader::lookup(const std::string& key) {
    // A programming error, not bad input: every key a reader accepts must be declared once.
    if (!schema_section_.empty() && find_option(schema_section_, key) == nullptr)
        throw std::logic_error("the case reader asked for " + schema_section_ + "." + key +
                               ", which src/io/case_options.cpp does not declare");
    known_keys_.insert(key);
    if (table_ == nullptr) return nullptr;
    const auto& table = table_->as_table();
    const auto found = table.find(key);
    return found == table.end() ? nullptr : &found->second;
}

bool SectionReader::has(const std::string& key) { return lookup(key) != nullptr; }

double SectionReader::real(const std::string& key, double fallback, const Range& range) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    double number = 0.0;
    if (value->is_floating()) {
        number = value->as_floating();
    } else if (value->is_integer()) {
        number = static_cast<double>(value->as_integer());
    } else {
        fail(key, "expected a number, got " + show(*value));
    }
    if (!std::isfinite(number)) fail(key, "must be a finite number, got " + format_number(number));
    if (!range.contains(number)) fail(key, range.requirement() + ", got " + format_number(number));
    return number;
}

int SectionReader::integer(const std::string& key, int fallback, const Range& range) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_integer()) fail(key, "expected an integer, got " + show(*value));
    const auto number = value->as_integer();
    if (!range.contains(static_cast<double>(number)) || std::abs(number) > 1000000000)
        fail(key, range.requirement() + ", got " + std::to_string(number));
    return static_cast<int>(number);
}

std::string SectionReader::text(const std::string& key, const std::string& fallback) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_string()) fail(key, "expected a string, got " + show(*value));
    return value->as_string().str;
}

std::vector<int> SectionReader::integers(const std::string& key, const std::vector<int>& fallback,
                                         const Range& range) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_array()) fail(key, "expected an array of integers, got " + show(*value));
    std::vector<int> numbers;
    for (const TomlValue& entry : value->as_array()) {
        if (!entry.is_integer())
            fail(key, "expected an array of integers, but an entry is " + show(entry));
        const auto number = entry.as_integer();
        if (!range.contains(static_cast<double>(number)) || std::abs(number) > 1000000000)
            fail(key, "every entry " + range.requirement() + ", got " + std::to_string(number));
        numbers.push_back(static_cast<int>(number));
    }
    return numbers;
}

std::vector<std::string> SectionReader::texts(const std::string& key,
                                              const std::vector<std::string>& fallback) {
    const TomlValue* value = lookup(key);
    if (value == nullptr) return fallback;
    if (!value->is_array()) fail(key, "expected an array of strings, got " + show(*value));
    std::vector<std::string> words;
    for (const TomlValue& entry : value->as_array()) {
        if (!entry.is_string()) fail(key, "expected an array of strings, but an entry is " + show(entry));
        words.push_back(entry.as_string().str);
    }
    return words;
}

void SectionReader::fail(const std::string& key, const std::string& problem) const {
    if (key.empty()) document_.fail("[" + section_ + "]", table_, problem);
    const TomlValue* value = nullptr;
    if (table_ != nullptr) {
        const auto& table = table_->as_table();
        const auto found = table.find(key);
        if (found != table.end()) value = &found->second;
    }
    document_.fail(dotted(key), value != nullptr ? value : table_, problem);
}

void SectionReader::finish() const {
    if (table_ == nullptr) return;
    // A declared section names all its keys, including those this case's branch did not ask for.
    std::set<std::string> accepted = known_keys_;
    if (!schema_section_.empty())
        for (const OptionSpec& option : case_schema())
            if (option.section == schema_section_) accepted.insert(option.key);
    for (const auto& entry : table_->as_table()) {
        if (known_keys_.count(entry.first) != 0) continue;
        std::string known;
        std::string suggestion;
        for (const std::string& name : accepted) {
            known += (known.empty() ? "" : ", ") + name;
            if (suggestion.empty() && edit_distance(entry.first, name) <= 2) suggestion = name;
        }
        std::string problem = "unknown key";
        if (!suggestion.empty()) problem += " (did you mean '" + suggestion + "'?)";
        problem += "; [" + section_ + "] takes " + known;
        fail(entry.first, problem);
    }
}

}  // namespace mesotherm
