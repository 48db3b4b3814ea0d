// predict --columns: a recording with its own names (and an HDF5 file)
// gives byte for byte the predictions of the same states under the default
// names; a file without x columns or a bad mapping is one error line.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

#include "tests/test_util.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {
namespace {

using test::RunApp;
using test::TempDir;

TEST(PredictColumns, OwnNamesAndHdf5GiveTheSamePredictions) {
  const std::string dir = TempDir();
  ASSERT_EQ(RunApp("generate seed --trajectories 10 --steps 10 --output " +
                   dir + "/train.csv")
                .status,
            0);
  std::ofstream(dir + "/problem.yaml")
      << "data: train.csv\nmethod: potential\n"
         "model: {centres: 20, width: 1.0, regularization: 1e-6}\n"
         "output: model.json\n";
  const auto solve = RunApp("solve " + dir + "/problem.yaml");
  ASSERT_EQ(solve.status, 0) << solve.err;
  const Dataset data = ReadDataset(dir + "/train.csv");
  // The states as a logger names them, semicolon-separated, with a label.
  std::string log = "label;q2;q1;q3\n";
  std::vector<double> flat;
  for (int64_t n = 0; n < data.size(); ++n) {
    log += "arm";
    for (const int d : {1, 0, 2}) {
      log += ';';
      AppendCsvNumber(data.x(n, d), &log);
    }
    log += '\n';
    for (int d = 0; d < 3; ++d) flat.push_back(data.x(n, d));
  }
  std::ofstream(dir + "/log.csv") << log;
  {
    const hid_t file = H5Fcreate((dir + "/log.h5").c_str(), H5F_ACC_TRUNC,
                                 H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {static_cast<hsize_t>(data.size()), 3};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t set = H5Dcreate2(file, "q", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
             flat.data());
    H5Dclose(set);
    H5Sclose(space);
    H5Fclose(file);
  }
  const std::string model = " --model " + dir + "/model.json";
  const auto plain = RunApp("predict" + model + " --input " + dir +
                            "/train.csv --output " + dir + "/plain.csv");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const auto named =
      RunApp("predict" + model + " --input " + dir + "/log.csv --output " +
             dir + "/named.csv --columns '{x: [q1, q2, q3]}'");
  ASSERT_EQ(named.status, 0) << named.err;
  const auto prefix =
      RunApp("predict" + model + " --input " + dir + "/log.csv --output " +
             dir + "/prefix.csv --columns '{x: q}'");
  ASSERT_EQ(prefix.status, 0) << prefix.err;
  const auto hdf5 =
      RunApp("predict" + model + " --input " + dir + "/log.h5 --output " + dir +
             "/hdf5.csv --columns '{x: q}'");
  ASSERT_EQ(hdf5.status, 0) << hdf5.err;
  const std::string expected = test::ReadFile(dir + "/plain.csv");
  ASSERT_GT(expected.size(), 100u);
  EXPECT_EQ(test::ReadFile(dir + "/named.csv"), expected);
  EXPECT_EQ(test::ReadFile(dir + "/prefix.csv"), expected);
  EXPECT_EQ(test::ReadFile(dir + "/hdf5.csv"), expected);

  // Without the mapping the log has no x columns; a bad mapping names the
  // flag; neither writes anything.
  const auto missing = RunApp("predict" + model + " --input " + dir +
                              "/log.csv --output " + dir + "/missing.csv");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(missing.err.rfind("error: ", 0), 0u) << missing.err;
  EXPECT_FALSE(test::FileExists(dir + "/missing.csv"));
  const auto bad =
      RunApp("predict" + model + " --input " + dir + "/log.csv --output " +
             dir + "/bad.csv --columns '{x: [q1, nope, q3]}'");
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.err.rfind("error: ", 0), 0u) << bad.err;
  EXPECT_NE(bad.err.find("nope"), std::string::npos) << bad.err;
  EXPECT_FALSE(test::FileExists(dir + "/bad.csv"));
  const auto unknown =
      RunApp("predict" + model + " --input " + dir + "/log.csv --output " +
             dir + "/unknown.csv --columns '{y: q}'");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.err.find("--columns"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace nullspace
