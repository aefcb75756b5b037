// vocabulary: one name per idea across the commands (docs/OPTIONS.md). Old spellings of a
// renamed option stay accepted with a one-line note on stderr; an unknown option gets the
// nearest valid name (edit distance); `subdiv help-options [--markdown]` prints every option of
// every command from CLI11's own lists, which is how docs/OPTIONS.md is generated (and checked:
// tests/apps/cli_options_doc_test.cpp).
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

namespace subdiv::cli {

//! The note printed when an old spelling is used: "subdiv: note: --samples is now --msaa".
void note_old_spelling(const std::string& old_name, const std::string& new_name);

//! Accept `old_name` (hidden from --help) as a spelling of `new_name`, storing into the same
//! variable, with a note each time it is used. Chain ->check(...) as on the new option.
template <class T>
CLI::Option* add_old_spelling(CLI::App& sub, const std::string& old_name, T& variable, const std::string& new_name) {
  return sub.add_option(old_name, variable, "old spelling of " + new_name + " (accepted with a note)")
      ->group("")
      ->each([old_name, new_name](const std::string&) { note_old_spelling(old_name, new_name); });
}

//! Levenshtein distance (insertions, deletions, substitutions).
int edit_distance(const std::string& a, const std::string& b);

//! For an ExtrasError of `command` (a subcommand of `app`, or null): "unknown option '--tolerence'
//! for tessellate; did you mean --tolerance?" ("" when no unexpected argument is an option).
std::string unknown_option_hint(const CLI::App& app, const CLI::App* command, const std::string& extras_message);

//! Every option of every subcommand of `app` (and the global ones): a Markdown table per command
//! (markdown) or aligned text.
std::string options_table(const CLI::App& app, bool markdown);

}  // namespace subdiv::cli
