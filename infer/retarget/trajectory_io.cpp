#include "infer/retarget/trajectory_io.h"

#include <H5Cpp.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "data/atomic_file.h"

namespace stickbot::infer {

namespace {

Eigen::Vector4d quat_xyzw(const Pose& p) {
  Eigen::Quaterniond q(p.R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;  // one hemisphere, so consecutive rows do not flip sign
  return {q.x(), q.y(), q.z(), q.w()};
}

void append(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v == 0 ? 0.0 : v);
  s += buf;
}

}  // namespace

TrajectoryFormat parse_trajectory_format(const std::string& s) {
  if (s == "unitree-csv") return TrajectoryFormat::UnitreeCsv;
  if (s == "csv") return TrajectoryFormat::Csv;
  if (s == "json") return TrajectoryFormat::Json;
  if (s == "h5") return TrajectoryFormat::H5;
  throw std::invalid_argument("trajectory format '" + s + "': expected unitree-csv, csv, json or h5");
}

std::string trajectory_text(const Trajectory& tr, TrajectoryFormat format) {
  const int T = tr.frames(), N = int(tr.q.rows());
  if (format == TrajectoryFormat::Json) {
    nlohmann::json j;
    j["fps"] = tr.fps;
    j["joint_names"] = tr.joint_names;
    j["root_pos"] = nlohmann::json::array();
    j["root_quat_xyzw"] = nlohmann::json::array();
    j["joint_pos"] = nlohmann::json::array();
    for (int t = 0; t < T; ++t) {
      const Eigen::Vector4d q = quat_xyzw(tr.base[t]);
      j["root_pos"].push_back({tr.base[t].p.x(), tr.base[t].p.y(), tr.base[t].p.z()});
      j["root_quat_xyzw"].push_back({q[0], q[1], q[2], q[3]});
      std::vector<double> row(N);
      for (int i = 0; i < N; ++i) row[i] = tr.q(i, t);
      j["joint_pos"].push_back(row);
    }
    return j.dump() + "\n";
  }
  std::string s;
  const bool header = format == TrajectoryFormat::Csv;
  if (header) {
    s += "time,x,y,z,qx,qy,qz,qw";
    for (const auto& n : tr.joint_names) s += "," + n;
    s += "\n";
  }
  for (int t = 0; t < T; ++t) {
    if (header) {
      append(s, t / tr.fps);
      s += ",";
    }
    const Eigen::Vector4d q = quat_xyzw(tr.base[t]);
    for (int k = 0; k < 3; ++k) append(s, tr.base[t].p[k]), s += ",";
    for (int k = 0; k < 4; ++k) append(s, q[k]), s += ",";
    for (int i = 0; i < N; ++i) {
      append(s, tr.q(i, t));
      s += i + 1 < N ? "," : "\n";
    }
  }
  return s;
}

void write_trajectory(const std::string& path, const Trajectory& tr, TrajectoryFormat format) {
  if (format != TrajectoryFormat::H5) {
    data::write_file_atomic(path, trajectory_text(tr, format));
    return;
  }
  const int T = tr.frames(), N = int(tr.q.rows());
  data::AtomicPath out(path);
  try {
    H5::H5File f(out.temp(), H5F_ACC_TRUNC);
    auto matrix = [&](const char* name, const std::vector<double>& v, int cols) {
      hsize_t dims[2] = {hsize_t(T), hsize_t(cols)};
      H5::DataSet d = f.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims));
      if (!v.empty()) d.write(v.data(), H5::PredType::NATIVE_DOUBLE);
    };
    std::vector<double> jp(size_t(T) * N), rp(size_t(T) * 3), rq(size_t(T) * 4);
    for (int t = 0; t < T; ++t) {
      for (int i = 0; i < N; ++i) jp[size_t(t) * N + i] = tr.q(i, t);
      for (int k = 0; k < 3; ++k) rp[size_t(t) * 3 + k] = tr.base[t].p[k];
      const Eigen::Vector4d q = quat_xyzw(tr.base[t]);
      for (int k = 0; k < 4; ++k) rq[size_t(t) * 4 + k] = q[k];
    }
    matrix("joint_pos", jp, N);
    matrix("root_pos", rp, 3);
    matrix("root_quat_xyzw", rq, 4);
    H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
    hsize_t n = hsize_t(N);
    H5::DataSet names = f.createDataSet("joint_names", st, H5::DataSpace(1, &n));
    std::vector<const char*> cn;
    for (const auto& s : tr.joint_names) cn.push_back(s.c_str());
    if (!cn.empty()) names.write(cn.data(), st);
    H5::Attribute a = f.createAttribute("fps", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
    a.write(H5::PredType::NATIVE_DOUBLE, &tr.fps);
    f.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path + ": cannot write HDF5 trajectory: " + e.getDetailMsg());
  }
  out.commit();
}

}  // namespace stickbot::infer
