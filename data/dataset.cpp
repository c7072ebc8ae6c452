#include "data/dataset.h"

#include <H5Cpp.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "data/atomic_file.h"
#include "data/error.h"
#include "data/rotation.h"

namespace stickbot::data {

namespace {

constexpr int kVersion = 1;

void silence() { H5::Exception::dontPrint(); }

void attr_str(H5::H5Object& o, const char* name, const std::string& v) {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, v);
}
void attr_num(H5::H5Object& o, const char* name, double v) {
  H5::Attribute a = o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &v);
}
void attr_int(H5::H5Object& o, const char* name, long long v) {
  H5::Attribute a = o.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_LLONG, &v);
}
void attr_strs(H5::H5Object& o, const char* name, const std::vector<std::string>& v) {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t n = v.size();
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(1, &n));
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  a.write(t, p.data());
}

std::string read_attr_str(const H5::H5Object& o, const char* name, const std::string& fallback = "") {
  if (!o.attrExists(name)) return fallback;
  H5::Attribute a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}
double read_attr_num(const H5::H5Object& o, const char* name, double fallback = 0) {
  if (!o.attrExists(name)) return fallback;
  double v;
  o.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}
std::vector<std::string> read_attr_strs(const H5::H5Object& o, const char* name) {
  std::vector<std::string> out;
  if (!o.attrExists(name)) return out;
  H5::Attribute a = o.openAttribute(name);
  hsize_t n = 0;
  a.getSpace().getSimpleExtentDims(&n);
  std::vector<char*> p(n);
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  a.read(t, p.data());
  for (char* c : p) out.emplace_back(c ? c : "");
  H5Dvlen_reclaim(t.getId(), a.getSpace().getId(), H5P_DEFAULT, p.data());
  return out;
}

template <class T>
const H5::PredType& h5type();
template <>
const H5::PredType& h5type<float>() { return H5::PredType::NATIVE_FLOAT; }
template <>
const H5::PredType& h5type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <>
const H5::PredType& h5type<uint8_t>() { return H5::PredType::NATIVE_UINT8; }
template <>
const H5::PredType& h5type<int32_t>() { return H5::PredType::NATIVE_INT32; }

template <class T>
void write(H5::Group& g, const char* name, const std::vector<T>& v, std::vector<hsize_t> dims) {
  size_t n = 1;
  for (auto d : dims) n *= size_t(d);
  if (n != v.size()) fail(std::string("dataset writer: array ") + name + " has " + std::to_string(v.size()) + " values, expected " + std::to_string(n));
  H5::DataSpace space(int(dims.size()), dims.data());
  H5::DSetCreatPropList plist;
  if (n > 4096 && dims[0] > 1) {  // chunk + compress the big arrays (frames first)
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], std::max<hsize_t>(1, 65536 / std::max<size_t>(1, n / dims[0])));
    plist.setChunk(int(chunk.size()), chunk.data());
    plist.setShuffle();
    plist.setDeflate(1);
  }
  H5::DataSet d = g.createDataSet(name, h5type<T>(), space, plist);
  if (n) d.write(v.data(), h5type<T>());
}

template <class T>
std::vector<T> read(const H5::Group& g, const char* name, std::vector<hsize_t>* dims_out = nullptr) {
  std::vector<T> v;
  if (!g.nameExists(name)) return v;
  H5::DataSet d = g.openDataSet(name);
  H5::DataSpace s = d.getSpace();
  const int nd = s.getSimpleExtentNdims();
  std::vector<hsize_t> dims(size_t(std::max(nd, 0)));
  s.getSimpleExtentDims(dims.data());
  size_t n = 1;
  for (auto x : dims) n *= size_t(x);
  v.resize(n);
  if (n) d.read(v.data(), h5type<T>());
  if (dims_out) *dims_out = dims;
  return v;
}

template <class F>
auto guarded(const std::string& path, F&& f) -> decltype(f()) {
  silence();
  try {
    return f();
  } catch (const H5::Exception& e) {
    fail(path + ": not a readable stickbot dataset (HDF5: " + e.getDetailMsg() + ")");
  }
}

}  // namespace

struct DatasetWriter::Impl {
  AtomicPath out;
  std::unique_ptr<H5::H5File> file_ptr;  // pointers: HDF5's C++ classes have deprecated copy-assignment
  std::unique_ptr<H5::Group> seqs_ptr;
  std::set<std::string> names;
  bool first = true, closed = false;
  explicit Impl(const std::string& p) : out(p) {}
};

DatasetWriter::DatasetWriter(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
  silence();
  try {
    impl_->file_ptr = std::make_unique<H5::H5File>(impl_->out.temp(), H5F_ACC_TRUNC);
    impl_->seqs_ptr = std::make_unique<H5::Group>(impl_->file_ptr->createGroup("sequences"));
    attr_str(*impl_->file_ptr, "format", "stickbot-dataset");
    attr_int(*impl_->file_ptr, "version", kVersion);
    attr_str(*impl_->file_ptr, "units", "m, rad, px");
  } catch (const H5::Exception& e) {
    fail(path + ": cannot create the dataset (HDF5: " + e.getDetailMsg() + ")");
  }
}

DatasetWriter::~DatasetWriter() {
  if (!impl_->closed) {
    try {
      if (impl_->seqs_ptr) impl_->seqs_ptr->close();
      if (impl_->file_ptr) impl_->file_ptr->close();
    } catch (...) {
    }
  }  // AtomicPath removes the temp file unless committed
}

void DatasetWriter::add(const Sequence& s) {
  Impl& I = *impl_;
  H5::H5File& file = *I.file_ptr;
  H5::Group& seqs = *I.seqs_ptr;
  if (!I.names.insert(s.meta.name).second) fail("dataset writer: sequence name '" + s.meta.name + "' repeats");
  silence();
  try {
    if (I.first) {
      attr_str(file, "keypoint_set", s.keypoint_set);
      attr_strs(file, "keypoint_names", s.keypoint_names);
      attr_str(file, "map", s.map);
      attr_str(file, "twist_method", s.twist_method);
      attr_strs(file, "limb_names", std::vector<std::string>(kLimbNames.begin(), kLimbNames.end()));
      attr_strs(file, "flexion_names", {"elbow_l", "elbow_r", "knee_l", "knee_r"});
      attr_strs(file, "arm_total_twist_names", {"left", "right"});
      I.first = false;
    }
    H5::Group g = seqs.createGroup(s.meta.name);
    attr_str(g, "subject", s.meta.subject);
    attr_str(g, "action", s.meta.action);
    attr_str(g, "source", s.meta.source);
    attr_str(g, "format", s.meta.format);
    attr_str(g, "units", "m");
    attr_str(g, "up_axis", s.meta.up_axis);
    attr_num(g, "fps", s.fps);
    attr_num(g, "source_fps", s.source_fps);
    attr_int(g, "frames", s.frames);
    attr_int(g, "source_frames", s.source_frames);
    attr_num(g, "norm_scale", s.norm_scale);
    attr_int(g, "has_labels", s.has_labels);
    const hsize_t T = hsize_t(s.frames), K = hsize_t(s.K());
    write(g, "keypoints3d", s.keypoints3d, {T, K, 3});
    write(g, "keypoints3d_root", s.keypoints3d_root, {T, K, 3});
    write(g, "keypoints3d_norm", s.keypoints3d_norm, {T, K, 3});
    write(g, "keypoint_flags", s.keypoint_flags, {T, K});
    if (s.has_labels) {
      write(g, "twist", s.twist, {T, 8});
      write(g, "twist_mask", s.twist_mask, {T, 8});
      write(g, "flexion", s.flexion, {T, 4});
      write(g, "arm_total_twist", s.arm_total_twist, {T, 2});
      write(g, "segment_rotation", s.segment_rotation, {T, 8, 3, 3});
      write(g, "segment_rot6d", s.segment_rot6d, {T, 8, 6});
      // discontinuities: (frame, limb, repaired) at the source rate
      std::vector<int32_t> j;
      for (int l = 0; l < kLimbs; ++l)
        for (int f : s.jumps.limbs[l].frames) j.insert(j.end(), {f, l});
      write(g, "jumps", j, {hsize_t(j.size() / 2), 2});
      std::vector<int32_t> counts;
      for (int l = 0; l < kLimbs; ++l) counts.insert(counts.end(), {s.jumps.limbs[l].jumps, s.jumps.limbs[l].flips_repaired, s.jumps.limbs[l].masked});
      write(g, "jump_counts", counts, {8, 3});
    }
    H5::Group cams = g.createGroup("cameras");
    for (const auto& c : s.cameras) {
      H5::Group cg = cams.createGroup(c.camera.name);
      attr_int(cg, "width", c.camera.width);
      attr_int(cg, "height", c.camera.height);
      std::vector<double> R(9);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R[a * 3 + b] = c.camera.R(a, b);
      write(cg, "R", R, {3, 3});
      write(cg, "T", std::vector<double>{c.camera.T.x(), c.camera.T.y(), c.camera.T.z()}, {3});
      write(cg, "f", std::vector<double>{c.camera.f[0], c.camera.f[1]}, {2});
      write(cg, "c", std::vector<double>{c.camera.c[0], c.camera.c[1]}, {2});
      write(cg, "k", std::vector<double>{c.camera.k[0], c.camera.k[1], c.camera.k[2]}, {3});
      write(cg, "p", std::vector<double>{c.camera.p[0], c.camera.p[1]}, {2});
      write(cg, "keypoints2d", c.keypoints2d, {T, K, 2});
      write(cg, "keypoints3d_cam", c.keypoints3d_cam, {T, K, 3});
    }
    if (s.has_motion) {
      H5::Group m = g.createGroup("motion");
      const hsize_t J = hsize_t(s.skeleton.size()), MT = hsize_t(s.motion.frames);
      attr_strs(m, "joint_names", s.skeleton.names());
      attr_num(m, "fps", s.motion.fps);
      std::vector<int32_t> parents;
      std::vector<double> offsets, root;
      std::vector<float> q, jt;
      for (const auto& j : s.skeleton.joints) {
        parents.push_back(j.parent);
        offsets.insert(offsets.end(), {j.offset.x(), j.offset.y(), j.offset.z()});
      }
      for (const auto& r : s.motion.rotation) q.insert(q.end(), {float(r.w()), float(r.x()), float(r.y()), float(r.z())});
      for (const auto& r : s.motion.root_translation) root.insert(root.end(), {r.x(), r.y(), r.z()});
      for (const auto& r : s.motion.joint_translation) jt.insert(jt.end(), {float(r.x()), float(r.y()), float(r.z())});
      write(m, "parents", parents, {J});
      write(m, "offsets", offsets, {J, 3});
      write(m, "rotations", q, {MT, J, 4});
      write(m, "root_translation", root, {MT, 3});
      if (!jt.empty()) write(m, "joint_translation", jt, {MT, J, 3});
    }
  } catch (const H5::Exception& e) {
    fail(I.out.path() + ": writing sequence " + s.meta.name + " failed (HDF5: " + e.getDetailMsg() + ")");
  }
}

void DatasetWriter::close() {
  Impl& I = *impl_;
  silence();
  try {
    attr_int(*I.file_ptr, "sequences", (long long)I.names.size());
    I.seqs_ptr->close();
    I.file_ptr->close();
  } catch (const H5::Exception& e) {
    fail(I.out.path() + ": closing the dataset failed (HDF5: " + e.getDetailMsg() + ")");
  }
  I.closed = true;
  I.out.commit();
}

bool is_hdf5(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  unsigned char b[8] = {0};
  const size_t n = std::fread(b, 1, 8, f);
  std::fclose(f);
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  return n == 8 && std::equal(b, b + 8, sig);
}

DatasetAttrs read_dataset_attrs(const std::string& path) {
  if (!is_hdf5(path)) fail(path + ": not an HDF5 file (expected a dataset written by stickbot data build)");
  return guarded(path, [&] {
    H5::H5File f(path, H5F_ACC_RDONLY);
    DatasetAttrs a;
    a.format = read_attr_str(f, "format");
    if (a.format != "stickbot-dataset") fail(path + ": not a stickbot dataset (format attribute '" + a.format + "')");
    a.version = int(read_attr_num(f, "version"));
    a.keypoint_set = read_attr_str(f, "keypoint_set");
    a.map = read_attr_str(f, "map");
    a.twist_method = read_attr_str(f, "twist_method");
    a.keypoint_names = read_attr_strs(f, "keypoint_names");
    a.limb_names = read_attr_strs(f, "limb_names");
    return a;
  });
}

std::vector<std::string> list_sequences(const std::string& path) {
  read_dataset_attrs(path);
  return guarded(path, [&] {
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::Group g = f.openGroup("sequences");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) names.push_back(g.getObjnameByIdx(i));
    return names;
  });
}

Sequence read_sequence(const std::string& path, const std::string& name, bool with_cameras, bool with_motion) {
  return guarded(path, [&] {
    H5::H5File f(path, H5F_ACC_RDONLY);
    const H5::Group root = f.openGroup("sequences");
    if (!root.nameExists(name)) fail(path + ": no sequence '" + name + "'");
    const H5::Group g = root.openGroup(name);
    Sequence s;
    s.meta.name = name;
    s.meta.subject = read_attr_str(g, "subject");
    s.meta.action = read_attr_str(g, "action");
    s.meta.source = read_attr_str(g, "source");
    s.meta.format = read_attr_str(g, "format");
    s.meta.up_axis = read_attr_str(g, "up_axis", "y");
    s.fps = read_attr_num(g, "fps");
    s.source_fps = read_attr_num(g, "source_fps");
    s.frames = int(read_attr_num(g, "frames"));
    s.source_frames = int(read_attr_num(g, "source_frames"));
    s.norm_scale = read_attr_num(g, "norm_scale", 1);
    s.keypoint_names = read_attr_strs(f, "keypoint_names");
    s.keypoint_set = read_attr_str(f, "keypoint_set");
    s.map = read_attr_str(f, "map");
    s.twist_method = read_attr_str(f, "twist_method");
    s.keypoints3d = read<float>(g, "keypoints3d");
    s.keypoints3d_root = read<float>(g, "keypoints3d_root");
    s.keypoints3d_norm = read<float>(g, "keypoints3d_norm");
    s.keypoint_flags = read<uint8_t>(g, "keypoint_flags");
    s.has_labels = g.nameExists("twist");
    if (s.has_labels) {
      s.twist = read<float>(g, "twist");
      s.twist_mask = read<uint8_t>(g, "twist_mask");
      s.flexion = read<float>(g, "flexion");
      s.arm_total_twist = read<float>(g, "arm_total_twist");
      s.segment_rotation = read<float>(g, "segment_rotation");
      s.segment_rot6d = read<float>(g, "segment_rot6d");
      const auto counts = read<int32_t>(g, "jump_counts");
      for (int l = 0; l < kLimbs && size_t(l * 3 + 2) < counts.size(); ++l) {
        s.jumps.limbs[l].jumps = counts[l * 3];
        s.jumps.limbs[l].flips_repaired = counts[l * 3 + 1];
        s.jumps.limbs[l].masked = counts[l * 3 + 2];
      }
      const auto j = read<int32_t>(g, "jumps");
      for (size_t i = 0; i + 1 < j.size(); i += 2)
        if (j[i + 1] >= 0 && j[i + 1] < kLimbs) s.jumps.limbs[j[i + 1]].frames.push_back(j[i]);
    }
    const size_t n = size_t(s.frames) * s.keypoint_names.size();
    if (s.keypoints3d.size() != n * 3) fail(path + ": sequence " + name + ": keypoints3d does not match frames x keypoints x 3");
    if (with_cameras && g.nameExists("cameras")) {
      const H5::Group cams = g.openGroup("cameras");
      for (hsize_t i = 0; i < cams.getNumObjs(); ++i) {
        const std::string cn = cams.getObjnameByIdx(i);
        const H5::Group cg = cams.openGroup(cn);
        SequenceCamera sc;
        sc.camera.name = cn;
        sc.camera.width = int(read_attr_num(cg, "width"));
        sc.camera.height = int(read_attr_num(cg, "height"));
        const auto R = read<double>(cg, "R"), T = read<double>(cg, "T"), F = read<double>(cg, "f"), C = read<double>(cg, "c"),
                   Kd = read<double>(cg, "k"), P = read<double>(cg, "p");
        if (R.size() != 9 || T.size() != 3 || F.size() != 2 || C.size() != 2 || Kd.size() != 3 || P.size() != 2)
          fail(path + ": sequence " + name + ": camera " + cn + " parameters have the wrong shape");
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) sc.camera.R(a, b) = R[a * 3 + b];
        sc.camera.T = Eigen::Vector3d(T[0], T[1], T[2]);
        for (int a = 0; a < 2; ++a) sc.camera.f[a] = F[a], sc.camera.c[a] = C[a], sc.camera.p[a] = P[a];
        for (int a = 0; a < 3; ++a) sc.camera.k[a] = Kd[a];
        sc.keypoints2d = read<float>(cg, "keypoints2d");
        sc.keypoints3d_cam = read<float>(cg, "keypoints3d_cam");
        s.cameras.push_back(std::move(sc));
      }
    }
    if (with_motion && g.nameExists("motion")) {
      const H5::Group m = g.openGroup("motion");
      const auto names = read_attr_strs(m, "joint_names");
      const auto parents = read<int32_t>(m, "parents");
      const auto offsets = read<double>(m, "offsets");
      const auto q = read<float>(m, "rotations");
      const auto root_t = read<double>(m, "root_translation");
      const auto jt = read<float>(m, "joint_translation");
      const size_t J = names.size();
      if (parents.size() != J || offsets.size() != J * 3 || J == 0 || q.size() % (J * 4) != 0)
        fail(path + ": sequence " + name + ": motion arrays have the wrong shape");
      for (size_t j = 0; j < J; ++j)
        s.skeleton.joints.push_back({names[j], parents[j], Eigen::Vector3d(offsets[j * 3], offsets[j * 3 + 1], offsets[j * 3 + 2])});
      s.skeleton.validate();
      const int MT = int(q.size() / (J * 4));
      s.motion.fps = read_attr_num(m, "fps", s.fps);
      s.motion.resize(MT, int(J));
      if (root_t.size() != size_t(MT) * 3) fail(path + ": sequence " + name + ": motion root_translation has the wrong shape");
      for (size_t i = 0; i < size_t(MT) * J; ++i)
        s.motion.rotation[i] = Eigen::Quaterniond(q[i * 4], q[i * 4 + 1], q[i * 4 + 2], q[i * 4 + 3]).normalized();
      for (int t = 0; t < MT; ++t) s.motion.root_translation[t] = Eigen::Vector3d(root_t[t * 3], root_t[t * 3 + 1], root_t[t * 3 + 2]);
      if (!jt.empty()) {
        if (jt.size() != size_t(MT) * J * 3) fail(path + ": sequence " + name + ": motion joint_translation has the wrong shape");
        s.motion.joint_translation.resize(size_t(MT) * J);
        for (size_t i = 0; i < s.motion.joint_translation.size(); ++i)
          s.motion.joint_translation[i] = Eigen::Vector3d(jt[i * 3], jt[i * 3 + 1], jt[i * 3 + 2]);
      }
      s.has_motion = true;
    }
    return s;
  });
}

}  // namespace stickbot::data
