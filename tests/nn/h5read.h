// tests/nn/h5read.h — reads fixture arrays written by h5py (row-major) into column-major
// matrices: an (a, b) dataset becomes a b x a matrix (so an (N, F) batch is F x N, stickbot's
// layout) unless `as_written` keeps (a x b).
#pragma once

#include <H5Cpp.h>

#include <string>
#include <vector>

#include "nn/tensor.h"

namespace stickbot::test {

inline nn::Mat<double> h5_read(const std::string& file, const std::string& path, bool as_written = false) {
  H5::H5File f(file, H5F_ACC_RDONLY);
  H5::DataSet d = f.openDataSet(path);
  H5::DataSpace s = d.getSpace();
  std::vector<hsize_t> dims(size_t(s.getSimpleExtentNdims()));
  if (!dims.empty()) s.getSimpleExtentDims(dims.data());
  const nn::Index a = dims.empty() ? 1 : nn::Index(dims[0]), b = dims.size() > 1 ? nn::Index(dims[1]) : 1;
  nn::Mat<double> m(b, a);  // column-major b x a == row-major a x b
  d.read(m.data(), H5::PredType::NATIVE_DOUBLE);
  if (as_written) return m.transpose();
  return m;
}

inline std::string h5_attr(const std::string& file, const std::string& path, const std::string& name) {
  H5::H5File f(file, H5F_ACC_RDONLY);
  H5::Group g = f.openGroup(path);
  H5::Attribute a = g.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

}  // namespace stickbot::test
