// The HDF5 layer: round trip of every kind of object, and no file under the final name unless
// committed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "gpcddp/io/h5_reader.hpp"
#include "gpcddp/io/h5_writer.hpp"

namespace fs = std::filesystem;
using namespace gpcddp::io;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "gpcddp_test_h5io";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}
}  // namespace

TEST(H5Io, RoundTripsVectorsMatricesArraysStringsAndAttributes) {
  const fs::path path = scratch("roundtrip.h5");
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  std::vector<double> cube(2 * 3 * 4);
  for (std::size_t i = 0; i < cube.size(); ++i) cube[i] = 0.5 * i;
  {
    H5Writer w(path);
    w.writeVector("/a/b/v", Eigen::Vector3d(1.5, -2, 1e-300));
    w.writeMatrix("/a/m", m);
    w.writeArray("/cube", {2, 3, 4}, cube.data());
    w.writeStrings("/names", {"d", "r_R", "r_L"});
    w.writeIntegers("/ints", {-3, 7});
    Eigen::Matrix<int, 2, 2, Eigen::RowMajor> im;
    im << 1, 2, 3, 4;
    w.writeIntegerMatrix("/im", im);
    w.createGroup("/empty/group");
    w.setAttribute("/", "model", "robot");
    w.setAttribute("/a", "dt", 0.02);
    w.setAttribute("/a/m", "N", 60);
    w.setAttribute("/a", "rule", Eigen::Vector3d(3, 3, 3));
    EXPECT_FALSE(fs::exists(path)) << "final name must not appear before commit";
    w.commit(false);
  }
  ASSERT_TRUE(fs::exists(path));
  const H5Reader r(path);
  EXPECT_EQ(r.readVector("/a/b/v"), Eigen::Vector3d(1.5, -2, 1e-300));
  EXPECT_EQ(r.readMatrix("/a/m"), m);
  EXPECT_EQ(r.shape("/cube"), (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_EQ(r.readFlat("/cube"), cube);
  EXPECT_EQ(r.readStrings("/names"), (std::vector<std::string>{"d", "r_R", "r_L"}));
  EXPECT_EQ(r.readIntegers("/ints"), (std::vector<std::int64_t>{-3, 7}));
  EXPECT_EQ(r.readIntegers("/im"), (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_TRUE(r.exists("/empty/group"));
  EXPECT_FALSE(r.exists("/missing/thing"));
  EXPECT_EQ(r.readStringAttribute("/", "model"), "robot");
  EXPECT_DOUBLE_EQ(r.readDoubleAttribute("/a", "dt"), 0.02);
  EXPECT_EQ(r.readIntegerAttribute("/a/m", "N"), 60);
  EXPECT_TRUE(r.hasAttribute("/a", "rule"));
  EXPECT_FALSE(r.hasAttribute("/a", "nothing"));
}

TEST(H5Io, UncommittedWriterLeavesNoFileAtAll) {
  const fs::path path = scratch("abandoned.h5");
  fs::path temporary;
  {
    H5Writer w(path);
    temporary = w.temporaryPath();
    w.writeVector("/v", Eigen::Vector2d(1, 2));
    EXPECT_TRUE(fs::exists(temporary));
  }  // destroyed without commit, as when an exception unwinds a run
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temporary));
}

// A second writer's file that appeared under the final name while this one was writing is never
// replaced without replaceExisting: the finished file is kept beside it and H5OutputExists names
// it. With replaceExisting the last writer wins.
TEST(H5Io, CommitNeverClobbersAFileThatAppearedMeanwhile) {
  const fs::path path = scratch("race.h5");
  {
    H5Writer first(path);
    first.writeVector("/v", Eigen::Vector2d(1, 2));
    H5Writer second(path);
    second.writeVector("/v", Eigen::Vector2d(3, 4));
    second.commit(false);  // finishes first
    try {
      first.commit(false);
      FAIL() << "expected H5OutputExists";
    } catch (const H5OutputExists& e) {
      EXPECT_NE(std::string(e.what()).find("kept in '" + e.keptPath().string() + "'"),
                std::string::npos)
          << e.what();
      EXPECT_TRUE(fs::exists(e.keptPath()));
      EXPECT_EQ(H5Reader(e.keptPath()).readVector("/v"), Eigen::Vector2d(1, 2));
      fs::remove(e.keptPath());
    }
  }
  EXPECT_EQ(H5Reader(path).readVector("/v"), Eigen::Vector2d(3, 4));  // untouched
  {
    H5Writer third(path);
    third.writeVector("/v", Eigen::Vector2d(5, 6));
    third.commit(true);
  }
  EXPECT_EQ(H5Reader(path).readVector("/v"), Eigen::Vector2d(5, 6));
  for (const auto& entry : fs::directory_iterator(path.parent_path()))
    EXPECT_EQ(entry.path().string().find("race.h5."), std::string::npos)
        << "left behind: " << entry.path();
}

// The finiteness scan names every float dataset and attribute holding a NaN or an infinity,
// at any depth, and nothing else (integer datasets and finite values pass).
TEST(H5Io, NonFiniteValuesNamesEveryNaNAndInfinity) {
  const fs::path path = scratch("nonfinite.h5");
  {
    H5Writer w(path);
    w.writeVector("/fine", Eigen::Vector2d(1, 2));
    w.writeVector("/a/b/nan", Eigen::Vector2d(1, std::numeric_limits<double>::quiet_NaN()));
    w.writeMatrix("/a/inf", Eigen::Matrix2d::Constant(std::numeric_limits<double>::infinity()));
    w.writeIntegers("/a/ints", {1, 2, 3});
    w.setAttribute("/a", "bad", -std::numeric_limits<double>::infinity());
    w.setAttribute("/a", "good", 3.0);
    w.setAttribute("/fine", "vector", Eigen::Vector3d(1, std::nan(""), 3));
    w.setAttribute("/", "root", std::numeric_limits<double>::quiet_NaN());
    w.commit(false);
  }
  auto bad = H5Reader(path).nonFiniteValues();
  std::sort(bad.begin(), bad.end());
  EXPECT_EQ(bad,
            (std::vector<std::string>{"/@root", "/a/b/nan", "/a/inf", "/a@bad", "/fine@vector"}));
  fs::remove(path);
}

TEST(H5Io, UnwritableDirectoryIsAClearError) {
  try {
    H5Writer w("/nonexistent-dir-gpcddp/out.h5");
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-gpcddp/out.h5"), std::string::npos);
  }
}

TEST(H5Io, DuplicateDatasetIsReportedNotCrashed) {
  const fs::path path = scratch("dup.h5");
  H5Writer w(path);
  w.writeVector("/v", Eigen::Vector2d(1, 2));
  EXPECT_THROW(w.writeVector("/v", Eigen::Vector2d(1, 2)), H5Error);
}

TEST(H5Io, RowStreamsAppendInChunksAndReadBackAsOneDataset) {
  const fs::path path = scratch("stream.h5");
  std::vector<double> all;
  std::vector<std::int64_t> codes;
  {
    H5Writer w(path);
    w.createRowStream("/g/x", {3, 2}, H5Writer::Element::Float64, 4);
    w.createRowStream("/g/status", {}, H5Writer::Element::Int64, 4);
    int row = 0;
    for (std::size_t rows : {5u, 0u, 3u, 9u}) {  // chunk boundaries not aligned with appends
      std::vector<double> block;
      std::vector<std::int64_t> status;
      for (std::size_t r = 0; r < rows; ++r, ++row) {
        for (int v = 0; v < 6; ++v) block.push_back(100.0 * row + v);
        status.push_back(row % 3);
      }
      w.appendRows("/g/x", rows, block.data());
      w.appendRows("/g/status", rows, status.data());
      all.insert(all.end(), block.begin(), block.end());
      codes.insert(codes.end(), status.begin(), status.end());
    }
    EXPECT_THROW(w.appendRows("/g/missing", 1, all.data()), H5Error);
    EXPECT_THROW(w.appendRows("/g/status", 1, all.data()), H5Error);  // wrong element type
    w.commit(false);
  }
  const H5Reader r(path);
  EXPECT_EQ(r.shape("/g/x"), (std::vector<std::size_t>{17, 3, 2}));
  EXPECT_EQ(r.readFlat("/g/x"), all);
  EXPECT_EQ(r.readIntegers("/g/status"), codes);
}
