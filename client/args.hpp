// A small declarative parser for command-line options: long names (--name VALUE, --name=VALUE),
// optional one-letter aliases (-n VALUE, -nVALUE), flags, value choices, "--" and "-" (stdin).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace connect2d::cli {

struct ParsedArgs {
  std::map<std::string, std::string> values;  // by long name; the last occurrence wins
  std::map<std::string, std::vector<std::string>> occurrences;  // by long name; every value, in order
  std::set<std::string> flags;
  std::vector<std::string> positionals;
  // With ArgParser::stop_at_positional: the arguments from the first positional on, unparsed.
  std::vector<std::string> rest;

  bool has(const std::string& name) const { return flags.count(name) > 0 || values.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  // Every value given for a repeatable option, in order (empty when not given).
  std::vector<std::string> all(const std::string& name) const;
};

class ArgParser {
 public:
  // A flag takes no value.
  ArgParser& flag(std::string name, char short_name, std::string help);
  // An option takes one value; with `choices`, only those are accepted.
  ArgParser& option(std::string name, char short_name, std::string value_name, std::string help,
                    std::vector<std::string> choices = {});
  // Stop at the first positional argument and hand it and everything after it back in `rest`
  // (for global options in front of a subcommand).
  ArgParser& stop_at_positional(bool stop = true);

  // Throws UsageError.
  ParsedArgs parse(const std::vector<std::string>& args) const;

  // The option list for --help, aligned, one option per line.
  std::string help() const;

 private:
  struct Spec {
    std::string name;
    char short_name;
    std::string value_name;  // empty for a flag
    std::string help;
    std::vector<std::string> choices;
  };
  const Spec* find_long(const std::string& name) const;
  const Spec* find_short(char c) const;
  static void store(const Spec& spec, const std::string& value, ParsedArgs& out);

  std::vector<Spec> specs_;
  bool stop_at_positional_ = false;
};

// The input of a command that takes exactly one: its only positional argument. Throws UsageError
// naming `what` ("input image") when there is none or more than one.
std::string sole_input(const ParsedArgs& args, const std::string& what, const std::string& missing_hint = "");

}  // namespace connect2d::cli
