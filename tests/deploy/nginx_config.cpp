#include "nginx_config.hpp"

#include <pwd.h>
#include <grp.h>
#include <unistd.h>

#include <cctype>
#include <sstream>
#include <stdexcept>

namespace connect2d::deploy_test {

namespace {

struct Token {
  std::string text;
  bool word = true;  // false for { } ;
  int line = 0;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '{' || c == '}' || c == ';') {
      tokens.push_back({std::string(1, c), false, line});
      ++i;
    } else if (c == '"' || c == '\'') {
      std::string word;
      ++i;
      while (i < text.size() && text[i] != c) {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        if (text[i] == '\n') ++line;
        word += text[i++];
      }
      ++i;
      tokens.push_back({word, true, line});
    } else {
      std::string word;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != ';' &&
             text[i] != '{' && text[i] != '}')
        word += text[i++];
      tokens.push_back({word, true, line});
    }
  }
  return tokens;
}

std::vector<NginxDirective> parse_block(const std::vector<Token>& tokens, std::size_t& at, bool nested) {
  std::vector<NginxDirective> directives;
  while (at < tokens.size()) {
    if (!tokens[at].word && tokens[at].text == "}") {
      if (!nested) throw std::runtime_error("unexpected '}' on line " + std::to_string(tokens[at].line));
      ++at;
      return directives;
    }
    NginxDirective d;
    d.name = tokens[at].text;
    d.line = tokens[at].line;
    ++at;
    while (at < tokens.size() && tokens[at].word) d.args.push_back(tokens[at++].text);
    if (at >= tokens.size()) throw std::runtime_error("'" + d.name + "' is not finished");
    if (tokens[at].text == "{") {
      ++at;
      d.block = parse_block(tokens, at, true);
    } else if (tokens[at].text == ";") {
      ++at;
    } else {
      throw std::runtime_error("unexpected '" + tokens[at].text + "' on line " + std::to_string(tokens[at].line));
    }
    directives.push_back(std::move(d));
  }
  if (nested) throw std::runtime_error("a block is not closed");
  return directives;
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  return s.substr(begin);
}

std::string indentation(const std::string& line) { return line.substr(0, line.find_first_not_of(" \t")); }

bool starts_with_word(const std::string& trimmed, const std::string& word) {
  return trimmed.compare(0, word.size(), word) == 0 &&
         (trimmed.size() == word.size() || std::isspace(static_cast<unsigned char>(trimmed[word.size()])) ||
          trimmed[word.size()] == ';');
}

// The words of a one-line directive "name a b c;" (no quotes in the lines this is used on).
std::vector<std::string> words_of(const std::string& trimmed) {
  std::string body = trimmed.substr(0, trimmed.find(';'));
  std::istringstream in(body);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

}  // namespace

std::vector<NginxDirective> parse_nginx(const std::string& text) {
  const std::vector<Token> tokens = tokenize(text);
  std::size_t at = 0;
  return parse_block(tokens, at, false);
}

const NginxDirective* find_directive(const std::vector<NginxDirective>& in, const std::string& name,
                                     const std::string& arg) {
  for (const NginxDirective& d : in)
    if (d.name == name && (arg.empty() || (!d.args.empty() && d.args[0] == arg))) return &d;
  return nullptr;
}

std::vector<const NginxDirective*> find_all(const std::vector<NginxDirective>& in, const std::string& name) {
  std::vector<const NginxDirective*> found;
  for (const NginxDirective& d : in) {
    if (d.name == name) found.push_back(&d);
    for (const NginxDirective* inner : find_all(d.block, name)) found.push_back(inner);
  }
  return found;
}

long long nginx_size(const std::string& text) {
  if (text.empty()) return -1;
  std::size_t end = 0;
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  if (end == 0) return -1;
  const long long n = std::stoll(text.substr(0, end));
  const std::string unit = text.substr(end);
  if (unit.empty()) return n;
  if (unit == "k" || unit == "K") return n * 1024;
  if (unit == "m" || unit == "M") return n * 1024 * 1024;
  if (unit == "g" || unit == "G") return n * 1024 * 1024 * 1024;
  return -1;
}

fs::path access_log_path(const LocalNginx& local) { return local.dir / "access.log"; }

std::string adapt_nginx_config(const std::string& text, const LocalNginx& local) {
  const std::string dir = local.dir.string();
  std::istringstream lines(text);
  std::ostringstream out;
  std::string line;
  int depth = 0;
  int upstream_depth = -1;  // the depth inside the upstream block, while in it
  bool pid = false, error_log = false, access_log = false, listen = false, upstream_server = false,
       http = false;
  while (std::getline(lines, line)) {
    const std::string t = trim(line);
    const std::string indent = indentation(line);
    const bool comment = t.empty() || t[0] == '#';
    if (!comment && depth == 0 && starts_with_word(t, "user")) {
      if (::geteuid() == 0) {
        // Workers as nobody; nginx would otherwise look for a group of the same name.
        const passwd* nobody = ::getpwnam("nobody");
        const group* nogroup = nobody != nullptr ? ::getgrgid(nobody->pw_gid) : nullptr;
        if (nobody == nullptr || nogroup == nullptr) throw std::runtime_error("no user nobody on this machine");
        out << indent << "user " << nobody->pw_name << " " << nogroup->gr_name << ";\n";
      }
      continue;
    }
    if (!comment && depth == 0 && starts_with_word(t, "pid")) {
      pid = true;
      out << indent << "pid " << dir << "/nginx.pid;\n";
      continue;
    }
    if (!comment && starts_with_word(t, "error_log")) {
      error_log = true;
      auto w = words_of(t);
      w.at(1) = dir + "/error.log";
      for (std::size_t k = 0; k < w.size(); ++k) out << (k == 0 ? indent : " ") << w[k];
      out << ";\n";
      continue;
    }
    if (!comment && starts_with_word(t, "access_log") && t.find("off") == std::string::npos) {
      access_log = true;
      auto w = words_of(t);
      w.at(1) = access_log_path(local).string();
      for (std::size_t k = 0; k < w.size(); ++k) out << (k == 0 ? indent : " ") << w[k];
      out << ";\n";
      continue;
    }
    if (!comment && starts_with_word(t, "listen")) {
      listen = true;
      out << indent << "listen 127.0.0.1:" << local.listen_port << ";\n";
      continue;
    }
    if (!comment && upstream_depth >= 0 && depth == upstream_depth && starts_with_word(t, "server")) {
      upstream_server = true;
      auto w = words_of(t);
      for (int port : local.upstream_ports) {
        out << indent << "server 127.0.0.1:" << port;
        for (std::size_t k = 2; k < w.size(); ++k) out << " " << w[k];
        out << ";\n";
      }
      continue;
    }
    out << line << "\n";
    if (comment) continue;
    if (depth == 0 && starts_with_word(t, "http") && t.find('{') != std::string::npos) {
      // Every module's temporary files, which Debian's build puts under /var/lib/nginx.
      http = true;
      const std::string inner = indent + "    ";
      for (const char* what : {"client_body", "proxy", "fastcgi", "uwsgi", "scgi"})
        out << inner << what << "_temp_path " << dir << "/" << what << "_temp;\n";
    }
    if (starts_with_word(t, "upstream")) upstream_depth = depth + 1;
    for (char c : t) {
      if (c == '#') break;
      if (c == '{') ++depth;
      if (c == '}') {
        --depth;
        if (upstream_depth >= 0 && depth < upstream_depth) upstream_depth = -1;
      }
    }
  }
  const std::pair<bool, const char*> required[] = {{pid, "pid"},           {error_log, "error_log"},
                                                   {access_log, "access_log"}, {listen, "listen"},
                                                   {upstream_server, "an upstream server"}, {http, "http"}};
  for (const auto& [found, what] : required)
    if (!found) throw std::runtime_error(std::string("docker/nginx.conf has no ") + what + " line to adapt");
  return out.str();
}

}  // namespace connect2d::deploy_test
