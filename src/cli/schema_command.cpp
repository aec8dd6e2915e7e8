// `mesotherm resolve CASE.toml`: the case with every option resolved, as TOML.
// `mesotherm schema` (hidden, for developers): the tables of docs/case-files.md, generated
// from the one declaration of every option (src/io/case_schema.hpp).
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "mesotherm/io/case_schema.hpp"

namespace mesotherm::cli {
namespace {

struct ResolveOptions {
    std::string case_path;
    std::vector<std::string> overrides;
};

struct SchemaOptions {
    std::string section;  ///< one section's table; empty: every section, between markers
    std::string update;   ///< a Markdown file whose marked tables are regenerated in place
    std::string check;    ///< a Markdown file whose marked tables must be up to date
};

std::string read_text(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path + ": cannot open");
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

int print_schema(const SchemaOptions& options) {
    if (!options.update.empty() || !options.check.empty()) {
        const std::string path = options.update.empty() ? options.check : options.update;
        const std::string text = read_text(path);
        const std::string generated = with_case_option_tables(text);
        if (!options.check.empty()) {
            if (generated == text) return exit_success;
            std::cerr << path << ": the option tables differ from the schema; regenerate them with "
                      << "`mesotherm schema --update " << path << "`\n";
            return exit_failure;
        }
        if (generated == text) return exit_success;
        std::ofstream file(path, std::ios::binary | std::ios::trunc);
        file << generated;
        if (!file) throw Error(path + ": cannot write");
        std::cout << path << ": option tables regenerated\n";
        return exit_success;
    }
    if (!options.section.empty()) {
        try {
            std::cout << case_options_markdown(options.section);
        } catch (const Error& error) {
            throw InputError(error.what());
        }
        return exit_success;
    }
    std::string last;
    for (const CaseOptionInfo& option : case_options()) {
        if (option.section == last) continue;
        last = option.section;
        std::cout << "<!-- schema:begin " << last << " -->\n" << case_options_markdown(last) << "<!-- schema:end -->\n\n";
    }
    return exit_success;
}

}  // namespace

Command add_resolve_command(CLI::App& program) {
    auto options = std::make_shared<ResolveOptions>();
    CLI::App* resolve = program.add_subcommand(
        "resolve", "Print the case with every option resolved (defaults written out) as TOML");
    add_case_arguments(resolve, options->case_path, options->overrides);
    return Command{resolve, [options] {
                       std::cout << resolved_case_text(load_case_input(options->case_path, options->overrides));
                       return exit_success;
                   }};
}

Command add_schema_command(CLI::App& program) {
    auto options = std::make_shared<SchemaOptions>();
    CLI::App* schema = program.add_subcommand("schema", "Print the case-file option tables (Markdown)");
    schema->group("");  // a developer's tool: not listed in --help
    schema->add_option("--section", options->section, "only this section's table (e.g. system)");
    schema->add_option("--update", options->update, "regenerate the marked tables of this Markdown file in place");
    schema->add_option("--check", options->check, "exit 1 when the marked tables of this Markdown file are stale");
    return Command{schema, [options] { return print_schema(*options); }};
}

}  // namespace mesotherm::cli
