#include "apps/cli/vocabulary.h"

#include "apps/cli/commands.h"

#include <algorithm>
#include <cctype>
#include <memory>
#include <sstream>
#include <vector>

namespace subdiv::cli {

void note_old_spelling(const std::string& old_name, const std::string& new_name) {
  std::cerr << "subdiv: note: " << old_name << " is now " << new_name << " (the old spelling still works)\n";
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

namespace {

// "--name" and "-n" spellings of an option (hidden ones included: old spellings are valid).
std::vector<std::string> spellings(const CLI::Option* o) {
  std::vector<std::string> out;
  for (const std::string& s : o->get_snames()) out.push_back("-" + s);
  for (const std::string& l : o->get_lnames()) out.push_back("--" + l);
  return out;
}

std::vector<std::string> valid_names(const CLI::App& app, const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::App* a : {command, &app}) {
    if (!a) continue;
    for (const CLI::Option* o : a->get_options())
      for (const std::string& s : spellings(o)) names.push_back(s);
  }
  return names;
}

bool looks_like_number(const std::string& s) {
  return s.size() > 1 && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.');
}

}  // namespace

std::string unknown_option_hint(const CLI::App& app, const CLI::App* command, const std::string& extras_message) {
  const size_t colon = extras_message.find(": ");
  if (colon == std::string::npos) return "";
  std::istringstream in(extras_message.substr(colon + 2));
  const std::vector<std::string> names = valid_names(app, command);
  const std::string where = command ? " for " + command->get_name() : "";
  std::string token;
  while (in >> token) {
    if (token.size() < 2 || token[0] != '-' || looks_like_number(token)) continue;
    const std::string name = token.substr(0, token.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    std::string best;
    int best_d = 1 << 30;
    auto bare = [](const std::string& n) { return n.substr(std::min(n.find_first_not_of('-'), n.size())); };
    for (const std::string& n : names) {
      const int d = edit_distance(bare(name), bare(n));
      if (d < best_d) best_d = d, best = n;
    }
    const std::string help = command ? "subdiv " + command->get_name() + " --help" : "subdiv --help";
    // A suggestion only when it is near: at most a third of the name's letters differ.
    if (!best.empty() && best_d <= std::max<int>(1, static_cast<int>(bare(name).size()) / 3))
      return "unknown option '" + name + "'" + where + "; did you mean " + best + "? (see " + help + ")";
    return "unknown option '" + name + "'" + where + " (see " + help + ")";
  }
  return "";
}

namespace {

struct Row {
  std::string names, value, description;
};

std::string escape_cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::vector<Row> option_rows(const CLI::App& sub) {
  std::vector<Row> rows;
  for (const CLI::Option* o : sub.get_options()) {
    Row r;
    if (o->get_positional()) {
      r.names = o->get_name(true, false);
      if (r.names.empty()) r.names = o->get_single_name();
      r.names += " (positional" + std::string(o->get_required() ? ", required" : "") + ")";
    } else {
      const std::vector<std::string> s = spellings(o);
      for (size_t i = 0; i < s.size(); ++i) r.names += (i ? ", " : "") + s[i];
      if (o->get_required()) r.names += " (required)";
    }
    r.value = o->get_items_expected_max() == 0 ? "flag" : o->get_type_name();
    r.description = o->get_description();
    rows.push_back(r);
  }
  return rows;
}

void print_rows(std::ostringstream& out, const std::vector<Row>& rows, bool markdown) {
  if (markdown) {
    out << "| option | value | meaning |\n|---|---|---|\n";
    for (const Row& r : rows)
      out << "| `" << r.names << "` | " << escape_cell(r.value) << " | " << escape_cell(r.description) << " |\n";
    return;
  }
  for (const Row& r : rows) out << "  " << r.names << "  [" << r.value << "]\n      " << r.description << "\n";
}

}  // namespace

std::string options_table(const CLI::App& app, bool markdown) {
  std::ostringstream out;
  if (markdown)
    out << "# Options of every command\n\n"
           "Generated from the parsers by `subdiv help-options --markdown > docs/OPTIONS.md`; a test\n"
           "(`CliOptionsDoc`) fails when this file differs from what the parsers say. One name per idea:\n"
           "`--tolerance` (alias `--tol`) for tolerances, `-l/--level`, `-q/--quiet`, `--json`, `--msaa`\n"
           "for image samples, `--prt-samples`/`--directions` for PRT directions. Old spellings are\n"
           "accepted with a one-line note on stderr (listed as \"old spelling of\").\n\n";
  out << (markdown ? "## Global options (before or after the command)\n\n" : "global options:\n");
  print_rows(out, option_rows(app), markdown);
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    out << (markdown ? "\n## `subdiv " + sub->get_name() + "`\n\n" + sub->get_description() + "\n\n"
                     : "\n" + sub->get_name() + ": " + sub->get_description() + "\n");
    print_rows(out, option_rows(*sub), markdown);
  }
  return out.str();
}

namespace {

std::function<int()> setup_help_options(CLI::App& sub) {
  auto markdown = std::make_shared<bool>(false);
  sub.add_flag("--markdown", *markdown, "A Markdown table per command");
  return [&sub, markdown]() {
    std::cout << options_table(*sub.get_parent(), *markdown);
    return 0;
  };
}

}  // namespace

SUBDIV_REGISTER_COMMAND(help_options, "help-options",
                        "Every option of every command (docs/OPTIONS.md is this with --markdown)", setup_help_options);

}  // namespace subdiv::cli
