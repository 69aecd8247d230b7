#include "gpcddp/io/h5_writer.hpp"

#include <H5Cpp.h>
#include <atomic>
#include <map>
#include <system_error>

#include "gpcddp/io/temporary_file.hpp"
#include "h5_detail.hpp"

namespace gpcddp::io {

std::atomic<bool>& closeFailedInProcess() {
  static std::atomic<bool> failed{false};
  return failed;
}

bool hdf5CloseFailed() {
  return closeFailedInProcess().load();
}

struct H5Writer::Impl {
  struct RowStream {
    H5::DataSet dataset;
    std::vector<hsize_t> dims;  // current dimensions, rows first
    Element element;
  };
  // Opens the temporary file through a name that cannot be redirected (its descriptor's), and
  // makes sure HDF5 holds that very file.
  explicit Impl(const TemporaryFile& temporary) : file(temporary.openingName(), H5F_ACC_TRUNC) {
    int* handle = nullptr;
    file.getVFDHandle(reinterpret_cast<void**>(&handle));
    if (handle == nullptr || !temporary.isThisFile(*handle)) {
      closeAll();
      throw H5Error("'" + temporary.path().string() + "' was replaced while it was opened");
    }
  }
  H5::H5File file;
  std::map<std::string, RowStream> streams;
  bool closeFailed = false;  // HDF5 1.10 crashes closing a file a second time after a failure

  // Closes the streams, then the file; false (and nothing closed twice later) on a failure.
  bool closeAll() {
    if (closeFailed) return false;
    try {
      for (auto& entry : streams) entry.second.dataset.close();
      file.close();
      return true;
    } catch (const H5::Exception&) {
      closeFailed = true;
      closeFailedInProcess().store(true);
      return false;
    }
  }
};

namespace {

std::unique_ptr<TemporaryFile> createTemporary(const std::filesystem::path& finalPath) {
  try {
    return std::make_unique<TemporaryFile>(finalPath);
  } catch (const std::system_error& e) {
    throw H5Error("cannot create a temporary file beside '" + finalPath.string() + "' (" +
                  e.code().message() + ": is its directory writable?)");
  }
}

}  // namespace

H5Writer::H5Writer(std::filesystem::path finalPath)
    : finalPath_(std::move(finalPath)), temporary_(createTemporary(finalPath_)) {
  detail::silenceHdf5();
  try {
    impl_ = std::make_unique<Impl>(*temporary_);
  } catch (const H5::Exception&) {
    throw H5Error("cannot create HDF5 file '" + temporary_->path().string() +
                  "' (is the directory of '" + finalPath_.string() + "' writable?)");
  }
}

H5Writer::~H5Writer() {
  if (committed_) return;
  // On a failed close (a full disk) the handles are left open: their destructors would close
  // them again, which crashes HDF5 1.10. The process is failing anyway.
  if (impl_ && !impl_->closeAll()) (void)impl_.release();
  impl_.reset();
  temporary_.reset();  // removes the file
}

const std::filesystem::path& H5Writer::temporaryPath() const {
  return temporary_->path();
}

void H5Writer::createGroup(const std::string& path) {
  detail::ensureGroups(impl_->file, path, /*includeLast=*/true);
}

void H5Writer::writeArray(const std::string& path, const std::vector<std::size_t>& dims,
                          const double* rowMajorData) {
  detail::guard(finalPath_, path, [&] {
    detail::ensureGroups(impl_->file, path, /*includeLast=*/false);
    const std::vector<hsize_t> hdims(dims.begin(), dims.end());
    H5::DataSpace space(static_cast<int>(hdims.size()), hdims.data());
    H5::DataSet ds = impl_->file.createDataSet(path, H5::PredType::NATIVE_DOUBLE, space);
    std::size_t count = 1;
    for (auto d : dims) count *= d;
    if (count > 0) ds.write(rowMajorData, H5::PredType::NATIVE_DOUBLE);
    ds.close();  // a failure here (a full disk) is this write's error, not a destructor's
  });
}

void H5Writer::createRowStream(const std::string& path, const std::vector<std::size_t>& rowShape,
                               Element element, std::size_t chunkRows) {
  detail::guard(finalPath_, path, [&] {
    detail::ensureGroups(impl_->file, path, /*includeLast=*/false);
    std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(1, chunkRows)};
    for (std::size_t d : rowShape) {
      dims.push_back(d);
      maxDims.push_back(d);
      chunk.push_back(std::max<hsize_t>(1, d));
    }
    const int rank = static_cast<int>(dims.size());
    H5::DataSpace space(rank, dims.data(), maxDims.data());
    H5::DSetCreatPropList properties;
    properties.setChunk(rank, chunk.data());
    properties.setShuffle();
    properties.setDeflate(4);
    const H5::PredType& type =
        element == Element::Float64 ? H5::PredType::NATIVE_DOUBLE : H5::PredType::NATIVE_INT64;
    impl_->streams[path] =
        Impl::RowStream{impl_->file.createDataSet(path, type, space, properties), dims, element};
  });
}

template <class T>
void H5Writer::appendRowsOf(const std::string& path, std::size_t rows, const T* data,
                            Element element) {
  detail::guard(finalPath_, path, [&] {
    auto it = impl_->streams.find(path);
    if (it == impl_->streams.end())
      throw H5Error("'" + path + "' is not a row stream of this writer");
    auto& s = it->second;
    if (s.element != element)
      throw H5Error("'" + path + "': appended values of the wrong element type");
    if (rows == 0) return;
    std::vector<hsize_t> offset(s.dims.size(), 0), count = s.dims;
    offset[0] = s.dims[0];
    count[0] = rows;
    s.dims[0] += rows;
    s.dataset.extend(s.dims.data());
    H5::DataSpace fileSpace = s.dataset.getSpace();
    fileSpace.selectHyperslab(H5S_SELECT_SET, count.data(), offset.data());
    H5::DataSpace memorySpace(static_cast<int>(count.size()), count.data());
    const H5::PredType& type =
        element == Element::Float64 ? H5::PredType::NATIVE_DOUBLE : H5::PredType::NATIVE_INT64;
    s.dataset.write(data, type, memorySpace, fileSpace);
  });
}

void H5Writer::appendRows(const std::string& path, std::size_t rows, const double* rowMajorData) {
  appendRowsOf(path, rows, rowMajorData, Element::Float64);
}

void H5Writer::appendRows(const std::string& path, std::size_t rows,
                          const std::int64_t* rowMajorData) {
  appendRowsOf(path, rows, rowMajorData, Element::Int64);
}

void H5Writer::writeVector(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& v) {
  const Eigen::VectorXd copy = v;  // contiguous
  writeArray(path, {static_cast<std::size_t>(copy.size())}, copy.data());
}

void H5Writer::writeMatrix(const std::string& path, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rowMajor = m;
  writeArray(path, {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())},
             rowMajor.data());
}

void H5Writer::writeIntegers(const std::string& path, const std::vector<std::int64_t>& values) {
  detail::guard(finalPath_, path, [&] {
    detail::ensureGroups(impl_->file, path, false);
    const hsize_t dims[1] = {values.size()};
    H5::DataSpace space(1, dims);
    H5::DataSet ds = impl_->file.createDataSet(path, H5::PredType::NATIVE_INT64, space);
    if (!values.empty()) ds.write(values.data(), H5::PredType::NATIVE_INT64);
    ds.close();  // a failure here (a full disk) is this write's error, not a destructor's
  });
}

void H5Writer::writeIntegerMatrix(
    const std::string& path,
    const Eigen::Ref<const Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>&
        m) {
  detail::guard(finalPath_, path, [&] {
    detail::ensureGroups(impl_->file, path, false);
    const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wide =
        m.cast<std::int64_t>();
    const hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
    H5::DataSpace space(2, dims);
    H5::DataSet ds = impl_->file.createDataSet(path, H5::PredType::NATIVE_INT64, space);
    if (wide.size() > 0) ds.write(wide.data(), H5::PredType::NATIVE_INT64);
    ds.close();  // a failure here (a full disk) is this write's error, not a destructor's
  });
}

void H5Writer::writeStrings(const std::string& path, const std::vector<std::string>& values) {
  detail::guard(finalPath_, path, [&] {
    detail::ensureGroups(impl_->file, path, false);
    std::vector<const char*> pointers;
    for (const auto& s : values) pointers.push_back(s.c_str());
    const hsize_t dims[1] = {values.size()};
    H5::DataSpace space(1, dims);
    const H5::StrType type = detail::variableString();
    H5::DataSet ds = impl_->file.createDataSet(path, type, space);
    if (!values.empty()) ds.write(pointers.data(), type);
    ds.close();  // a failure here (a full disk) is this write's error, not a destructor's
  });
}

void H5Writer::setAttribute(const std::string& objectPath, const std::string& name, double value) {
  detail::guard(finalPath_, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      H5::Attribute a = object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace());
      a.write(H5::PredType::NATIVE_DOUBLE, &value);
    });
  });
}

void H5Writer::setAttribute(const std::string& objectPath, const std::string& name,
                            std::int64_t value) {
  detail::guard(finalPath_, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      H5::Attribute a = object.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace());
      a.write(H5::PredType::NATIVE_INT64, &value);
    });
  });
}

void H5Writer::setAttribute(const std::string& objectPath, const std::string& name,
                            const std::string& value) {
  detail::guard(finalPath_, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      const H5::StrType type = detail::variableString();
      H5::Attribute a = object.createAttribute(name, type, H5::DataSpace());
      a.write(type, value);
    });
  });
}

void H5Writer::setAttribute(const std::string& objectPath, const std::string& name,
                            const Eigen::Ref<const Eigen::VectorXd>& values) {
  detail::guard(finalPath_, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      const Eigen::VectorXd copy = values;
      const hsize_t dims[1] = {static_cast<hsize_t>(copy.size())};
      H5::Attribute a =
          object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
      a.write(H5::PredType::NATIVE_DOUBLE, copy.data());
    });
  });
}

void H5Writer::setAttribute(const std::string& objectPath, const std::string& name,
                            const std::vector<std::int64_t>& values) {
  detail::guard(finalPath_, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      const hsize_t dims[1] = {static_cast<hsize_t>(values.size())};
      H5::Attribute a =
          object.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(1, dims));
      a.write(H5::PredType::NATIVE_INT64, values.data());
    });
  });
}

void H5Writer::commit(bool replaceExisting) {
  if (committed_) throw H5Error("H5Writer::commit called twice for '" + finalPath_.string() + "'");
  detail::guard(finalPath_, "/", [&] {
    impl_->file.flush(H5F_SCOPE_GLOBAL);
    if (!impl_->closeAll()) throw H5Error("cannot close (is the disk full?)");
  });
  // Whatever happens from here, the finished file is either published or kept (never removed).
  committed_ = true;
  publishOrKeep(*temporary_, finalPath_, replaceExisting);
}

}  // namespace gpcddp::io
