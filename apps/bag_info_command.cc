// `uwbsim bag-info FILE`: what a ROS 2 bag (MCAP) holds, ours or a real robot's.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "io/ros2_bag.h"

namespace uwb::apps {

void AddBagInfoCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bag-info", "List a ROS 2 bag's topics, types, message counts and time range");
  cmd->footer(
      "Reads an MCAP file (rosbag2's default storage) through its summary, or by a linear scan when the summary\n"
      "is missing or damaged, and prints its profile and library, the message count and time range, one line\n"
      "per topic (type, count, first and last log time, seconds since the epoch), the metadata records, and what\n"
      "reading skipped (damaged chunks, a truncated tail). Damage before any intact message is an error.\n"
      "Example: uwbsim bag-info run.mcap");
  auto path = std::make_shared<std::string>();
  cmd->add_option("file", *path, "The bag (.mcap)")->required();
  cmd->callback([path] { std::printf("%s\n", io::FormatBagInfo(*path).c_str()); });
}

}  // namespace uwb::apps
