// HDF5 recordings: robomimic's layout (one group per demonstration) and flat
// files, written here with the HDF5 C API; every bad file is one InputError
// naming the file and the dataset.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

using test::RunApp;
using test::TempDir;
using test::WriteTempFile;

// Writes HDF5 files dataset by dataset (groups made on the way).
class Writer {
 public:
  explicit Writer(const std::string& path)
      : file_(
            H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {
    links_ = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(links_, 1);
  }
  ~Writer() {
    H5Pclose(links_);
    H5Fclose(file_);
  }
  void Put(const std::string& name, const std::vector<hsize_t>& dims,
           const std::vector<double>& values, hid_t type = H5T_IEEE_F64LE) {
    const hid_t space =
        H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(file_, name.c_str(), type, space, links_,
                                 H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
             values.data());
    H5Dclose(set);
    H5Sclose(space);
  }

 private:
  hid_t file_;
  hid_t links_;
};

// robomimic-like: demo_0, demo_1, …, demo_10 out of order in creation;
// demo k has k + 3 samples, joint_pos(i, d) = 100 k + 10 i + d.
std::string Robomimic(const std::string& name) {
  const std::string path = TempDir() + "/" + name;
  Writer w(path);
  for (const int k : {10, 2, 0, 1}) {
    const int n = k + 3;
    std::vector<double> pos, vel, actions, t;
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        pos.push_back(100 * k + 10 * i + d);
        vel.push_back(-(100 * k + 10 * i + d));
      }
      for (int d = 0; d < 7; ++d) actions.push_back(d);
      t.push_back(0.5 * i);
    }
    const std::string g = "data/demo_" + std::to_string(k);
    w.Put(g + "/obs/joint_pos", {hsize_t(n), 3}, pos, H5T_IEEE_F32LE);
    w.Put(g + "/obs/joint_vel", {hsize_t(n), 3}, vel);
    w.Put(g + "/actions", {hsize_t(n), 7}, actions);
    w.Put(g + "/time", {hsize_t(n)}, t);
  }
  return path;
}

ColumnMapping Mapping(const std::string& columns) {
  return ReadProblemFile(WriteTempFile("h5.yaml",
                                       "data: x.hdf5\nmethod: potential\n"
                                       "columns: " +
                                           columns + "\n"))
      .columns;
}

std::string ErrorOf(const std::string& path, const std::string& columns,
                    DatasetRequirements required = {.u = true}) {
  try {
    ReadRecording(path, required, Mapping(columns));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Hdf5Reader, RecognisedBySignatureNotName) {
  const std::string h5 = Robomimic("recording.csv");  // misleading name
  EXPECT_TRUE(IsHdf5File(h5));
  EXPECT_FALSE(IsHdf5File(WriteTempFile("plain.hdf5", "x1,u1\n1,2\n")));
  EXPECT_FALSE(IsHdf5File(TempDir() + "/missing.h5"));
}

// Looking for the signature must not open a FIFO: that would take the data
// of its writer (a shell's `<(zcat data.csv.gz)`) from the CSV reader that
// opens it next. With no writer, an open would block; the test unblocks it.
TEST(Hdf5Reader, DoesNotOpenAFifoToLookForTheSignature) {
  const std::string fifo = TempDir() + "/look.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> returned{false};
  std::thread looker([&] {
    EXPECT_FALSE(IsHdf5File(fifo));
    returned = true;
  });
  for (int i = 0; i < 200 && !returned; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool opened = !returned;
  if (opened) close(open(fifo.c_str(), O_WRONLY));  // lets the open return
  looker.join();
  EXPECT_FALSE(opened) << "IsHdf5File opened the FIFO";
  std::remove(fifo.c_str());
}

TEST(Hdf5Reader, RobomimicDemosBecomeTrajectoriesInNaturalOrder) {
  const std::string path = Robomimic("demos.hdf5");
  const Dataset d =
      ReadRecording(path, {.u = true},
                    Mapping("{x: obs/joint_pos, u: obs/joint_vel, t: time}"));
  ASSERT_EQ(d.dim, 3);
  ASSERT_EQ(d.size(), 3 + 4 + 5 + 13);
  // demo_0, demo_1, demo_2, demo_10: traj ids 0, 1, 2, 10.
  EXPECT_EQ(d.traj.front(), 0);
  EXPECT_EQ(d.traj[3], 1);
  EXPECT_EQ(d.traj[7], 2);
  EXPECT_EQ(d.traj.back(), 10);
  EXPECT_EQ(d.x(3, 2), 100 + 2);          // demo_1, sample 0, value 2
  EXPECT_EQ(d.x(24, 1), 1000 + 120 + 1);  // demo_10, sample 12
  EXPECT_EQ(d.u(24, 1), -(1000 + 120 + 1));
  EXPECT_EQ(d.t(24), 6.0);
  // No time dataset: sample index × dt.
  const Dataset dt =
      ReadRecording(path, {.u = true},
                    Mapping("{x: obs/joint_pos, u: obs/joint_vel, dt: 0.25}"));
  EXPECT_EQ(dt.t(24), 3.0);
  EXPECT_EQ(dt.t(3), 0.0);
  // Datasets joined column by column.
  const Dataset joined =
      ReadRecording(path, {}, Mapping("{x: [obs/joint_pos, obs/joint_vel]}"));
  EXPECT_EQ(joined.dim, 6);
  EXPECT_EQ(joined.x(3, 5), -102);
}

TEST(Hdf5Reader, DerivativeOfPositions) {
  const std::string path = Robomimic("derivative.hdf5");
  const Dataset d = ReadRecording(
      path, {.u = true}, Mapping("{x: obs/joint_pos, u: derivative, t: time}"));
  // joint_pos rises 10 per sample, t 0.5 per sample: u = 20 everywhere.
  for (int64_t n = 0; n < d.size(); ++n) EXPECT_NEAR(d.u(n, 0), 20.0, 1e-9);
}

TEST(Hdf5Reader, FlatFileWithDefaultNames) {
  const std::string path = TempDir() + "/flat.h5";
  {
    Writer w(path);
    w.Put("x", {4, 2}, {1, 2, 3, 4, 5, 6, 7, 8});
    w.Put("u", {4, 2}, {0, 1, 0, 1, 0, 1, 0, 1});
    w.Put("N", {4, 2, 2}, {1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1});
    w.Put("traj", {4}, {0, 0, 1, 1}, H5T_STD_I32LE);
  }
  const Dataset d =
      ReadRecording(path, {.u = true, .projection = true}, ColumnMapping());
  EXPECT_EQ(d.dim, 2);
  EXPECT_EQ(d.x(3, 1), 8);
  EXPECT_EQ(d.Projection(2)(1, 1), 1);
  EXPECT_EQ(d.Projection(1)(0, 0), 1);
  EXPECT_EQ(d.traj[2], 1);
}

TEST(Hdf5Reader, BadFilesAreOneErrorNamingFileAndDataset) {
  const std::string demos = Robomimic("bad_demos.hdf5");
  struct Case {
    std::string columns, message;
  };
  const Case cases[] = {
      {"{x: obs/joint_angles, u: actions}",
       "dataset '/data/demo_0/obs/joint_angles' does not exist"},
      {"{x: obs, u: actions}", "dataset '/data/demo_0/obs' is a group"},
      {"{x: obs/joint_pos, u: actions}",
       "dataset '/data/demo_0/actions' has 7 values per sample, but the "
       "action u needs 3"},
      {"{x: obs/joint_pos, u: obs/joint_vel, t: obs/joint_pos}",
       "dataset '/data/demo_0/obs/joint_pos' has 3 values per sample; one is "
       "needed"},
      {"{x: obs/joint_pos, u: obs/joint_vel, demos: trials}",
       "has no group '/trials'"},
      {"{x: obs/joint_pos}", "has no action dataset"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(demos, c.columns);
    EXPECT_EQ(error.rfind(demos + ": ", 0), 0u) << c.columns << ": " << error;
    EXPECT_NE(error.find(c.message), std::string::npos)
        << c.columns << ": " << error;
  }
  // No mapping for a robomimic file: the hint shows what to write.
  EXPECT_NE(ErrorOf(demos, "{dt: 1}").find("columns: {x: obs/joint_pos"),
            std::string::npos);

  const std::string flat = TempDir() + "/bad_flat.h5";
  {
    Writer w(flat);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    w.Put("x", {3, 2}, {1, 2, 3, 4, 5, 6});
    w.Put("u_short", {2, 2}, {1, 2, 3, 4});
    w.Put("u_nan", {3, 2}, {1, 2, nan, 4, 5, 6});
    w.Put("u_int", {3, 2}, {1, 2, 3, 4, 5, 6}, H5T_STD_I64LE);
    w.Put("u_rank3", {3, 2, 1}, {1, 2, 3, 4, 5, 6});
  }
  const Case flat_cases[] = {
      {"{u: u_short}", "dataset '/u_short' has 2 samples but '/x' has 3"},
      {"{u: u_nan}",
       "dataset '/u_nan' has a value that is not finite (NaN or "
       "inf) at sample 1, value 0"},
      {"{u: u_int}",
       "dataset '/u_int' holds integers; floating-point values "
       "are needed"},
      {"{u: u_rank3}", "dataset '/u_rank3' has rank 3"},
      {"{u: /missing}", "dataset '/missing' does not exist"},
  };
  for (const Case& c : flat_cases) {
    const std::string error = ErrorOf(flat, c.columns);
    EXPECT_EQ(error.rfind(flat + ": ", 0), 0u) << c.columns << ": " << error;
    EXPECT_NE(error.find(c.message), std::string::npos)
        << c.columns << ": " << error;
  }
  // Not HDF5 past the signature: damaged.
  const std::string damaged =
      WriteTempFile("damaged.h5", std::string("\x89HDF\r\n\x1a\n", 8) +
                                      std::string(100, 'z'));
  EXPECT_NE(
      ErrorOf(damaged, "{dt: 1}").find("cannot be opened as an HDF5 file"),
      std::string::npos);
}

TEST(Hdf5Reader, SolveReadsAnHdf5RecordingAndPrintsOneErrorLine) {
  const std::string dir = TempDir();
  const std::string path = Robomimic("solve.hdf5");
  const std::string problem = WriteTempFile(
      "solve_h5.yaml", "data: " + path +
                           "\nmethod: potential\nprojection: unknown\n"
                           "columns: {x: obs/joint_pos, u: obs/joint_angles}\n"
                           "output: " +
                           dir + "/h5model.json\n");
  const test::AppResult bad = RunApp("solve " + problem);
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.err, "error: " + path +
                         ": dataset '/data/demo_0/obs/joint_angles' does not "
                         "exist (/data/demo_0/obs holds: joint_pos, "
                         "joint_vel)\n");
  EXPECT_FALSE(test::FileExists(dir + "/h5model.json"));
}

}  // namespace
}  // namespace nullspace
