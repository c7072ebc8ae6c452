#include "infer/render/trajectory_reader.h"

#include <H5Cpp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace stickbot::infer::render {

namespace {

[[noreturn]] void fail(const std::string& msg) { throw std::invalid_argument(msg); }

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// One frame as written: root position, quaternion (x, y, z, w), joints in the file's order.
struct RawFrame {
  double v[7];
  std::vector<double> q;
};

Pose pose_from(const double* v, const std::string& where) {
  Eigen::Quaterniond quat(v[6], v[3], v[4], v[5]);
  if (!(quat.norm() > 1e-9)) fail(where + ": root quaternion is zero");
  quat.normalize();
  Pose p;
  p.R = quat.toRotationMatrix();
  p.p = Eigen::Vector3d(v[0], v[1], v[2]);
  return p;
}

// File joint order -> model q index; every model joint exactly once.
std::vector<int> joint_columns(const std::vector<std::string>& names, const RobotModel& model, const std::string& path) {
  std::vector<int> col;
  std::vector<char> seen(model.nq(), 0);
  for (const auto& n : names) {
    const int j = model.joint_index(n);
    if (j < 0) fail(path + ": joint '" + n + "' is not a joint of " + model.name);
    if (seen[j]) fail(path + ": joint '" + n + "' appears twice");
    seen[j] = 1;
    col.push_back(j);
  }
  for (int j = 0; j < model.nq(); ++j)
    if (!seen[j]) fail(path + ": no column for joint '" + model.joints[j].name + "' of " + model.name);
  return col;
}

Trajectory assemble(const std::vector<RawFrame>& rows, const std::vector<int>& col, const RobotModel& model, double fps,
                    const std::string& path) {
  if (rows.empty()) fail(path + ": no frames");
  if (!(fps > 0) || !std::isfinite(fps)) fail(path + ": frame rate must be positive");
  Trajectory tr;
  tr.fps = fps;
  for (const auto& j : model.joints) tr.joint_names.push_back(j.name);
  tr.q.resize(model.nq(), int(rows.size()));
  for (size_t t = 0; t < rows.size(); ++t) {
    const std::string where = path + ": frame " + std::to_string(t);
    for (double v : rows[t].v)
      if (!std::isfinite(v)) fail(where + ": root pose is not finite");
    for (double v : rows[t].q)
      if (!std::isfinite(v)) fail(where + ": joint value is not finite");
    tr.base.push_back(pose_from(rows[t].v, where));
    for (size_t i = 0; i < col.size(); ++i) tr.q(col[i], int(t)) = rows[t].q[i];
  }
  return tr;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream s(line);
  while (std::getline(s, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

Trajectory read_csv(const std::string& path, const RobotModel& model, double unitree_fps) {
  std::ifstream f(path);
  if (!f) fail(path + ": cannot open");
  std::string line;
  std::vector<std::string> header;
  std::vector<RawFrame> rows;
  std::vector<double> times;
  std::vector<int> col;
  int line_no = 0;
  size_t expected = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line);
    double first = 0;
    if (header.empty() && rows.empty() && !parse_number(cells[0], first)) {
      header = cells;
      static const char* root[] = {"time", "x", "y", "z", "qx", "qy", "qz", "qw"};
      for (int i = 0; i < 8; ++i)
        if (int(cells.size()) <= i || cells[i] != root[i])
          fail(path + ":1: expected a header starting time,x,y,z,qx,qy,qz,qw (a stickbot csv trajectory)");
      col = joint_columns({cells.begin() + 8, cells.end()}, model, path);
      expected = cells.size();
      continue;
    }
    if (header.empty() && rows.empty()) {  // unitree-csv: no header, joints in q order
      expected = 7 + size_t(model.nq());
      for (int j = 0; j < model.nq(); ++j) col.push_back(j);
    }
    if (cells.size() != expected)
      fail(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(expected) + " numbers, got " +
           std::to_string(cells.size()) + (header.empty() ? " (unitree-csv: x,y,z,qx,qy,qz,qw + " +
                                                                std::to_string(model.nq()) + " joints of " + model.name + ")"
                                                          : ""));
    std::vector<double> v(cells.size());
    for (size_t i = 0; i < cells.size(); ++i)
      if (!parse_number(cells[i], v[i])) fail(path + ":" + std::to_string(line_no) + ": '" + cells[i] + "' is not a number");
    const size_t off = header.empty() ? 0 : 1;
    if (!header.empty()) times.push_back(v[0]);
    RawFrame r;
    std::copy(v.begin() + off, v.begin() + off + 7, r.v);
    r.q.assign(v.begin() + off + 7, v.end());
    rows.push_back(std::move(r));
  }
  if (rows.empty()) fail(path + ": no frames");
  double fps = unitree_fps;
  if (times.size() >= 2) {
    const double dt = (times.back() - times.front()) / double(times.size() - 1);
    if (!(dt > 0)) fail(path + ": the time column does not increase");
    fps = 1.0 / dt;
  }
  return assemble(rows, col, model, fps, path);
}

Trajectory read_json(const std::string& path, const RobotModel& model) {
  std::ifstream f(path);
  if (!f) fail(path + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    fail(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  for (const char* key : {"fps", "joint_names", "root_pos", "root_quat_xyzw", "joint_pos"})
    if (!j.is_object() || !j.contains(key))
      fail(path + ": missing '" + key + "' (expected a stickbot json trajectory)");
  try {
    const auto names = j["joint_names"].get<std::vector<std::string>>();
    const std::vector<int> col = joint_columns(names, model, path);
    const auto pos = j["root_pos"].get<std::vector<std::vector<double>>>();
    const auto quat = j["root_quat_xyzw"].get<std::vector<std::vector<double>>>();
    const auto q = j["joint_pos"].get<std::vector<std::vector<double>>>();
    if (pos.size() != q.size() || quat.size() != q.size())
      fail(path + ": root_pos, root_quat_xyzw and joint_pos must have one row per frame");
    std::vector<RawFrame> rows(q.size());
    for (size_t t = 0; t < q.size(); ++t) {
      if (pos[t].size() != 3 || quat[t].size() != 4 || q[t].size() != names.size())
        fail(path + ": frame " + std::to_string(t) + ": expected 3 root, 4 quaternion and " + std::to_string(names.size()) +
             " joint values");
      for (int k = 0; k < 3; ++k) rows[t].v[k] = pos[t][k];
      for (int k = 0; k < 4; ++k) rows[t].v[3 + k] = quat[t][k];
      rows[t].q = q[t];
    }
    return assemble(rows, col, model, j["fps"].get<double>(), path);
  } catch (const nlohmann::json::exception& e) {
    fail(path + ": " + std::string(e.what()));
  }
}

std::vector<double> read_matrix(H5::H5File& f, const char* name, size_t cols, size_t& rows, const std::string& path) {
  H5::DataSet d = f.openDataSet(name);
  H5::DataSpace s = d.getSpace();
  hsize_t dims[2] = {0, 0};
  if (s.getSimpleExtentNdims() != 2) fail(path + ": dataset " + name + " must be 2-dimensional");
  s.getSimpleExtentDims(dims);
  if (dims[1] != cols) fail(path + ": dataset " + name + " must have " + std::to_string(cols) + " columns");
  rows = dims[0];
  std::vector<double> v(dims[0] * dims[1]);
  if (!v.empty()) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

Trajectory read_h5(const std::string& path, const RobotModel& model) {
  H5::Exception::dontPrint();
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::DataSet nd = f.openDataSet("joint_names");
    hsize_t n = 0;
    nd.getSpace().getSimpleExtentDims(&n);
    std::vector<std::string> names(n);
    {
      H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
      std::vector<char*> raw(n, nullptr);
      if (n) nd.read(raw.data(), st);
      for (hsize_t i = 0; i < n; ++i) names[i] = raw[i] ? raw[i] : "";
      if (n) H5Dvlen_reclaim(st.getId(), nd.getSpace().getId(), H5P_DEFAULT, raw.data());
    }
    const std::vector<int> col = joint_columns(names, model, path);
    size_t T = 0, T2 = 0, T3 = 0;
    const std::vector<double> q = read_matrix(f, "joint_pos", names.size(), T, path);
    const std::vector<double> rp = read_matrix(f, "root_pos", 3, T2, path);
    const std::vector<double> rq = read_matrix(f, "root_quat_xyzw", 4, T3, path);
    if (T2 != T || T3 != T) fail(path + ": root_pos, root_quat_xyzw and joint_pos must have one row per frame");
    double fps = 0;
    f.openAttribute("fps").read(H5::PredType::NATIVE_DOUBLE, &fps);
    std::vector<RawFrame> rows(T);
    for (size_t t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) rows[t].v[k] = rp[t * 3 + k];
      for (int k = 0; k < 4; ++k) rows[t].v[3 + k] = rq[t * 4 + k];
      rows[t].q.assign(q.begin() + t * names.size(), q.begin() + (t + 1) * names.size());
    }
    return assemble(rows, col, model, fps, path);
  } catch (const H5::Exception& e) {
    fail(path + ": not a stickbot h5 trajectory (" + e.getDetailMsg() + ")");
  }
}

}  // namespace

bool is_trajectory_h5(const std::string& path) {
  H5::Exception::dontPrint();
  try {
    if (H5::H5File::isHdf5(path.c_str()) <= 0) return false;
    H5::H5File f(path, H5F_ACC_RDONLY);
    return f.nameExists("joint_pos");
  } catch (const H5::Exception&) {
    return false;
  }
}

Trajectory read_trajectory(const std::string& path, const RobotModel& model, double unitree_fps) {
  if (!std::filesystem::is_regular_file(path)) fail(path + ": no such file");
  const std::string ext = lower_extension(path);
  if (ext == ".csv") return read_csv(path, model, unitree_fps);
  if (ext == ".json") return read_json(path, model);
  if (ext == ".h5" || ext == ".hdf5") return read_h5(path, model);
  fail(path + ": unknown trajectory type (expected .csv, .json or .h5 from stickbot retarget)");
}

}  // namespace stickbot::infer::render
