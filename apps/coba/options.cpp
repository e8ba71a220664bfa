#include "coba/options.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <vector>

#include "coba/io/number.hpp"

namespace coba::apps {
namespace {

/// The value as a number, or an error text.
std::string check_number(const std::string& text, const std::function<bool(double)>& ok, const std::string& expected) {
  double x = 0.0;
  std::size_t used = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    return fmt::format("expected {}, got \"{}\"", expected, text);
  }
  if (used != text.size() || !std::isfinite(x) || !ok(x)) return fmt::format("expected {}, got {}", expected, text);
  return {};
}

CLI::Validator number_check(std::function<bool(double)> ok, std::string expected) {
  return CLI::Validator(
      [ok = std::move(ok), expected](std::string& text) { return check_number(text, ok, expected); }, expected);
}

/// Levenshtein distance, for suggestions.
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// "; did you mean \"PREFIXx\"?" for the nearest of `names` within about a
/// third of the word, else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& names, const std::string& prefix = "") {
  const std::string* best = nullptr;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = distance(word, n);
    if (d < best_distance) {
      best_distance = d;
      best = &n;
    }
  }
  return best == nullptr ? std::string() : fmt::format("; did you mean \"{}{}\"?", prefix, *best);
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) out.push_back(c->get_name());
  return out;
}

/// The option names `command` takes (its own, and --help / --version up the chain).
bool takes_option(const CLI::App& command, const std::string& name) {
  for (const CLI::App* a = &command; a != nullptr; a = a->get_parent()) {
    if (a->get_option_no_throw(name) != nullptr) return true;
  }
  return false;
}

std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> out;
  for (const CLI::Option* o : command.get_options()) {
    for (const std::string& n : o->get_lnames()) out.push_back("--" + n);
    for (const std::string& n : o->get_snames()) out.push_back("-" + n);
  }
  return out;
}

std::string path_of(const CLI::App& command) {
  std::string out = command.get_name();
  for (const CLI::App* a = command.get_parent(); a != nullptr && a->get_parent() != nullptr; a = a->get_parent()) {
    out = a->get_name() + " " + out;
  }
  return out;
}

}  // namespace

CLI::Validator at_least(double lo) {
  return number_check([lo](double x) { return x >= lo; }, "a number >= " + io::human_number(lo));
}

CLI::Validator above(double lo) {
  return number_check([lo](double x) { return x > lo; }, "a number > " + io::human_number(lo));
}

CLI::Validator between(double lo, double hi) {
  return number_check([lo, hi](double x) { return x >= lo && x <= hi; },
                      "a number from " + io::human_number(lo) + " to " + io::human_number(hi));
}

void require_finite_numbers(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    if (type.rfind("FLOAT", 0) == 0) o->check(number_check([](double) { return true; }, "a finite number"));
    // strtoull reads "-1" as 2^64 - 1: a negative count or seed must not wrap silently.
    if (type.rfind("UINT", 0) == 0) {
      o->check(CLI::Validator(
          [](std::string& text) {
            return text.find('-') == std::string::npos ? std::string()
                                                        : fmt::format("expected a whole number >= 0, got {}", text);
          },
          ""));
    }
  }
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) require_finite_numbers(*sub);
}

std::string unknown_names(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* command = &app;
  int k = 1;
  // Down the command words while the command has subcommands.
  while (k < argc && !command->get_subcommands([](const CLI::App*) { return true; }).empty()) {
    const std::string word = argv[k];
    if (word.empty() || word[0] == '-') break;
    const std::vector<const CLI::App*> match =
        command->get_subcommands([&word](const CLI::App* c) { return c->check_name(word); });
    if (match.empty()) {
      const std::string prefix = command == &app ? "" : path_of(*command) + " ";
      return fmt::format("unknown command \"{}{}\"{} (coba {}--help lists them)", prefix, word,
                         suggestion(word, command_names(*command), prefix), prefix);
    }
    command = match.front();
    ++k;
  }
  for (; k < argc; ++k) {
    const std::string word = argv[k];
    if (word == "--") break;
    const bool long_name = word.size() > 2 && word.rfind("--", 0) == 0;
    const bool short_name = word.size() == 2 && word[0] == '-' && std::isalpha(static_cast<unsigned char>(word[1])) != 0;
    if (!long_name && !short_name) continue;
    const std::string name = word.substr(0, word.find('='));
    if (takes_option(*command, name)) continue;
    const std::string path = path_of(*command);
    return fmt::format("unknown option {}{}{} (coba {}--help lists them)", name, path.empty() ? "" : " for \"" + path + "\"",
                       suggestion(name, option_names(*command)), path.empty() ? "" : path + " ");
  }
  return {};
}

}  // namespace coba::apps
