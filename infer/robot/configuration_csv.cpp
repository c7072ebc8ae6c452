#include "infer/robot/configuration_csv.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stickbot::infer {

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ',')) {
    while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
    while (!t.empty() && t.front() == ' ') t.erase(t.begin());
    out.push_back(t);
  }
  return out;
}

}  // namespace

std::vector<ConfigurationRow> read_configuration_csv(const std::string& path, const RobotModel& model,
                                                     std::vector<std::string>* ignored) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open configuration CSV");
  std::string line;
  if (!std::getline(f, line)) throw std::invalid_argument(path + ":1: expected a header naming joints");
  const std::vector<std::string> names = split(line);
  // column -> target: >= 0 joint index, -1..-7 root x,y,z,qx,qy,qz,qw, -100 ignored
  const char* root[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  std::vector<int> col(names.size(), -100);
  bool has_quat = false;
  for (size_t c = 0; c < names.size(); ++c) {
    const int j = model.joint_index(names[c]);
    if (j >= 0) {
      col[c] = j;
      continue;
    }
    for (int r = 0; r < 7; ++r)
      if (names[c] == root[r]) col[c] = -1 - r, has_quat |= r >= 3;
    if (col[c] == -100 && names[c] != "time" && ignored) ignored->push_back(names[c]);
  }
  std::vector<ConfigurationRow> rows;
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> v = split(line);
    if (v.size() != names.size())
      throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(names.size()) +
                                  " values (one per header column), got " + std::to_string(v.size()));
    ConfigurationRow r;
    r.q = Eigen::VectorXd::Zero(model.nq());
    double rv[7] = {0, 0, 0, 0, 0, 0, 1};
    for (size_t c = 0; c < v.size(); ++c) {
      char* end = nullptr;
      const double x = std::strtod(v[c].c_str(), &end);
      if (v[c].empty() || *end != '\0' || !std::isfinite(x))
        throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": column '" + names[c] +
                                    "': expected a finite number, got '" + v[c] + "'");
      if (col[c] >= 0) r.q[col[c]] = x;
      else if (col[c] > -100) rv[-1 - col[c]] = x;
    }
    r.base.p = Eigen::Vector3d(rv[0], rv[1], rv[2]);
    if (has_quat) {
      Eigen::Quaterniond q(rv[6], rv[3], rv[4], rv[5]);
      if (q.norm() < 1e-9)
        throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": root quaternion qx,qy,qz,qw is zero");
      r.base.R = q.normalized().toRotationMatrix();
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace stickbot::infer
