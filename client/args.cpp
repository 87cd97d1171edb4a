#include "args.hpp"

#include <algorithm>
#include <utility>

#include "cli.hpp"

namespace connect2d::cli {
namespace {

std::string join(const std::vector<std::string>& items, const std::string& last_separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last_separator : ", ";
    out += items[i];
  }
  return out;
}

}  // namespace

std::optional<std::string> ParsedArgs::value(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> ParsedArgs::all(const std::string& name) const {
  const auto it = occurrences.find(name);
  if (it == occurrences.end()) return {};
  return it->second;
}

ArgParser& ArgParser::flag(std::string name, char short_name, std::string help) {
  specs_.push_back({std::move(name), short_name, "", std::move(help), {}});
  return *this;
}

ArgParser& ArgParser::option(std::string name, char short_name, std::string value_name, std::string help,
                             std::vector<std::string> choices) {
  specs_.push_back({std::move(name), short_name, std::move(value_name), std::move(help), std::move(choices)});
  return *this;
}

ArgParser& ArgParser::stop_at_positional(bool stop) {
  stop_at_positional_ = stop;
  return *this;
}

const ArgParser::Spec* ArgParser::find_long(const std::string& name) const {
  for (const Spec& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const ArgParser::Spec* ArgParser::find_short(char c) const {
  for (const Spec& s : specs_) {
    if (s.short_name != 0 && s.short_name == c) return &s;
  }
  return nullptr;
}

void ArgParser::store(const Spec& spec, const std::string& value, ParsedArgs& out) {
  if (!spec.choices.empty() &&
      std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end()) {
    throw UsageError("invalid value '" + value + "' for --" + spec.name + " (expected " +
                     join(spec.choices, " or ") + ")");
  }
  out.values[spec.name] = value;
  out.occurrences[spec.name].push_back(value);
}

ParsedArgs ArgParser::parse(const std::vector<std::string>& args) const {
  ParsedArgs out;
  bool options_done = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const bool is_option = !options_done && arg.size() > 1 && arg[0] == '-';
    if (!is_option) {
      if (stop_at_positional_) {
        out.rest.assign(args.begin() + static_cast<std::ptrdiff_t>(i), args.end());
        return out;
      }
      out.positionals.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_done = true;
      continue;
    }
    const Spec* spec = nullptr;
    std::optional<std::string> inline_value;
    std::string shown;  // the option as the user wrote it, for messages
    if (arg[1] == '-') {
      const std::size_t eq = arg.find('=');
      const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      if (eq != std::string::npos) inline_value = arg.substr(eq + 1);
      shown = "--" + name;
      spec = find_long(name);
    } else {
      shown = arg.substr(0, 2);
      spec = find_short(arg[1]);
      if (arg.size() > 2) inline_value = arg.substr(2);
      if (spec != nullptr && spec->value_name.empty() && inline_value) {
        throw UsageError("unknown option '" + arg + "'");
      }
    }
    if (spec == nullptr) throw UsageError("unknown option '" + shown + "'");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError(shown + " takes no value");
      out.flags.insert(spec->name);
      continue;
    }
    if (!inline_value) {
      // A following "-" is a value (stdin/stdout); any other dash word is a forgotten value.
      if (i + 1 >= args.size() || (args[i + 1].size() > 1 && args[i + 1][0] == '-')) {
        throw UsageError(shown + " needs a value (" + spec->value_name + ")");
      }
      inline_value = args[++i];
    }
    store(*spec, *inline_value, out);
  }
  return out;
}

std::string ArgParser::help() const {
  std::vector<std::pair<std::string, std::string>> rows;
  std::size_t width = 0;
  for (const Spec& s : specs_) {
    std::string left = s.short_name != 0 ? std::string("-") + s.short_name + ", " : std::string("    ");
    left += "--" + s.name;
    if (!s.value_name.empty()) left += ' ' + s.value_name;
    width = std::max(width, left.size());
    rows.emplace_back(std::move(left), s.help);
  }
  std::string out;
  for (const auto& [left, text] : rows) {
    out += "  " + left + std::string(width - left.size() + 2, ' ') + text + '\n';
  }
  return out;
}

std::string sole_input(const ParsedArgs& args, const std::string& what, const std::string& missing_hint) {
  if (args.positionals.empty()) throw UsageError("missing " + what + missing_hint);
  if (args.positionals.size() > 1)
    throw UsageError("expected one " + what + ", got " + std::to_string(args.positionals.size()));
  return args.positionals.front();
}

}  // namespace connect2d::cli
