#include "dockerfile.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace connect2d::deploy_test {

namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<const Instruction*> Stage::all(const std::string& keyword) const {
  std::vector<const Instruction*> found;
  for (const Instruction& i : instructions)
    if (i.keyword == keyword) found.push_back(&i);
  return found;
}

std::string Stage::last(const std::string& keyword) const {
  const auto found = all(keyword);
  return found.empty() ? std::string() : found.back()->arguments;
}

std::vector<std::pair<std::string, std::string>> Dockerfile::environment(const Stage& stage) {
  std::vector<std::pair<std::string, std::string>> settings;
  for (const Instruction* env : stage.all("ENV")) {
    // ENV NAME=value NAME2="value 2" ... (the legacy "ENV NAME value" form is not used here).
    const std::string& a = env->arguments;
    std::size_t i = 0;
    while (i < a.size()) {
      while (i < a.size() && std::isspace(static_cast<unsigned char>(a[i]))) ++i;
      if (i >= a.size()) break;
      const auto eq = a.find('=', i);
      if (eq == std::string::npos) throw std::runtime_error("ENV without '=': " + a);
      const std::string name = a.substr(i, eq - i);
      std::string value;
      i = eq + 1;
      if (i < a.size() && a[i] == '"') {
        const auto close = a.find('"', i + 1);
        value = a.substr(i + 1, close - i - 1);
        i = close + 1;
      } else {
        while (i < a.size() && !std::isspace(static_cast<unsigned char>(a[i]))) value += a[i++];
      }
      settings.emplace_back(name, value);
    }
  }
  return settings;
}

Dockerfile parse_dockerfile(const std::string& text) {
  Dockerfile file;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  Instruction current;
  bool continuing = false;
  auto finish = [&] {
    if (current.keyword == "FROM") {
      // FROM [--platform=...] image [AS name]
      std::istringstream words(current.arguments);
      std::vector<std::string> w;
      for (std::string x; words >> x;)
        if (x.rfind("--", 0) != 0) w.push_back(x);
      Stage stage;
      stage.base = w.empty() ? "" : w[0];
      if (w.size() >= 3 && upper(w[1]) == "AS") stage.name = w[2];
      file.stages.push_back(stage);
    }
    current.stage = static_cast<int>(file.stages.size()) - 1;
    if (current.stage < 0) throw std::runtime_error("instruction before FROM on line " + std::to_string(current.line));
    file.stages.back().instructions.push_back(current);
  };
  while (std::getline(lines, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;  // comments and blank lines, also inside continuations
    std::string part = t;
    const bool continues = part.back() == '\\';
    if (continues) part = trim(part.substr(0, part.size() - 1));
    if (!continuing) {
      const auto space = part.find_first_of(" \t");
      current = Instruction{};
      current.keyword = upper(part.substr(0, space));
      current.arguments = space == std::string::npos ? "" : trim(part.substr(space));
      current.line = number;
    } else if (!part.empty()) {
      current.arguments += (current.arguments.empty() ? "" : " ") + part;
    }
    continuing = continues;
    if (!continuing) finish();
  }
  if (continuing) throw std::runtime_error("the Dockerfile ends in a continuation line");
  return file;
}

Dockerfile load_dockerfile() { return parse_dockerfile(slurp(source_path("docker/Dockerfile"))); }

std::vector<std::string> exec_form(const std::string& text) {
  const nlohmann::json words = nlohmann::json::parse(text);
  if (!words.is_array()) throw std::runtime_error("not an exec form: " + text);
  return words.get<std::vector<std::string>>();
}

Healthcheck parse_healthcheck(const std::string& arguments) {
  Healthcheck h;
  std::size_t i = 0;
  while (arguments.compare(i, 2, "--") == 0) {
    const auto end = std::min(arguments.find(' ', i), arguments.size());
    const std::string option = arguments.substr(i + 2, end - i - 2);
    const auto eq = option.find('=');
    h.options[option.substr(0, eq)] = eq == std::string::npos ? "" : option.substr(eq + 1);
    i = arguments.find_first_not_of(' ', end);
    if (i == std::string::npos) throw std::runtime_error("HEALTHCHECK without a command");
  }
  if (arguments.compare(i, 4, "CMD ") != 0) throw std::runtime_error("HEALTHCHECK without CMD: " + arguments);
  h.command = exec_form(arguments.substr(i + 4));
  return h;
}

double duration_seconds(const std::string& text) {
  if (text.empty()) return -1;
  double total = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(text.substr(i), &used);
    } catch (const std::exception&) {
      return -1;
    }
    i += used;
    std::string unit;
    while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) unit += text[i++];
    if (unit.empty() || unit == "s") total += value;
    else if (unit == "ms") total += value / 1000;
    else if (unit == "m") total += value * 60;
    else if (unit == "h") total += value * 3600;
    else return -1;
  }
  return total;
}

}  // namespace connect2d::deploy_test
