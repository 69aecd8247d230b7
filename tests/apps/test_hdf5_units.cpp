// Every float dataset the programs write carries a non-empty `units` attribute (issue #34,
// item 6): the experiment files (with uncertain initial states, so that their datasets are
// there too), a stress suite's and a quadrature rule's, each from a real run; the file is walked
// with the HDF5 C API, independently of the writer's list of what it wrote.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include "app_runner.hpp"
#include "gpcddp/io/h5_reader.hpp"

namespace fs = std::filesystem;

// A named namespace, not an anonymous one: the sanitized CI's unity build joins this file with
// the other sources of its test target.
namespace hdf5_units_test {

fs::path scratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_hdf5_units");
}

struct Walk {
  std::vector<std::string> floats, all;
};

herr_t visit(hid_t group, const char* name, const H5L_info_t*, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
  if (object < 0) return -1;
  if (H5Iget_type(object) == H5I_DATASET) {
    const std::string path = std::string("/") + name;
    walk.all.push_back(path);
    const hid_t type = H5Dget_type(object);
    if (H5Tget_class(type) == H5T_FLOAT) walk.floats.push_back(path);
    H5Tclose(type);
  }
  H5Oclose(object);
  return 0;
}

// The float datasets of the file whose `units` attribute is missing or empty.
std::vector<std::string> floatDatasetsWithoutUnits(const fs::path& file, std::size_t& floats) {
  Walk walk;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  EXPECT_GE(H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &walk), 0);
  H5Fclose(f);
  floats = walk.floats.size();
  const gpcddp::io::H5Reader reader(file);
  std::vector<std::string> missing;
  for (const std::string& path : walk.floats)
    if (!reader.hasAttribute(path, "units") || reader.readStringAttribute(path, "units").empty())
      missing.push_back(path);
  return missing;
}

std::string joined(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += s + " ";
  return out;
}

TEST(Hdf5Units, EveryFloatDatasetOfAnExperimentFileHasUnits) {
  const fs::path out = scratch() / "pose.h5";
  fs::remove(out);
  const auto o = gpcddp::testing::runApp(GPCDDP_WHEELED_ROBOT_PATH,
                                         std::string("--config ") + GPCDDP_DATA_DIR +
                                             "/wheeled_robot_uncertain_pose.json" +
                                             " --realizations 2 --threads 2 --out " + out.string(),
                                         scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  std::size_t floats = 0;
  const auto missing = floatDatasetsWithoutUnits(out, floats);
  EXPECT_TRUE(missing.empty()) << joined(missing);
  // The walk saw the datasets: every method's, the plan's and the uncertain initial states'.
  EXPECT_GT(floats, 30u);
  const gpcddp::io::H5Reader r(out);
  for (const char* path : {"/scenario/initial_state_a", "/scenario/initial_state_b",
                           "/scenario/param_b", "/basis/norms", "/gpc_cddp/plan/s_p_ci",
                           "/gpc_mpc_cddp/cycles/s_p", "/mpc_cddp/realizations/x"})
    EXPECT_TRUE(r.exists(path)) << path;
  // Dimensionless numbers say "1" first, then what they are.
  EXPECT_EQ(r.readStringAttribute("/basis/norms", "units").rfind("1 (", 0), 0u);
  fs::remove(out);
}

TEST(Hdf5Units, EveryFloatDatasetOfASweepAndARuleFileHasUnits) {
  const fs::path sweep = scratch() / "sweep.h5";
  fs::remove(sweep);
  auto o = gpcddp::testing::runApp(GPCDDP_SCENARIO_SWEEP_PATH,
                                   std::string("--config ") + GPCDDP_DATA_DIR +
                                       "/wheeled_robot.json --layouts 1 --realizations 1 "
                                       "--method mpc_cddp --threads 2 --out " +
                                       sweep.string(),
                                   scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  std::size_t floats = 0;
  auto missing = floatDatasetsWithoutUnits(sweep, floats);
  EXPECT_TRUE(missing.empty()) << joined(missing);
  EXPECT_GT(floats, 5u);
  fs::remove(sweep);
  const fs::path rule = scratch() / "rule.h5";
  fs::remove(rule);
  o = gpcddp::testing::runApp(
      GPCDDP_UQ_QUADRATURE_PATH,
      "--family jacobi --order 7 --alpha 0.5 --beta 1.5 --out " + rule.string(), scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  missing = floatDatasetsWithoutUnits(rule, floats);
  EXPECT_TRUE(missing.empty()) << joined(missing);
  EXPECT_EQ(floats, 2u);
  fs::remove(rule);
}

}  // namespace hdf5_units_test
