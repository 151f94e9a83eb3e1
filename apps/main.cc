// uwbsim: UWB NLOS simulation, classification and localization testbench.
#include <cstdio>
#include <exception>
#include <iostream>

#include "apps/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "uwbsim: a UWB ranging testbench. Simulates LOS/NLOS-labelled ranges and RSSI in a Bullet world,\n"
      "trains the NLOS classifier (MLP) and localizes with weighted least squares.\n"
      "Run `uwbsim <command> --help` for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "uwbsim 0.1.0");
  uwb::apps::AddGenerateCommand(app);
  uwb::apps::AddFramesCommand(app);
  uwb::apps::AddLocalizeCommand(app);
  uwb::apps::AddEvaluateCommand(app);
  uwb::apps::AddRenderCommand(app);
  uwb::apps::AddPlotCommand(app);
  uwb::apps::AddFeaturesCommand(app);
  uwb::apps::AddTrainCommand(app);
  uwb::apps::AddClassifyCommand(app);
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
  } catch (const uwb::core::InputError& e) {
    std::cerr << "uwbsim: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
