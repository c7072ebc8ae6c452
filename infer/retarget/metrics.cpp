#include "infer/retarget/metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "infer/ik/support_polygon.h"
#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"

namespace stickbot::infer {

namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = p * double(v.size() - 1);
  const size_t a = size_t(std::floor(pos)), b = std::min(a + 1, v.size() - 1);
  return v[a] + (pos - double(a)) * (v[b] - v[a]);
}

}  // namespace

nlohmann::json compute_metrics(const RobotModel& m, const IkTasks& tasks, const RetargetRecord& rec,
                               const Trajectory& tr, double solve_seconds) {
  const int T = tr.frames();
  RobotData d(m);
  std::vector<double> all, hand, seg, slide, margins;
  std::map<std::string, std::vector<double>> per;
  bool have_hand = false;
  for (const auto& p : tasks.positions) have_hand |= p.name == "l_hand" || p.name == "r_hand";
  int support_frames = 0, inside = 0;
  SupportPolygon poly;
  for (int t = 0; t < T; ++t) {
    forward_kinematics(m, d, tr.base[t], tr.q.col(t));
    for (int i = 0; i < rec.positions; ++i) {
      if (!rec.position_active[size_t(t) * rec.positions + i]) continue;
      const PositionTask& p = tasks.positions[i];
      if (p.name == "root") continue;  // the floating base target is not a keypoint
      const double e = (d.link_pose[p.link].act(p.local) - rec.position_target[size_t(t) * rec.positions + i]).norm();
      all.push_back(e);
      per[p.name].push_back(e);
      const bool is_hand = have_hand ? (p.name == "l_hand" || p.name == "r_hand") : (p.name == "l_wrist" || p.name == "r_wrist");
      if (is_hand) hand.push_back(e);
    }
    for (int i = 0; i < rec.directions; ++i) {
      const Eigen::Vector3d target = rec.direction_target[size_t(t) * rec.directions + i];
      if (target.squaredNorm() < 0.5) continue;
      const DirectionTask& dt = tasks.directions[i];
      const Eigen::Vector3d v = d.link_pose[dt.link].R * dt.local_axis;
      seg.push_back(std::atan2(v.cross(target).norm(), v.dot(target)));
    }
    bool any = false;
    poly.clear();
    for (int c = 0; c < rec.contacts; ++c) {
      if (!rec.in_contact[size_t(t) * rec.contacts + c]) continue;
      any = true;
      for (const auto& sp : tasks.contacts[c].sole_points) poly.add(d.link_pose[tasks.contacts[c].link].act(sp).head<2>());
    }
    if (any) {  // a property of the result, whether or not the solver enforced balance
      poly.build();
      center_of_mass(m, d);
      const double mg = poly.margin(d.com.head<2>());
      margins.push_back(mg);
      ++support_frames;
      if (mg >= 0) ++inside;
    }
  }
  // foot sliding: sole displacement between consecutive frames that are both in contact
  if (rec.contacts > 0) {
    RobotData d0(m);
    for (int t = 1; t < T; ++t) {
      forward_kinematics(m, d0, tr.base[t - 1], tr.q.col(t - 1));
      forward_kinematics(m, d, tr.base[t], tr.q.col(t));
      for (int c = 0; c < rec.contacts; ++c) {
        if (!rec.in_contact[size_t(t) * rec.contacts + c] || !rec.in_contact[size_t(t - 1) * rec.contacts + c]) continue;
        const auto& ct = tasks.contacts[c];
        double s = 0;
        for (const auto& sp : ct.sole_points)
          s += (d.link_pose[ct.link].act(sp) - d0.link_pose[ct.link].act(sp)).head<2>().norm();
        slide.push_back(s / double(ct.sole_points.size()));
      }
    }
  }
  // limits, velocities, accelerations, jerks
  long limit_v = 0, vel_v = 0;
  std::vector<double> acc, jerk;
  const double dt = 1.0 / tr.fps;
  for (int i = 0; i < m.nq(); ++i) {
    const Joint& j = m.joints[i];
    for (int t = 0; t < T; ++t) {
      const double q = tr.q(i, t);
      if (j.bounded && (q < j.lower - 1e-9 || q > j.upper + 1e-9)) ++limit_v;
      if (t >= 1 && j.velocity > 0 && std::abs(q - tr.q(i, t - 1)) / dt > j.velocity + 1e-9) ++vel_v;
      if (t >= 2) acc.push_back(std::abs(tr.q(i, t) - 2 * tr.q(i, t - 1) + tr.q(i, t - 2)) / (dt * dt));
      if (t >= 3)
        jerk.push_back(std::abs(tr.q(i, t) - 3 * tr.q(i, t - 1) + 3 * tr.q(i, t - 2) - tr.q(i, t - 3)) / (dt * dt * dt));
    }
  }
  // the floating base's speed, frame to frame: what a robot's own controller would have to follow
  std::vector<double> base_v, base_w;
  if (m.floating_base)
    for (int t = 1; t < T; ++t) {
      base_v.push_back((tr.base[t].p - tr.base[t - 1].p).norm() / dt);
      base_w.push_back(Eigen::AngleAxisd(tr.base[t].R * tr.base[t - 1].R.transpose()).angle() / dt);
    }
  nlohmann::json j;
  j["frames"] = T;
  j["fps"] = tr.fps;
  j["keypoint_err_m_mean"] = mean(all);
  j["keypoint_err_m_p95"] = percentile(all, 0.95);
  j["hand_err_m_mean"] = mean(hand);
  j["segment_err_rad_mean"] = mean(seg);
  nlohmann::json pk = nlohmann::json::object();
  for (const auto& [name, v] : per) pk[name] = mean(v);
  j["per_keypoint_err_m"] = pk;
  std::vector<double> eev;
  for (const auto& [name, v] : per)
    if (name.find("hand") != std::string::npos || name.find("wrist") != std::string::npos ||
        name.find("ankle") != std::string::npos || name.find("toe") != std::string::npos || name == "head")
      eev.insert(eev.end(), v.begin(), v.end());
  j["end_effector_err_m_mean"] = mean(eev);
  j["limit_violations"] = limit_v;
  j["velocity_violations"] = vel_v;
  j["accel_mean"] = mean(acc);
  j["accel_max"] = acc.empty() ? 0.0 : *std::max_element(acc.begin(), acc.end());
  j["jerk_mean"] = mean(jerk);
  j["jerk_max"] = jerk.empty() ? 0.0 : *std::max_element(jerk.begin(), jerk.end());
  j["base_speed_m_s_max"] = base_v.empty() ? 0.0 : *std::max_element(base_v.begin(), base_v.end());
  j["base_speed_m_s_p99"] = percentile(base_v, 0.99);
  j["base_turn_rate_rad_s_max"] = base_w.empty() ? 0.0 : *std::max_element(base_w.begin(), base_w.end());
  j["support_frames"] = support_frames;
  j["com_inside_support_share"] = support_frames ? double(inside) / support_frames : 1.0;
  j["com_margin_m_min"] = margins.empty() ? 0.0 : *std::min_element(margins.begin(), margins.end());
  j["com_margin_m_mean"] = mean(margins);
  j["foot_slide_m_mean"] = mean(slide);
  j["solve_us_p50"] = percentile(rec.solve_us, 0.5);
  j["solve_us_p99"] = percentile(rec.solve_us, 0.99);
  j["solve_cpu_us_p50"] = percentile(rec.solve_cpu_us, 0.5);
  j["solve_cpu_us_p99"] = percentile(rec.solve_cpu_us, 0.99);
  j["frames_per_s"] = solve_seconds > 0 ? T / solve_seconds : 0.0;
  return j;
}

}  // namespace stickbot::infer
