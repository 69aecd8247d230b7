#include "gpcddp/io/h5_reader.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>

#include "h5_detail.hpp"

namespace gpcddp::io {

struct H5Reader::Impl {
  std::filesystem::path path;
  H5::H5File file;
};

H5Reader::H5Reader(const std::filesystem::path& path) {
  detail::silenceHdf5();
  try {
    impl_ = std::make_unique<Impl>(Impl{path, H5::H5File(path.string(), H5F_ACC_RDONLY)});
  } catch (const H5::Exception&) {
    throw H5Error("cannot open HDF5 file '" + path.string() + "' for reading");
  }
}

H5Reader::~H5Reader() = default;

bool H5Reader::exists(const std::string& path) const {
  return detail::linkExists(impl_->file, path);
}

std::vector<std::size_t> H5Reader::shape(const std::string& path) const {
  std::vector<std::size_t> out;
  detail::guard(impl_->path, path, [&] {
    const H5::DataSpace space = impl_->file.openDataSet(path).getSpace();
    std::vector<hsize_t> dims(space.getSimpleExtentNdims());
    space.getSimpleExtentDims(dims.data());
    out.assign(dims.begin(), dims.end());
  });
  return out;
}

std::vector<double> H5Reader::readFlat(const std::string& path) const {
  std::vector<double> out;
  detail::guard(impl_->path, path, [&] {
    const H5::DataSet ds = impl_->file.openDataSet(path);
    out.resize(ds.getSpace().getSimpleExtentNpoints());
    if (!out.empty()) ds.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  });
  return out;
}

Eigen::VectorXd H5Reader::readVector(const std::string& path) const {
  const std::vector<double> flat = readFlat(path);
  return Eigen::Map<const Eigen::VectorXd>(flat.data(), static_cast<Eigen::Index>(flat.size()));
}

Eigen::MatrixXd H5Reader::readMatrix(const std::string& path) const {
  const std::vector<std::size_t> dims = shape(path);
  if (dims.size() != 2) throw H5Error("dataset '" + path + "' is not 2-D");
  const std::vector<double> flat = readFlat(path);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      flat.data(), static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
}

std::vector<std::int64_t> H5Reader::readIntegers(const std::string& path) const {
  std::vector<std::int64_t> out;
  detail::guard(impl_->path, path, [&] {
    const H5::DataSet ds = impl_->file.openDataSet(path);
    out.resize(ds.getSpace().getSimpleExtentNpoints());
    if (!out.empty()) ds.read(out.data(), H5::PredType::NATIVE_INT64);
  });
  return out;
}

std::vector<std::string> H5Reader::readStrings(const std::string& path) const {
  std::vector<std::string> out;
  detail::guard(impl_->path, path, [&] {
    const H5::DataSet ds = impl_->file.openDataSet(path);
    const H5::DataSpace space = ds.getSpace();
    const H5::StrType type = detail::variableString();
    std::vector<char*> raw(space.getSimpleExtentNpoints(), nullptr);
    if (raw.empty()) return;
    ds.read(raw.data(), type);
    for (char* s : raw) out.emplace_back(s ? s : "");
    H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, raw.data());
  });
  return out;
}

bool H5Reader::hasAttribute(const std::string& objectPath, const std::string& name) const {
  if (!exists(objectPath)) return false;
  bool has = false;
  detail::guard(impl_->path, objectPath, [&] {
    detail::withObject(impl_->file, objectPath,
                       [&](H5::H5Object& object) { has = object.attrExists(name); });
  });
  return has;
}

double H5Reader::readDoubleAttribute(const std::string& objectPath, const std::string& name) const {
  double value = 0.0;
  detail::guard(impl_->path, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      object.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &value);
    });
  });
  return value;
}

std::int64_t H5Reader::readIntegerAttribute(const std::string& objectPath,
                                            const std::string& name) const {
  std::int64_t value = 0;
  detail::guard(impl_->path, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      object.openAttribute(name).read(H5::PredType::NATIVE_INT64, &value);
    });
  });
  return value;
}

std::string H5Reader::readStringAttribute(const std::string& objectPath,
                                          const std::string& name) const {
  std::string value;
  detail::guard(impl_->path, objectPath + "@" + name, [&] {
    detail::withObject(impl_->file, objectPath, [&](H5::H5Object& object) {
      H5::Attribute a = object.openAttribute(name);
      a.read(a.getStrType(), value);
    });
  });
  return value;
}

namespace {

herr_t collectLink(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
}

bool allFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

void scanAttributes(H5::H5Object& object, const std::string& path, std::vector<std::string>& out) {
  for (int i = 0; i < object.getNumAttrs(); ++i) {
    H5::Attribute a = object.openAttribute(static_cast<unsigned>(i));
    if (a.getTypeClass() != H5T_FLOAT) continue;
    std::vector<double> values(static_cast<std::size_t>(a.getSpace().getSimpleExtentNpoints()));
    if (!values.empty()) a.read(H5::PredType::NATIVE_DOUBLE, values.data());
    if (!allFinite(values)) out.push_back(path + "@" + a.getName());
  }
}

}  // namespace

std::vector<std::string> H5Reader::nonFiniteValues() const {
  std::vector<std::string> out;
  detail::guard(impl_->path, "/", [&] {
    std::vector<std::string> links;
    H5Lvisit(impl_->file.getId(), H5_INDEX_NAME, H5_ITER_INC, collectLink, &links);
    H5::Group root = impl_->file.openGroup("/");
    scanAttributes(root, "/", out);
    for (const std::string& link : links) {
      const H5O_type_t type = impl_->file.childObjType(link);
      if (type == H5O_TYPE_GROUP) {
        H5::Group g = impl_->file.openGroup(link);
        scanAttributes(g, link, out);
      } else if (type == H5O_TYPE_DATASET) {
        H5::DataSet ds = impl_->file.openDataSet(link);
        scanAttributes(ds, link, out);
        if (ds.getTypeClass() == H5T_FLOAT && !allFinite(readFlat(link))) out.push_back(link);
      }
    }
  });
  return out;
}

}  // namespace gpcddp::io
