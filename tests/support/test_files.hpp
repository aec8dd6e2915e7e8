#pragma once
// File and shell helpers shared by the tests that run the `mesotherm` program or read case files.

#include <filesystem>
#include <string>
#include <vector>

namespace mesotherm::testing {

/// This test process's own scratch directory, `<gtest TempDir>/<prefix><pid>`, created on the
/// first call. It is removed when the process's tests end and all passed (kept after a failure).
std::filesystem::path process_scratch(const std::string& prefix);

/// The whole content of @p path ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);

/// The text of case file @p path with its one occurrence of @p from replaced by @p to (an example
/// run at another speed); throws mesotherm::Error when the file cannot be read or lacks @p from.
std::string case_text_with(const std::filesystem::path& path, const std::string& from, const std::string& to);

/// @p word in single quotes for /bin/sh, embedded quotes escaped.
std::string shell_quoted(const std::string& word);

/// Stems of the *.toml files in @p dir, sorted (the bad-input cases of tests/data/cases).
std::vector<std::string> toml_stems(const std::filesystem::path& dir);

}  // namespace mesotherm::testing
