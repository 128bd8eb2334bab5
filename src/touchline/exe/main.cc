// touchline: one binary, one subcommand per pipeline stage or tool.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "touchline/exe/command.h"
#include "touchline/util/allocator.h"
#include "touchline/util/version.h"

namespace {

std::vector<std::string> GroupNames() {
  std::vector<std::string> groups;
  for (const auto& e : touchline::exe::SubcommandTable()) {
    if (std::find(groups.begin(), groups.end(), e.group) == groups.end()) groups.push_back(e.group);
  }
  return groups;
}

void PrintHelp(std::ostream& os) {
  os << "touchline " << touchline::Version()
     << ": soccer video analysis (calibration, detection, tracking, tagging, agreement)\n\n"
     << "usage: touchline <command> [flags]\n\ncommands:\n";
  auto table = touchline::exe::CommandTable();
  for (const auto& group : GroupNames()) {
    std::string names;
    for (const auto& e : touchline::exe::SubcommandTable()) {
      if (e.group == group) names += (names.empty() ? "" : "|") + e.info.name;
    }
    table.push_back({group, names, nullptr});
  }
  std::sort(table.begin(), table.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : table) {
    os << "  " << c.name << std::string(c.name.size() < 18 ? 18 - c.name.size() : 1, ' ') << c.summary
       << "\n";
  }
  os << "  help              show this help\n"
     << "\nRun 'touchline <command> --help' for a command's flags. See doc/cli.md.\n";
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread: frames' buffers are reused, not mapped afresh each
  // frame (util/allocator.h).
  touchline::KeepFrameMemoryForReuse();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    PrintHelp(std::cerr);
    return touchline::exe::kExitUsage;
  }
  const std::string& command = args[0];
  if (command == "help" || command == "--help" || command == "-h") {
    PrintHelp(std::cout);
    return touchline::exe::kExitOk;
  }
  if (command == "--version" || command == "version") {
    std::cout << "touchline " << touchline::Version() << "\n";
    return touchline::exe::kExitOk;
  }
  for (const auto& c : touchline::exe::CommandTable()) {
    if (c.name == command) {
      return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
    }
  }
  std::vector<touchline::exe::SubcommandInfo> subcommands;
  for (const auto& e : touchline::exe::SubcommandTable()) {
    if (e.group == command) subcommands.push_back(e.info);
  }
  if (!subcommands.empty()) {
    std::sort(subcommands.begin(), subcommands.end(),
              [](const auto& a, const auto& b) { return a.name < b.name; });
    return touchline::exe::DispatchSubcommand(
        command, subcommands, std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::cerr << "error: unknown command '" << command << "'. Run 'touchline help' for the list.\n";
  return touchline::exe::kExitUsage;
}
