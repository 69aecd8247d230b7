#pragma once
// Reading back what H5Writer wrote (tests, tools, the analysis of results in C++).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gpcddp/io/h5_writer.hpp"

namespace gpcddp::io {

class H5Reader {
 public:
  explicit H5Reader(const std::filesystem::path& path);
  ~H5Reader();

  bool exists(const std::string& path) const;
  /// Dimensions of a dataset.
  std::vector<std::size_t> shape(const std::string& path) const;
  /// Any float64 dataset, flattened in row-major order.
  std::vector<double> readFlat(const std::string& path) const;
  Eigen::VectorXd readVector(const std::string& path) const;
  /// A 2-D dataset as an Eigen matrix of the same rows and columns.
  Eigen::MatrixXd readMatrix(const std::string& path) const;
  std::vector<std::int64_t> readIntegers(const std::string& path) const;
  std::vector<std::string> readStrings(const std::string& path) const;

  bool hasAttribute(const std::string& objectPath, const std::string& name) const;
  double readDoubleAttribute(const std::string& objectPath, const std::string& name) const;
  std::int64_t readIntegerAttribute(const std::string& objectPath, const std::string& name) const;
  std::string readStringAttribute(const std::string& objectPath, const std::string& name) const;

  /// Every float dataset and float attribute of the file that holds a NaN or an infinity, as
  /// "/path" or "/path@attribute" (empty: the file is finite throughout).
  std::vector<std::string> nonFiniteValues() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gpcddp::io
