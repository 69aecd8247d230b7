#pragma once
// The one HDF5 writing layer of the project.
//
// A writer creates "<final>.partial-XXXXXX" (io/temporary_file.hpp: an unpredictable name,
// created exclusively, never through a symbolic link) beside the final path, and only commit()
// renames it to the final name: a run that crashes or is killed never leaves a half-written file
// under the final name, and the destructor of an uncommitted writer removes its temporary file.
// A finished file that cannot take the final name is kept, never deleted.
//
// Conventions: dataset and attribute paths are absolute ("/group/sub/name"); missing groups are
// created. Matrices and N-d arrays are stored row-major (C order, as h5py and HDFView show them):
// an Eigen matrix of r rows and c columns becomes an r x c dataset. float64 for reals, int64 for
// integers, variable-length UTF-8 strings.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpcddp/io/temporary_file.hpp"

namespace gpcddp::io {

/// Any HDF5 failure, with the file and object named in the message.
class H5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The final name appeared while the file was written (by another run) and was not to be
/// replaced: the finished file is kept under keptPath().
using H5OutputExists = OutputAppeared;

/// Whether a file failed to close in this process (e.g. on a full disk). HDF5 1.10 then crashes
/// when it closes its files at exit, so a program that sees this ends with std::_Exit after
/// flushing its output (apps::runGuarded does).
bool hdf5CloseFailed();

class H5Writer {
 public:
  /// Throws H5Error if the temporary file cannot be created (e.g. unwritable directory).
  explicit H5Writer(std::filesystem::path finalPath);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  const std::filesystem::path& finalPath() const { return finalPath_; }
  const std::filesystem::path& temporaryPath() const;

  void createGroup(const std::string& path);

  void writeVector(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& v);
  void writeMatrix(const std::string& path, const Eigen::Ref<const Eigen::MatrixXd>& m);
  void writeIntegers(const std::string& path, const std::vector<std::int64_t>& values);
  void writeIntegerMatrix(
      const std::string& path,
      const Eigen::Ref<const Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>&
          m);
  /// N-d float64 array of the given dimensions from row-major data (prod(dims) values).
  void writeArray(const std::string& path, const std::vector<std::size_t>& dims,
                  const double* rowMajorData);
  void writeStrings(const std::string& path, const std::vector<std::string>& values);

  /// Streaming: an extendible dataset whose first dimension (rows, e.g. realizations) grows with
  /// appendRows; rowShape is the shape of one row (may be empty for a 1-D dataset). Stored in
  /// chunks of chunkRows rows, compressed (shuffle + deflate level 4), so that a campaign is
  /// written as it runs and never held in memory.
  enum class Element { Float64, Int64 };
  void createRowStream(const std::string& path, const std::vector<std::size_t>& rowShape,
                       Element element, std::size_t chunkRows);
  /// Appends `rows` rows (row-major, rows * prod(rowShape) values) to a row stream.
  void appendRows(const std::string& path, std::size_t rows, const double* rowMajorData);
  void appendRows(const std::string& path, std::size_t rows, const std::int64_t* rowMajorData);

  /// Attributes on an existing group or dataset ("/" is the root group).
  void setAttribute(const std::string& objectPath, const std::string& name, double value);
  void setAttribute(const std::string& objectPath, const std::string& name, std::int64_t value);
  void setAttribute(const std::string& objectPath, const std::string& name, int value) {
    setAttribute(objectPath, name, static_cast<std::int64_t>(value));
  }
  void setAttribute(const std::string& objectPath, const std::string& name,
                    const std::string& value);
  void setAttribute(const std::string& objectPath, const std::string& name, const char* value) {
    setAttribute(objectPath, name, std::string(value));
  }
  void setAttribute(const std::string& objectPath, const std::string& name,
                    const Eigen::Ref<const Eigen::VectorXd>& values);
  /// A 1-D int64 attribute (counts, indices).
  void setAttribute(const std::string& objectPath, const std::string& name,
                    const std::vector<std::int64_t>& values);

  /// Flushes, closes and renames the file to its final name. No writes after this.
  /// replaceExisting false: an existing final name (one that appeared since the start: the
  /// programs check at start-up) is never replaced; the file is then kept as
  /// "<final>.kept-XXXXXX" and H5OutputExists is thrown. With true, the last of two writers wins.
  /// A final name that cannot be taken otherwise (a directory made there meanwhile): the file is
  /// kept the same way and OutputKept is thrown. Either names the kept file.
  void commit(bool replaceExisting);

 private:
  struct Impl;
  template <class T>
  void appendRowsOf(const std::string& path, std::size_t rows, const T* data, Element element);
  std::filesystem::path finalPath_;
  std::unique_ptr<TemporaryFile> temporary_;
  std::unique_ptr<Impl> impl_;
  bool committed_ = false;
};

}  // namespace gpcddp::io
