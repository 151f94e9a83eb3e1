// uwbsim: UWB NLOS simulation, classification and localization testbench.
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <utility>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"

namespace uwb::apps {

std::string WithFlagNames(const std::string& message) {
  // Distinctive field names, replaced wherever they stand as a word.
  static const std::vector<std::pair<std::string, std::string>> kFields = {
      {"rate_hz", "--rate"},          {"duration_s", "--duration"},      {"tag_link", "--tag-link"},
      {"epoch_window_s", "--epoch-window"}, {"tag_z_m", "--tag-z"},      {"sweep_configs", "--sweep-configs"},
      {"weight_floor", "--weight-floor"},   {"robust_scale_m", "--robust-scale"},
      {"max_condition_number", "--max-cond"}, {"max_iterations", "--max-iterations"},
      {"test_fraction", "--test-fraction"}, {"epoch_scale", "--sweep-epoch-scale"},
      {"learning rate (lr)", "--lr"},       {"snapshot_s", "--snapshot"}};
  // The struct a message names first goes: the flag says it.
  static const std::vector<std::string> kStructs = {"localize options: ", "generator options: ", "sweep options: ",
                                                    "train options: ",    "generate options: ",  "render options: ",
                                                    "plot options: ",     "solver options: ",  "dataset options: ",
                                                    "stress options: "};
  // Common words, replaced only where a message starts with them (the field a message is about).
  static const std::vector<std::pair<std::string, std::string>> kLeading = {
      {"set ", "--set "},         {"set", "--set"},         {"channel options", "--set"}, {"methods", "--methods"},
      {"features", "--features"}, {"hidden", "--hidden"},   {"out", "--out"},             {"data", "--data"},
      {"start", "--start"},       {"scene", "--scene"},   {"results", "--results"},
      {"epochs", "--epochs"},     {"batch", "--batch"},     {"lr", "--lr"},               {"val_fraction", "--val-fraction"},
      {"patience", "--patience"}, {"threads", "--threads"}, {"dims", "--dims"},           {"std_window_s", "--std-window"},
      {"max_rows", "--max-rows"}, {"size", "--size"},       {"fps", "--fps"},             {"speed", "--speed"},
      {"shard", "--shard"},       {"recipe", "--recipe"},   {"people", "--people"},
      {"anchor_position_error_m", "--anchor-error"},
      {"vary", "--vary"},         {"seeds", "--seeds"},     {"model", "--model"}};
  auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; };
  std::string s = message;
  for (const std::string& prefix : kStructs) {
    if (s.rfind(prefix, 0) == 0) s = s.substr(prefix.size());
  }
  for (const auto& [prefix, flag] : kLeading) {
    if (s.rfind(prefix, 0) == 0 && (prefix.back() == ' ' || s.size() == prefix.size() || !is_word(s[prefix.size()]))) {
      s = flag + s.substr(prefix.size());
      break;
    }
  }
  for (const auto& [field, flag] : kFields) {
    size_t at = s.find(field);
    while (at != std::string::npos) {
      // A name in quotes is a file's own field (a sidecar's 'tag_z_m'), not an option: left as it is.
      const bool starts = at == 0 || (!is_word(s[at - 1]) && s[at - 1] != '\'');
      const bool ends = at + field.size() == s.size() ||
                        (!is_word(s[at + field.size()]) && s[at + field.size()] != '\'');
      if (starts && ends) {
        s.replace(at, field.size(), flag);
        at = s.find(field, at + flag.size());
      } else {
        at = s.find(field, at + 1);
      }
    }
  }
  return s;
}

void PrintPartialWritten(const std::string& partial, const std::string& shard, int run, int kept, int planned,
                         double seconds) {
  std::printf("wrote %s: shard %s, %d job(s) run, %d kept, of %d planned (%.1f s); merge the shards with "
              "`uwbsim merge`\n", partial.c_str(), shard.c_str(), run, kept, planned, seconds);
}

pipeline::Messages StderrMessages(bool quiet) {
  pipeline::Messages m;
  // On a terminal, progress redraws one status line in place ("\r", then erase to the end of the line);
  // a note or warning first erases it, so lines never mix.
  static bool status_shown = false;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  auto clear = [tty] {
    if (tty && status_shown) std::fputs("\r\033[K", stderr);
    status_shown = false;
  };
  if (!quiet) {
    m.note = [clear](const std::string& text) {
      clear();
      std::fprintf(stderr, "%s\n", text.c_str());
    };
    if (tty) {
      m.progress = [](const std::string& text) {
        std::fprintf(stderr, "\r\033[K%s", text.c_str());
        std::fflush(stderr);
        status_shown = true;
      };
    }
  }
  m.warning = [clear](const std::string& text) {
    clear();
    std::fprintf(stderr, "%s\n", WithFlagNames(text).c_str());
  };
  return m;
}

}  // namespace uwb::apps

int main(int argc, char** argv) {
  CLI::App app{
      "uwbsim: a UWB ranging testbench. Simulates LOS/NLOS-labelled ranges and RSSI in a Bullet world,\n"
      "trains the NLOS classifier (MLP) and localizes with weighted least squares.\n"
      "Run `uwbsim <command> --help` for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("uwbsim ") + uwb::pipeline::Version());
  uwb::apps::AddGenerateCommand(app);
  uwb::apps::AddFramesCommand(app);
  uwb::apps::AddLocalizeCommand(app);
  uwb::apps::AddEvaluateCommand(app);
  uwb::apps::AddRenderCommand(app);
  uwb::apps::AddPlotCommand(app);
  uwb::apps::AddFeaturesCommand(app);
  uwb::apps::AddTrainCommand(app);
  uwb::apps::AddClassifyCommand(app);
  uwb::apps::AddDatasetCommand(app);
  uwb::apps::AddExperimentCommand(app);
  uwb::apps::AddLayoutCheckCommand(app);
  uwb::apps::AddStressCommand(app);
  uwb::apps::AddCoverageCommand(app);
  uwb::apps::AddLayoutOptimizeCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "uwbsim: error: " << e.what() << " (see `uwbsim --help`)\n";
    return 2;
  } catch (const uwb::apps::CommandExit& e) {
    return e.code;
  } catch (const uwb::core::InputError& e) {
    std::cerr << "uwbsim: error: " << uwb::apps::WithFlagNames(e.what()) << "\n";
    return 2;
  }
  return 0;
}
