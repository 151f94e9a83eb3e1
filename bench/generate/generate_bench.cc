// Generator throughput: labelled ranges per second on one thread, writing CSV, on the corridor with
// 9 anchors and walking people. Prints wall and CPU figures, and a breakdown by stage.
//
//   build/bench/generate/generate_bench [--duration S] [--scene NAME] [--anchors L] [--out FILE]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/measurement_csv.h"
#include "sim/generator.h"

namespace {

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct Timing {
  double wall_s, cpu_s;
  long rows, paths;
};

// Runs the generator for `duration_s`; when `out` is non-empty, formats and writes every row as CSV.
Timing Run(const uwb::sim::Scene& scene, const uwb::sim::RobotModel& robot, const std::string& layout,
           double duration_s, const std::string& out) {
  uwb::sim::GeneratorOptions options;
  options.layout = layout;
  options.duration_s = duration_s;
  uwb::sim::Generator gen(scene, robot, uwb::sim::ChannelOptions{}, options);
  const double cpu0 = CpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  uwb::sim::Tick tick;
  if (out.empty()) {
    while (gen.Next(&tick)) {
    }
  } else {
    uwb::core::MeasurementCsvWriter writer(out);
    while (gen.Next(&tick)) {
      for (const auto& row : tick.rows) writer.Write(row.measurement, row.truth);
    }
    writer.Commit();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {wall, CpuSeconds() - cpu0, gen.summary().rows, gen.summary().rows + gen.summary().lost};
}

void Print(const char* label, const Timing& t, double duration_s) {
  std::printf("%-26s wall %6.3f s  cpu %6.3f s  rows %8ld  rows/s(cpu) %9.0f  paths/s(cpu) %9.0f  x real time(cpu) %6.0f\n",
              label, t.wall_s, t.cpu_s, t.rows, t.rows / t.cpu_s, t.paths / t.cpu_s, duration_s / t.cpu_s);
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 1200.0;
  std::string scene_name = "corridor", layout = "9", out = "/tmp/uwbsim_generate_bench.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--duration")) duration_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scene")) scene_name = argv[i + 1];
    else if (!std::strcmp(argv[i], "--anchors")) layout = argv[i + 1];
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
  }
  const uwb::sim::Scene scene = uwb::sim::LoadScene(scene_name);
  const uwb::sim::RobotModel robot = uwb::sim::LoadRobot(uwb::sim::DefaultRobotPath());
  std::printf("scene %s, layout %s, %zu people, %.0f s simulated at 50 Hz, one thread\n", scene.name.c_str(),
              layout.c_str(), scene.people.size(), duration_s);
  Run(scene, robot, layout, 60.0, "");  // warm-up
  Print("world + channel only", Run(scene, robot, layout, duration_s, ""), duration_s);
  Print("world + channel + CSV", Run(scene, robot, layout, duration_s, out), duration_s);
  std::remove(out.c_str());
  return 0;
}
