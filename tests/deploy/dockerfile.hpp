// Reading docker/Dockerfile without a Docker engine: its instructions, by stage.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "deploy_support.hpp"

namespace connect2d::deploy_test {

struct Instruction {
  std::string keyword;    // upper case: FROM, RUN, ENV, ...
  std::string arguments;  // continuation lines joined with a space, comment lines dropped
  int line = 0;           // where it starts, counting from 1
  int stage = -1;         // index of the FROM it belongs to
};

struct Stage {
  std::string base;  // "debian:12"
  std::string name;  // the AS name, or empty
  std::vector<Instruction> instructions;
  std::vector<const Instruction*> all(const std::string& keyword) const;
  // The arguments of the last instruction with this keyword; empty when there is none.
  std::string last(const std::string& keyword) const;
};

struct Dockerfile {
  std::vector<Stage> stages;
  // The ENV settings of a stage, in order (later ones win).
  static std::vector<std::pair<std::string, std::string>> environment(const Stage& stage);
};

Dockerfile parse_dockerfile(const std::string& text);
Dockerfile load_dockerfile();  // docker/Dockerfile of the source tree

// The words of an exec-form argument list (["a", "b"]); throws when the text is not one.
std::vector<std::string> exec_form(const std::string& text);

// "--interval=10s --timeout=3s CMD [...]": options before the command, and the command.
struct Healthcheck {
  std::map<std::string, std::string> options;  // "timeout" -> "3s"
  std::vector<std::string> command;            // exec form, without CMD
};
Healthcheck parse_healthcheck(const std::string& arguments);

// "30s", "1m30s", "2" (seconds) -> seconds; -1 when unreadable.
double duration_seconds(const std::string& text);

}  // namespace connect2d::deploy_test
