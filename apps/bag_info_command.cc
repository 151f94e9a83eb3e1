// `uwbsim bag-info FILE`: what a ROS 2 bag (MCAP) holds, ours or a real robot's.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "apps/commands.h"
#include "io/ros2_bag.h"

namespace uwb::apps {

void AddBagInfoCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bag-info", "List a ROS 2 bag's topics, types, message counts and time range");
  cmd->footer(
      "Reads an MCAP file (rosbag2's default storage) through its summary, or by a linear scan when the summary\n"
      "is missing or damaged, and prints its profile and library, the message count and time range, one line\n"
      "per topic (type, count, first and last log time), the metadata records and the attachments (name, media\n"
      "type, size, times), and what reading skipped (damaged chunks, a truncated tail). Times are exact, in\n"
      "seconds since the epoch with 9 decimals. uwbsim's bags start at --epoch-ns (default 0, i.e. 1970): a\n"
      "bag whose times lie before 2000 gets a line saying so; generate with --epoch-ns $(date +%s%N) for\n"
      "tools that compare stamps with the wall clock. Damage before any intact message, and a bag cut short\n"
      "before its first message, is an error (exit 2).\n"
      "Example: uwbsim bag-info run.mcap");
  auto path = std::make_shared<std::string>();
  cmd->add_option("file", *path, "The bag (.mcap)")->required();
  cmd->callback([path] {
    // A bag's names (topics, types, metadata) are the file's: control characters are escaped, line by line.
    std::stringstream lines(io::FormatBagInfo(*path));
    for (std::string line; std::getline(lines, line);) std::printf("%s\n", EscapeNonPrintable(line).c_str());
  });
}

}  // namespace uwb::apps
