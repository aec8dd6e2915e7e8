// The case-file schema (src/io/case_schema.hpp): every declared option is read from a case
// file and from --set, written back by resolved_case_text(), and documented in
// docs/case-files.md; no reader accepts a key that is not declared.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/case_document.hpp"
#include "io/case_schema.hpp"
#include "io/case_section_reader.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/case_schema.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

const fs::path docs_path = fs::path(MESOTHERM_SOURCE_DIR) / "docs" / "case-files.md";
// Next to tests/data/h5md/small-run.h5, which system.initial_state's example names.
const std::string case_name = (fs::path(MESOTHERM_SOURCE_DIR) / "tests" / "data" / "h5md" / "schema.toml").string();

std::string read_text(const fs::path& path) {
    std::ifstream file(path, std::ios::binary);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

TomlValue parse_value(const std::string& toml_value) {
    std::istringstream stream("value = " + toml_value + "\n");
    return toml::parse<toml::discard_comments, std::map, std::vector>(stream, "example").at("value");
}

// A case file setting each `section.key=value` assignment (sections grouped; "group"
// becomes one [[group]] with a name, "body" one [[body]] with a name and a shape, "wall" one
// [[wall]] with a normal unless it has a shape).
std::string case_text(const std::vector<std::string>& assignments) {
    std::map<std::string, std::string> sections;
    for (const std::string& assignment : assignments) {
        const std::size_t dot = assignment.find('.');
        const std::size_t equals = assignment.find('=');
        const std::string key = assignment.substr(dot + 1, equals - dot - 1);
        sections[assignment.substr(0, dot)] += key + " = " + assignment.substr(equals + 1) + "\n";
    }
    std::string text;
    for (const auto& [section, body] : sections) {
        if (section == "group") {
            const bool named = body.rfind("name = ", 0) == 0;
            text += "[[group]]\n" + std::string(named ? "" : "name = \"g\"\n") + body;
        } else if (section == "body") {
            const bool named = body.find("name = ") != std::string::npos;
            const bool shaped = body.find("shape = ") != std::string::npos;
            text += "[[body]]\n" + std::string(named ? "" : "name = \"b\"\n") +
                    (shaped ? "" : "shape = {kind = \"disc\", center = [5.0, 5.0], radius = 2.0}\n") + body;
        } else if (section == "material") {
            const bool named = body.find("name = ") != std::string::npos;
            text += "[[material]]\n" + std::string(named ? "" : "name = \"m\"\n") + body;
        } else if (section == "wall") {
            const bool oriented = body.find("normal = ") != std::string::npos || body.find("shape = ") != std::string::npos;
            text += "[[wall]]\n" + std::string(oriented ? "" : "normal = [0.0, 1.0]\n") + body;
        } else {
            text += "[" + section + "]\n" + body;
        }
    }
    return text;
}

// The value as read equals the example (a path may have been made absolute).
bool same_value(const TomlValue& read, const TomlValue& example) {
    if (read == example) return true;
    if (!read.is_string() || !example.is_string()) return false;
    const std::string path = read.as_string().str, given = example.as_string().str;
    return path.size() > given.size() && path.compare(path.size() - given.size() - 1, std::string::npos, "/" + given) == 0;
}

std::string shown(const std::optional<TomlValue>& value) { return value ? toml_inline_text(*value) : "(not written)"; }

TEST(CaseSchema, EverySectionReaderAndDocumentedSectionHasOptions) {
    for (const char* section : {"potential", "system", "dissipation", "heat", "material", "body", "group", "integrator", "run"})
        EXPECT_TRUE(is_declared_section(section)) << section;
    EXPECT_GE(case_schema().size(), 60u);
}

TEST(CaseSchema, EveryOptionIsFullyDeclared) {
    for (const OptionSpec& option : case_schema()) {
        const std::string name = option.section + "." + option.key;
        EXPECT_FALSE(option.type.empty()) << name;
        EXPECT_FALSE(option.default_text.empty()) << name;
        EXPECT_FALSE(option.doc.empty()) << name;
        EXPECT_EQ(option.doc.find('\n'), std::string::npos) << name << ": the doc is one line";
        EXPECT_FALSE(option.example.empty()) << name << " needs an example for the round-trip test";
        EXPECT_TRUE(option.read && option.value) << name;
        EXPECT_EQ(find_option(option.section, option.key), &option) << name << " is declared twice";
    }
}

// Set to its example from a case file, each option reads back as that value and it is not
// the default: the reader reads every declared key into the structs, and the writer writes it.
TEST(CaseSchema, EveryOptionRoundTripsFromACaseFile) {
    for (const OptionSpec& option : case_schema()) {
        const std::string name = option.section + "." + option.key;
        SCOPED_TRACE(name + " = " + option.example);
        std::vector<std::string> assignments = option.example_context;
        const Case without = parse_case(case_text(assignments), case_name);
        assignments.push_back(name + "=" + option.example);
        const Case with = parse_case(case_text(assignments), case_name);
        const std::size_t entry = with.groups.empty() ? 0 : with.groups.size() - 1;
        const TomlValue expected = parse_value(option.example);
        const std::optional<TomlValue> read = option.value(with, entry);
        ASSERT_TRUE(read.has_value());
        EXPECT_TRUE(same_value(*read, expected)) << "read back as " << shown(read);
        if (option.section != "group" && option.section != "body")
            EXPECT_FALSE(same_value(option.value(without, 0).value_or(TomlValue()), expected))
                << "the example must differ from the default";
    }
}

// True when @p option's example needs a [[body]] entry, which --set cannot write.
bool needs_a_body(const OptionSpec& option) {
    return std::any_of(option.example_context.begin(), option.example_context.end(),
                       [](const std::string& assignment) { return assignment.rfind("body.", 0) == 0; });
}

// The same through `--set section.key=value` ([[group]], [[body]] and [[wall]] entries cannot be overridden).
TEST(CaseSchema, EveryOptionOfATableSectionRoundTripsFromSet) {
    for (const OptionSpec& option : case_schema()) {
        if (option.section == "group" || option.section == "body" || option.section == "wall" ||
            option.section == "material" || needs_a_body(option))
            continue;
        const std::string name = option.section + "." + option.key;
        SCOPED_TRACE(name + " = " + option.example);
        std::vector<std::string> overrides = option.example_context;
        overrides.push_back(name + "=" + option.example);
        const Case with = parse_case("", case_name, overrides);
        const std::optional<TomlValue> read = option.value(with, 0);
        ASSERT_TRUE(read.has_value());
        EXPECT_TRUE(same_value(*read, parse_value(option.example))) << "read back as " << shown(read);
    }
}

// What README and docs/case-files.md say --set cannot do: reach an entry of [[group]].
TEST(CaseSchema, GroupEntriesCannotBeSet) {
    const std::string with_group = "[[group]]\nname = \"floor\"\nregion = {hi = [inf, 1.0]}\n";
    for (const std::string& text : {std::string(), with_group}) {
        SCOPED_TRACE(text.empty() ? "a case without groups" : "a case with a group");
        try {
            parse_case(text, case_name, {"group.name=other"});
            FAIL() << "--set group.name was accepted";
        } catch (const Error& error) {
            const std::string what = error.what();
            EXPECT_TRUE(what.find("'group' is not a [section] table") != std::string::npos ||
                        what.find("group: expected [[group]] tables") != std::string::npos)
                << what;
        }
    }
}

TEST(CaseSchema, StringOptionsTakeSetValuesWithoutQuotes) {
    const Case c = parse_case("", case_name, {"run.output=out/a b.h5", "run.author=Ada Lovelace", "potential.pair=ostermeyer"});
    EXPECT_EQ(c.run.output, "out/a b.h5");
    EXPECT_EQ(c.run.author, "Ada Lovelace");
    EXPECT_EQ(c.potential.pair, PairForm::Ostermeyer);
    // A number option still needs a number.
    try {
        parse_case("", case_name, {"integrator.skin=wide"});
        FAIL() << "accepted a word for a number";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("integrator.skin (from --set integrator.skin=wide): expected a number"),
                  std::string::npos)
            << error.what();
    }
}

TEST(CaseSchema, NewlyExposedOptionsReachTheStructs) {
    const Case c = parse_case(
        "[integrator]\nmethod = \"arkode-imex\"\nskin = 0.5\nstop_at_output = false\nimplicit_kinematics = false\n"
        "implicit_is_linear = true\nuse_preconditioner = false\nkrylov_dimension = 12\n"
        "[dissipation]\nisotropy_floor = 0.002\nisotropy_full = 0.02\n[run]\nprogress_reports_per_frame = 1\n",
        case_name);
    EXPECT_DOUBLE_EQ(c.model.skin, 0.5);
    EXPECT_FALSE(c.integrator.stop_at_output);
    EXPECT_FALSE(c.model.implicit_kinematics);
    EXPECT_TRUE(c.integrator.implicit_is_linear);
    EXPECT_FALSE(c.integrator.use_preconditioner);
    EXPECT_EQ(c.integrator.krylov_dimension, 12);
    EXPECT_DOUBLE_EQ(c.model.dissipation.isotropy_floor, 0.002);
    EXPECT_DOUBLE_EQ(c.model.dissipation.isotropy_full, 0.02);
    EXPECT_EQ(c.run.progress_reports_per_frame, 1);
}

TEST(CaseSchema, NewlyExposedOptionsAreRangeChecked) {
    const auto message = [](const std::string& text) {
        try {
            parse_case(text, "case.toml");
        } catch (const Error& error) {
            return std::string(error.what());
        }
        return std::string();
    };
    EXPECT_EQ(message("[integrator]\nskin = 0\n"), "case.toml:2: integrator.skin: must be > 0, got 0");
    EXPECT_EQ(message("[integrator]\nkrylov_dimension = -1\n"), "case.toml:2: integrator.krylov_dimension: must be >= 0, got -1");
    EXPECT_EQ(message("[run]\nprogress_reports_per_frame = 0\n"),
              "case.toml:2: run.progress_reports_per_frame: must be >= 1, got 0");
    EXPECT_EQ(message("[dissipation]\nisotropy_floor = 1\n"), "case.toml:2: dissipation.isotropy_floor: must be in (0, 1), got 1");
    EXPECT_NE(message("[integrator]\nimplicit_is_linear = true\n").find("implicit_is_linear applies to arkode-dirk"),
              std::string::npos);
}

// Every key the readers accept is declared: a reader asking for another key is a bug the
// SectionReader reports at once, and an unknown key's message lists exactly the declared ones.
TEST(CaseSchema, ReadersAcceptOnlyDeclaredKeys) {
    const CaseDocument document("[system]\n", "case.toml");
    SectionReader system(document, "system");
    EXPECT_THROW(system.real("undeclared_key", 0.0), std::logic_error);
    for (const char* section : {"potential", "system", "dissipation", "heat", "integrator", "run"}) {
        std::string declared;
        for (const OptionSpec& option : case_schema())
            if (option.section == section) declared += option.key + ",";
        try {
            parse_case("[" + std::string(section) + "]\nzzz = 1\n", case_name);
            ADD_FAILURE() << section << " accepted an undeclared key";
        } catch (const Error& error) {
            const std::string message = error.what();
            const std::string list = message.substr(message.find(" takes ") + 7);
            std::string listed;
            for (std::size_t start = 0; start < list.size();) {
                const std::size_t comma = list.find(", ", start);
                const std::string key = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
                EXPECT_NE(find_option(section, key), nullptr) << section << "." << key << " is accepted but not declared";
                listed += key + ",";
                if (comma == std::string::npos) break;
                start = comma + 2;
            }
            EXPECT_EQ(std::count(listed.begin(), listed.end(), ','), std::count(declared.begin(), declared.end(), ','))
                << section << ": " << message;
        }
    }
}

// The lines of [section] in a resolved text, from its header to the next blank line.
std::string section_block(const std::string& text, const std::string& section) {
    const std::size_t start = text.find("[" + section + "]\n");
    if (start == std::string::npos) return "";
    const std::size_t end = text.find("\n\n", start);
    return text.substr(start, end == std::string::npos ? std::string::npos : end - start + 1);
}

// resolved_case_text() writes every option that applies; parsing it gives the same case.
TEST(CaseSchema, ResolvedTextParsesBackToTheSameCase) {
    const std::vector<std::string> cases = {
        "",
        read_text(fs::path(MESOTHERM_SOURCE_DIR) / "examples" / "melting-slab.toml"),
        "[system]\ninitial_state = \"small-run.h5\"\ninitial_frame = 1\ntemperature = 0.2\n"
        "thermal_velocity = {speed = 0.3, seed = 4}\n[[group]]\nname = \"a\"\nforce = [0.1, 0]\n",
        "[system]\nlattice = \"sc\"\ncells = [3, 4, 5]\nboundary = [\"free\", \"periodic\", \"free\"]\n"
        "[integrator]\nmethod = \"verlet\"\ndt = 0.001\natol = 1e-9\n[run]\nfields = [\"phase\"]\ncheckpoint = \"c.h5\"\n",
    };
    for (const std::string& text : cases) {
        SCOPED_TRACE(text);
        const Case c = parse_case(text, case_name);
        const std::string resolved = resolved_case_text(c);
        for (const OptionSpec& option : case_schema()) {
            if (option.section == "group" || option.section == "body") continue;
            const bool applies = option.value(c, 0).has_value();
            const std::string block = section_block(resolved, option.section);
            EXPECT_EQ(block.find("\n" + option.key + " = ") != std::string::npos, applies)
                << option.section << "." << option.key << " in:\n" << resolved;
        }
        const Case again = parse_case(resolved, case_name);
        EXPECT_EQ(resolved_case_text(again), resolved);
        EXPECT_EQ(again.groups.size(), c.groups.size());
        EXPECT_EQ(again.system.initial_state, c.system.initial_state);
    }
}

TEST(CaseSchema, ResolvedTextOfEveryExampleParsesBackToItself) {
    int examples = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(MESOTHERM_SOURCE_DIR) / "examples")) {
        if (entry.path().extension() != ".toml") continue;
        SCOPED_TRACE(entry.path().string());
        const Case c = load_case(entry.path().string());
        EXPECT_EQ(c.run_text, resolved_case_text(c));
        EXPECT_EQ(parse_case(c.run_text, entry.path().string()).run_text, c.run_text);
        ++examples;
    }
    EXPECT_GE(examples, 3);
}

TEST(CaseSchema, ResolvedTextOfTheDefaultCaseNamesTheDefaults) {
    const std::string text = resolved_case_text(parse_case("", "dir/case.toml"));
    EXPECT_NE(text.find("lattice = \"hex\"\ncells = [10, 10]\nspacing = 1.0\n"), std::string::npos) << text;
    EXPECT_NE(text.find("output = \"results/case.h5\"\n"), std::string::npos) << text;
    EXPECT_EQ(text.find("\ncheckpoint = "), std::string::npos) << "a checkpoint not given follows the output: " << text;
    EXPECT_NE(text.find("skin = 0.3\n"), std::string::npos) << text;
    EXPECT_EQ(text.find("initial_state"), std::string::npos) << text;
}

// First differing line of two texts, for a readable failure.
std::string first_difference(const std::string& have, const std::string& want) {
    std::istringstream a(have), b(want);
    std::string line_a, line_b;
    for (int line = 1;; ++line) {
        const bool more_a = static_cast<bool>(std::getline(a, line_a));
        const bool more_b = static_cast<bool>(std::getline(b, line_b));
        if (!more_a && !more_b) return "";
        if (!more_a || !more_b || line_a != line_b)
            return "line " + std::to_string(line) + ":\n  docs:      " + (more_a ? line_a : "(end)") +
                   "\n  generated: " + (more_b ? line_b : "(end)");
    }
}

TEST(CaseSchema, DocsTablesAreTheGeneratedOnes) {
    const std::string docs = read_text(docs_path);
    ASSERT_FALSE(docs.empty()) << docs_path;
    const std::string generated = with_case_option_tables(docs);
    EXPECT_EQ(docs, generated) << docs_path << " differs from the schema at " << first_difference(docs, generated)
                               << "\nRegenerate its tables with: build/mesotherm schema --update docs/case-files.md";
}

TEST(CaseSchema, DocsHaveATableOfEverySectionAndEveryOption) {
    const std::string docs = read_text(docs_path);
    std::string section;
    for (const OptionSpec& option : case_schema()) {
        if (option.section != section) {
            section = option.section;
            EXPECT_NE(docs.find("<!-- schema:begin " + section + " -->"), std::string::npos)
                << docs_path << " has no table of [" << section << "]";
        }
        EXPECT_NE(docs.find("| `" + option.key + "` |"), std::string::npos)
            << option.section << "." << option.key << " is missing from " << docs_path;
    }
}

TEST(CaseSchema, TableMarkersMustBeClosedAndName) {
    EXPECT_THROW(with_case_option_tables("<!-- schema:begin system -->\n| old |\n"), Error);
    EXPECT_THROW(with_case_option_tables("<!-- schema:begin nosuch -->\n<!-- schema:end -->\n"), Error);
    const std::string table = with_case_option_tables("a\n<!-- schema:begin heat -->\nold\n<!-- schema:end -->\nb\n");
    EXPECT_EQ(table, "a\n<!-- schema:begin heat -->\n" + case_options_markdown("heat") + "<!-- schema:end -->\nb\n");
}

}  // namespace
}  // namespace mesotherm
