// tools/load_model.py (numpy only) must reproduce the C++ predictions from the model file alone.
#include <gtest/gtest.h>

#include "core/csv.h"
#include "model/classifier.h"
#include "model/trainer.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb::model {
namespace {

// A python3 that can import numpy, or "" (tries PATH first, then Debian's /usr/bin/python3).
std::string PythonWithNumpy() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    if (uwb::testing::RunCommand(std::string(py) + " -c 'import numpy'", nullptr) == 0) return py;
  }
  return "";
}

TEST(PythonLoader, NumpyLoaderMatchesCppPredictions) {
  const std::string python = PythonWithNumpy();
  if (python.empty()) UWB_SKIP_OR_FAIL_UNDER_CI("python3 with numpy is not installed (apt-get install python3-numpy); skipping");
  FeatureSpec spec;
  spec.names = {"rssd", "rx", "std"};
  const core::MeasurementLog log = testing::SeparableLog(800, 6);
  const LabelledData data = BuildLabelledData({log}, spec);
  const RowSplit split = SplitRows(data.x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {20, 20, 20};
  options.epochs = 2;
  const Classifier model = TrainClassifier(data, split.train, split.val, spec, options, nullptr, nullptr);
  const std::string dir = uwb::testing::MakeTempDir();
  model.Save(dir + "/m.uwbmodel");
  const std::vector<double> p = model.PredictLos(log);
  std::string good = "rssd,rx,std,p_los\n", shifted = good;
  for (int i = 0; i < data.x.rows; ++i) {
    std::string row;
    for (int j = 0; j < 3; ++j) {
      core::AppendFixed(&row, data.x.at(i, j), 6);
      row += ',';
    }
    good += row;
    shifted += row;
    core::AppendFixed(&good, p[i], 8);
    core::AppendFixed(&shifted, std::min(1.0, p[i] + 0.01), 8);
    good += '\n';
    shifted += '\n';
  }
  uwb::testing::WriteFile(dir + "/good.csv", good);
  uwb::testing::WriteFile(dir + "/shifted.csv", shifted);
  const std::string script = uwb::testing::RepoPath("tools/load_model.py");
  std::string out;
  const int rc = uwb::testing::RunCommand(python + " " + script + " " + dir + "/m.uwbmodel --features-csv " + dir +
                                              "/good.csv --compare p_los --tol 1e-5",
                                          &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("features: rssd,rx,std"), std::string::npos) << out;
  EXPECT_NE(out.find("match"), std::string::npos) << out;
  // The comparison can fail: predictions shifted by 0.01 must be reported as a mismatch.
  const int rc_bad = uwb::testing::RunCommand(python + " " + script + " " + dir + "/m.uwbmodel --features-csv " + dir +
                                                  "/shifted.csv --compare p_los --tol 1e-5",
                                              &out);
  EXPECT_NE(rc_bad, 0) << out;
  // A corrupted file is refused by the loader too.
  std::string bytes = uwb::testing::ReadFile(dir + "/m.uwbmodel");
  bytes[bytes.size() - 40] ^= 1;
  uwb::testing::WriteFile(dir + "/bad.uwbmodel", bytes);
  EXPECT_NE(uwb::testing::RunCommand(python + " " + script + " " + dir + "/bad.uwbmodel", &out), 0);
  EXPECT_NE(out.find("checksum"), std::string::npos) << out;
}

}  // namespace
}  // namespace uwb::model
