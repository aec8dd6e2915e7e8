#include "io/toml_nesting.hpp"

namespace mesotherm {
namespace {

/// Scans TOML text outside strings and comments, counting lines.
class NestingScanner {
public:
    explicit NestingScanner(std::string_view text) : text_(text) {}

    std::optional<std::size_t> first_too_deep() {
        int depth = 0;
        while (at_ < text_.size()) {
            const char c = text_[at_];
            if (c == '#') skip_comment();
            else if (c == '"' || c == '\'') skip_string(c);
            else {
                if (c == '[' || c == '{') {
                    if (++depth > max_toml_nesting) return line_;
                } else if ((c == ']' || c == '}') && depth > 0) {
                    --depth;
                }
                advance();
            }
        }
        return std::nullopt;
    }

private:
    void advance() {
        if (text_[at_] == '\n') ++line_;
        ++at_;
    }
    bool starts_with(std::string_view s) const { return text_.substr(at_, s.size()) == s; }

    void skip_comment() {
        while (at_ < text_.size() && text_[at_] != '\n') advance();
    }

    /// Skips a basic ("...", """...""") or literal ('...', \'\'\'...\'\'\') string; an unterminated
    /// one ends the scan (toml11 reports it).
    void skip_string(char quote) {
        const std::string_view triple = quote == '"' ? "\"\"\"" : "'''";
        const bool multi_line = starts_with(triple);
        for (std::size_t k = 0; k < (multi_line ? 3u : 1u); ++k) advance();
        while (at_ < text_.size()) {
            if (multi_line ? starts_with(triple) : text_[at_] == quote) {
                for (std::size_t k = 0; k < (multi_line ? 3u : 1u); ++k) advance();
                return;
            }
            if (!multi_line && text_[at_] == '\n') return;
            if (quote == '"' && text_[at_] == '\\' && at_ + 1 < text_.size()) advance();  // escaped character
            advance();
        }
    }

    std::string_view text_;
    std::size_t at_ = 0;
    std::size_t line_ = 1;
};

}  // namespace

std::optional<std::size_t> first_too_deep_nesting(std::string_view text) {
    return NestingScanner(text).first_too_deep();
}

}  // namespace mesotherm
