#include "nn/model_io.h"

#include <H5Cpp.h>
#include <unistd.h>

#include <cstdio>
#include <set>

#include "nn/builder.h"

namespace stickbot::nn {

using nlohmann::json;

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void write_string_attr(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute a = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

void write_int_attr(H5::H5Object& obj, const std::string& name, long long value) {
  H5::Attribute a = obj.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_LLONG, &value);
}

std::string read_string_attr(const H5::H5Object& obj, const std::string& name, const std::string& file) {
  if (!obj.attrExists(name)) throw ModelFileError(file + ": missing attribute '" + name + "'");
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

template <class T>
const H5::PredType& h5type() {
  return sizeof(T) == 4 ? H5::PredType::NATIVE_FLOAT : H5::PredType::NATIVE_DOUBLE;
}

std::string shape_str(const std::vector<hsize_t>& s) {
  std::string r = "(";
  for (size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
  return r + (s.size() == 1 ? ",)" : ")");
}

// Writes a column-major rows x cols block as a row-major dataset of the given shape.
template <class T>
void write_tensor(H5::Group& g, const std::string& name, const T* data, Index rows, Index cols, bool matrix) {
  if (matrix) {
    const hsize_t dims[2] = {hsize_t(rows), hsize_t(cols)};
    const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm =
        Eigen::Map<const Mat<T>>(data, rows, cols);
    H5::DataSet d = g.createDataSet(name, h5type<T>(), H5::DataSpace(2, dims));
    d.write(rm.data(), h5type<T>());
  } else {
    const hsize_t dims[1] = {hsize_t(rows * cols)};
    H5::DataSet d = g.createDataSet(name, h5type<T>(), H5::DataSpace(1, dims));
    d.write(data, h5type<T>());
  }
}

std::vector<hsize_t> dataset_shape(const H5::DataSet& d) {
  H5::DataSpace s = d.getSpace();
  std::vector<hsize_t> dims(size_t(s.getSimpleExtentNdims()));
  if (!dims.empty()) s.getSimpleExtentDims(dims.data());
  return dims;
}

// Reads a dataset of the expected shape into a column-major buffer.
template <class T>
void read_tensor(const H5::DataSet& d, T* out, Index rows, Index cols, bool matrix, const std::string& what) {
  const std::vector<hsize_t> have = dataset_shape(d);
  std::vector<hsize_t> want = matrix ? std::vector<hsize_t>{hsize_t(rows), hsize_t(cols)}
                                     : std::vector<hsize_t>{hsize_t(rows * cols)};
  hsize_t n_have = 1;
  for (hsize_t h : have) n_have *= h;
  const bool scalar_ok = !matrix && rows * cols == 1 && n_have == 1;  // PyTorch 0-d tensors
  if (have != want && !scalar_ok)
    throw ModelFileError(what + " has shape " + shape_str(have) + " in the file, the network expects " + shape_str(want));
  if (matrix) {
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm(rows, cols);
    d.read(rm.data(), h5type<T>());
    Eigen::Map<Mat<T>>(out, rows, cols) = rm;
  } else {
    d.read(out, h5type<T>());
  }
}

std::string apply_renames(const std::string& name, const Renames& renames) {
  for (const auto& [from, to] : renames)
    if (name.compare(0, from.size(), from) == 0) return to + name.substr(from.size());
  return name;
}

// All dataset names below a group, recursively, as "a.b.c" for nested groups "a/b/c"
// (h5py writes a state dict either flat with dots or nested).
void list_datasets(const H5::Group& g, const std::string& prefix, std::vector<std::string>& out) {
  for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
    const std::string n = g.getObjnameByIdx(i);
    const H5G_obj_t t = g.getObjTypeByIdx(i);
    if (t == H5G_DATASET) out.push_back(prefix + n);
    else if (t == H5G_GROUP) list_datasets(g.openGroup(n), prefix + n + ".", out);
  }
}

H5::DataSet open_dotted(const H5::Group& root, const std::string& dotted) {
  if (root.nameExists(dotted)) return root.openDataSet(dotted);
  std::string path = dotted;  // nested groups
  for (char& c : path) if (c == '.') c = '/';
  return root.openDataSet(path);
}

}  // namespace

template <class T>
void save_model(const std::string& path, const Network<T>& net, const json& metadata, const ArrayMap& arrays) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    H5::Exception::dontPrint();
    {
      H5::H5File f(tmp, H5F_ACC_TRUNC);
      write_string_attr(f, "format", "stickbot-model");
      write_int_attr(f, "format_version", kModelFormatVersion);
      write_string_attr(f, "architecture", net.architecture().dump());
      write_string_attr(f, "metadata", metadata.is_null() ? "{}" : metadata.dump());
      write_string_attr(f, "scalar", sizeof(T) == 4 ? "float32" : "float64");
      H5::Group sd = f.createGroup("state_dict");
      for (const Param<T>* p : net.param_list()) write_tensor(sd, p->name, p->value, p->rows, p->cols, p->matrix);
      for (const Buffer<T>* b : net.buffer_list()) {
        if (b->integer) {
          const long long v = static_cast<long long>(b->value[0]);
          H5::DataSet d = sd.createDataSet(b->name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR));
          d.write(&v, H5::PredType::NATIVE_LLONG);
        } else {
          write_tensor(sd, b->name, b->value, b->size, 1, false);
        }
      }
      H5::Group ag = f.createGroup("arrays");
      for (const auto& [name, m] : arrays) {
        const RowMat rm = m;
        const hsize_t dims[2] = {hsize_t(m.rows()), hsize_t(m.cols())};
        H5::DataSet d = ag.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(m.cols() == 1 ? 1 : 2, dims));
        d.write(rm.data(), H5::PredType::NATIVE_DOUBLE);
      }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw ModelFileError(path + ": cannot rename the temporary file into place");
  } catch (const H5::Exception& e) {
    std::remove(tmp.c_str());
    throw ModelFileError(path + ": cannot write model file (" + e.getDetailMsg() + ")");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

LoadedModelInfo read_model_info(const std::string& path) {
  LoadedModelInfo info;
  try {
    H5::Exception::dontPrint();
    H5::H5File f(path, H5F_ACC_RDONLY);
    if (read_string_attr(f, "format", path) != "stickbot-model")
      throw ModelFileError(path + ": not a stickbot model file (attribute 'format')");
    long long version = 0;
    if (!f.attrExists("format_version")) throw ModelFileError(path + ": missing attribute 'format_version'");
    f.openAttribute("format_version").read(H5::PredType::NATIVE_LLONG, &version);
    if (version != kModelFormatVersion)
      throw ModelFileError(path + ": model format version " + std::to_string(version) +
                           " is not supported (this stickbot reads version " + std::to_string(kModelFormatVersion) + ")");
    info.architecture = json::parse(read_string_attr(f, "architecture", path));
    info.metadata = json::parse(read_string_attr(f, "metadata", path));
    if (f.nameExists("arrays")) {
      H5::Group ag = f.openGroup("arrays");
      for (hsize_t i = 0; i < ag.getNumObjs(); ++i) {
        const std::string n = ag.getObjnameByIdx(i);
        H5::DataSet d = ag.openDataSet(n);
        const std::vector<hsize_t> s = dataset_shape(d);
        const Index rows = s.empty() ? 1 : Index(s[0]), cols = s.size() > 1 ? Index(s[1]) : 1;
        RowMat rm(rows, cols);
        d.read(rm.data(), H5::PredType::NATIVE_DOUBLE);
        info.arrays[n] = rm;
      }
    }
  } catch (const H5::Exception& e) {
    throw ModelFileError(path + ": cannot read model file (" + e.getDetailMsg() + ")");
  } catch (const json::exception& e) {
    throw ModelFileError(path + ": bad JSON attribute (" + std::string(e.what()) + ")");
  }
  return info;
}

template <class T>
std::unique_ptr<Network<T>> load_model(const std::string& path, LoadedModelInfo* info_out) {
  LoadedModelInfo info = read_model_info(path);
  std::unique_ptr<Network<T>> net;
  try {
    net = std::make_unique<Network<T>>(info.architecture);
  } catch (const std::invalid_argument& e) {
    throw ModelFileError(path + ": " + e.what());
  }
  load_state_dict(*net, path, "/state_dict");
  if (info_out) *info_out = std::move(info);
  return net;
}

template <class T>
void load_state_dict(Network<T>& net, const std::string& path, const std::string& group, const Renames& renames,
                     bool strict) {
  try {
    H5::Exception::dontPrint();
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::Group g = f.openGroup(group);
    std::vector<std::string> names;
    list_datasets(g, "", names);
    std::map<std::string, std::string> by_net_name;  // network name -> file name
    for (const std::string& n : names) by_net_name[apply_renames(n, renames)] = n;
    std::set<std::string> used;
    auto find = [&](const std::string& net_name) -> const std::string* {
      auto it = by_net_name.find(net_name);
      if (it == by_net_name.end()) {
        if (strict) throw ModelFileError(path + ": tensor '" + net_name + "' is missing from " + group);
        return nullptr;
      }
      used.insert(it->second);
      return &it->second;
    };
    for (Param<T>* p : net.param_list()) {
      const std::string* fn = find(p->name);
      if (fn) read_tensor(open_dotted(g, *fn), p->value, p->rows, p->cols, p->matrix, path + ": tensor '" + p->name + "'");
    }
    for (Buffer<T>* b : net.buffer_list()) {
      const std::string* fn = find(b->name);
      if (!fn) continue;
      H5::DataSet d = open_dotted(g, *fn);
      if (b->integer) {
        long long v = 0;
        d.read(&v, H5::PredType::NATIVE_LLONG);
        b->value[0] = T(v);
      } else {
        read_tensor(d, b->value, b->size, 1, false, path + ": tensor '" + b->name + "'");
      }
    }
    net.touch_params();
    if (strict)
      for (const std::string& n : names)
        if (!used.count(n))
          throw ModelFileError(path + ": tensor '" + n + "' in " + group + " matches no tensor of the network");
  } catch (const H5::Exception& e) {
    throw ModelFileError(path + ": cannot read tensors from " + group + " (" + e.getDetailMsg() + ")");
  }
}

template void save_model<float>(const std::string&, const Network<float>&, const json&, const ArrayMap&);
template void save_model<double>(const std::string&, const Network<double>&, const json&, const ArrayMap&);
template std::unique_ptr<Network<float>> load_model<float>(const std::string&, LoadedModelInfo*);
template std::unique_ptr<Network<double>> load_model<double>(const std::string&, LoadedModelInfo*);
template void load_state_dict<float>(Network<float>&, const std::string&, const std::string&, const Renames&, bool);
template void load_state_dict<double>(Network<double>&, const std::string&, const std::string&, const Renames&, bool);

}  // namespace stickbot::nn
