#include "infer/retarget/retargeter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <time.h>

#include "infer/ik/offline_solver.h"

namespace stickbot::infer {

namespace {

// CPU time of the calling thread: the machine may be shared, and wall-clock latency then
// measures the other processes too.
double thread_cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) * 1e-3;
}

IkSettings settings_from_map(const RetargetMap& map, double fps) {
  IkSettings s;
  s.max_iterations = map.iterations;
  s.temporal_weight = map.temporal_weight;
  s.damping = map.damping;
  s.dt = 1.0 / fps;
  s.base_speed = map.base_speed;
  s.base_turn_rate = map.base_turn_rate;
  s.balance = map.balance;
  s.inscribed_circle = map.inscribed_circle;
  s.balance_margin = map.balance_margin;
  s.balance_weight = map.balance_weight;
  return s;
}

}  // namespace

Eigen::VectorXd map_rest_configuration(const RobotModel& model, const RetargetMap& map) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (const auto& [name, v] : map.posture) q[model.require_joint(name)] = v;
  for (int i = 0; i < model.nq(); ++i)
    if (model.joints[i].bounded) q[i] = std::clamp(q[i], model.joints[i].lower, model.joints[i].upper);
  return q;
}

Retargeter::Retargeter(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& names,
                       const std::vector<std::string>& twist_names, double fps)
    : model_(model),
      map_(map),
      scaler_(model, map, names, map_rest_configuration(model, map)),
      solver_(model, settings_from_map(map, fps)),
      rest_q_(map_rest_configuration(model, map)),
      dt_(1.0 / fps) {
  scaler_.set_twist_names(twist_names);
  for (const MapPosition& p : map.positions) {
    PositionTask t;
    t.name = p.human;
    t.link = p.link_index;
    t.local = p.offset;
    t.weight = p.weight;
    tasks_.positions.push_back(t);
  }
  if (model.floating_base) {
    PositionTask t;
    t.name = "root";
    t.link = map.root_link_index;
    t.local = map.root_offset;
    t.weight = map.root_weight;
    root_task_ = int(tasks_.positions.size());
    tasks_.positions.push_back(t);
  }
  for (const MapDirection& d : map.directions) {
    DirectionTask t;
    t.name = d.name;
    t.link = d.link_index;
    t.local_axis = d.axis;
    t.weight = d.weight;
    tasks_.directions.push_back(t);
  }
  for (const MapContact& c : map.contacts) {
    ContactTask t;
    t.name = c.link;
    t.link = c.link_index;
    t.sole_points = c.sole;
    t.anchors.assign(c.sole.size(), Eigen::Vector3d::Zero());
    tasks_.contacts.push_back(t);
  }
  tasks_.posture = rest_q_;
  tasks_.posture_weight = Eigen::VectorXd::Constant(model.nq(), map.posture_weight);
  tasks_.locked.assign(model.nq(), 0);
  for (const std::string& l : map.locked) tasks_.locked[model.require_joint(l)] = 1;
  pos_targets_.assign(map.positions.size(), Eigen::Vector3d::Zero());
  dir_targets_.assign(map.directions.size(), Eigen::Vector3d::Zero());
  prev_foot_.assign(map.contacts.size(), Eigen::Vector3d::Zero());
  human_down_.assign(map.contacts.size(), 0);
  up_frames_.assign(map.contacts.size(), 0);
  debounce_frames_ = int(std::lround(map.lift_debounce_s * fps));
  foot_ref_z_.assign(map.contacts.size(), 0.0);
  for (size_t c = 0; c < map.contacts.size(); ++c) contact_position_.push_back(contact_position(map, c, [](int) { return true; }));
}

void Retargeter::calibrate(const Eigen::Vector3d* k) {
  scaler_.calibrate(k);
  const auto& ckp = scaler_.contact_keypoints();
  for (size_t c = 0; c < ckp.size(); ++c) {
    double z = std::numeric_limits<double>::infinity();
    for (int kp : ckp[c]) z = std::min(z, scaler_.aligned(k[kp]).z());
    foot_ref_z_[c] = z;
  }
  have_prev_ = false;
  solver_.reset();
  for (ContactTask& c : tasks_.contacts) c.anchored = c.in_contact = false;
  std::fill(up_frames_.begin(), up_frames_.end(), 0);
}

IkState Retargeter::initial_state() const {
  IkState s;
  s.base = scaler_.rest_base();
  s.q = rest_q_;
  return s;
}

Eigen::Vector3d Retargeter::foot_centre(const Eigen::Vector3d* k, size_t c, double& lowest) const {
  const auto& kp = scaler_.contact_keypoints()[c];
  lowest = std::numeric_limits<double>::infinity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i : kp) {
    const Eigen::Vector3d a = scaler_.aligned(k[i]);
    lowest = std::min(lowest, a.z());
    centre += a;
  }
  return centre / double(kp.size());
}

void Retargeter::detect_contacts(const Eigen::Vector3d* k, const Eigen::Vector3d* prev, char* in_contact) const {
  for (size_t c = 0; c < tasks_.contacts.size(); ++c) {
    double z, unused;
    const Eigen::Vector3d centre = foot_centre(k, c, z);
    const double speed = prev ? (centre - foot_centre(prev, c, unused)).head<2>().norm() / dt_ : 0.0;
    in_contact[c] = z - foot_ref_z_[c] < map_.contact_height && speed < map_.contact_speed;
  }
}

IkReport Retargeter::step(const Eigen::Vector3d* k, const double* twists, IkState& state) {
  return step(k, twists, state, nullptr);
}

// A map may split a foot into parts (contacts on the same link: heel and toe), each down when
// its own keypoint is, so a raised heel follows the human. Standing on one foot, though, the
// foot is flat: a part alone is a segment, no polygon for the CoM to be inside of.
void Retargeter::flat_single_support() {
  int down = -1;  // a part of the one foot down, if only one is
  for (size_t c = 0; c < tasks_.contacts.size(); ++c) {
    if (!human_down_[c]) continue;
    if (down >= 0 && !map_.same_foot(c, size_t(down))) return;  // two feet down
    if (down < 0) down = int(c);
  }
  if (down < 0) return;
  for (size_t c = 0; c < tasks_.contacts.size(); ++c)
    if (map_.same_foot(c, size_t(down))) human_down_[c] = 1;
}

IkReport Retargeter::step(const Eigen::Vector3d* k, const double* twists, IkState& state, const double* support) {
  scaler_.targets(k, twists, pos_targets_.data(), dir_targets_.data(), root_target_);
  for (size_t i = 0; i < pos_targets_.size(); ++i) {
    tasks_.positions[i].active = scaler_.position_active(int(i));
    tasks_.positions[i].target = pos_targets_[i];
  }
  if (root_task_ >= 0) tasks_.positions[root_task_].target = root_target_;
  for (size_t i = 0; i < dir_targets_.size(); ++i) {
    tasks_.directions[i].active = scaler_.direction_active(int(i)) && dir_targets_[i].squaredNorm() > 0.5;
    tasks_.directions[i].target = dir_targets_[i];
  }
  // Foot contacts from the human: low (near its standing height) and slow.
  for (size_t c = 0; c < tasks_.contacts.size(); ++c) {
    double z;
    const Eigen::Vector3d centre = foot_centre(k, c, z);
    const double speed = have_prev_ ? (centre - prev_foot_[c]).head<2>().norm() / dt_ : 0.0;
    prev_foot_[c] = centre;
    bool down = z - foot_ref_z_[c] < map_.contact_height && speed < map_.contact_speed;
    // Touchdown: a foot the human puts down is anchored where the human's (scaled) foot is,
    // not where a lagging robot foot happens to be: the robot's sole as it is now, moved
    // horizontally by the foot target's offset (at most touchdown_distance), flat on the floor.
    const int pi = contact_position_[c];
    ContactTask& ct = tasks_.contacts[c];
    // A part of a foot whose other part is held lands where the foot is (the anchors of one foot
    // must stay rigidly consistent).
    bool foot_held = false;
    for (size_t o = 0; o < tasks_.contacts.size(); ++o)
      foot_held |= map_.same_foot(o, c) && tasks_.contacts[o].in_contact && tasks_.contacts[o].anchored;
    if (down && have_prev_ && map_.touchdown_distance > 0 && !ct.anchored && !foot_held && pi >= 0 && tasks_.positions[pi].active) {
      const PositionTask& p = tasks_.positions[pi];
      const Pose& foot = solver_.data().link_pose[p.link];
      Eigen::Vector2d shift = (p.target - foot.act(p.local)).head<2>();
      if (shift.norm() > map_.touchdown_distance) shift *= map_.touchdown_distance / shift.norm();
      for (size_t k = 0; k < ct.sole_points.size(); ++k) {
        ct.anchors[k] = foot.act(ct.sole_points[k]);
        ct.anchors[k].head<2>() += shift;
        ct.anchors[k].z() = tasks_.floor_z;
      }
      ct.anchored = true;
    }
    // Debounce: a robot foot in contact lifts once the human's has been up for longer than
    // lift_debounce_s: the contact rule flickers on noisy mocap feet, and every flicker drops a
    // support (a frame or two of lag at lift-off is the price).
    up_frames_[c] = down ? 0 : up_frames_[c] + 1;
    human_down_[c] = down || (ct.in_contact && up_frames_[c] <= debounce_frames_);
  }
  flat_single_support();
  for (size_t c = 0; c < tasks_.contacts.size(); ++c) {
    tasks_.contacts[c].in_contact = human_down_[c];
    tasks_.contacts[c].support = support ? support[c] : 1.0;
  }
  have_prev_ = true;
  return solver_.solve(tasks_, state);
}

RetargetResult retarget_sequence(const RobotModel& model, const RetargetMap& map, const HumanMotion& input,
                                 const RetargetOptions& options) {
  input.validate();
  const HumanMotion motion = input.resampled(options.fps);
  RetargetMap m = map;
  if (options.balance_override) m.balance = options.balance;
  if (options.calibration_frame < 0 || options.calibration_frame >= motion.frames)
    throw std::invalid_argument("calibration frame " + std::to_string(options.calibration_frame) + " is outside the clip (" +
                                std::to_string(motion.frames) + " frames at " + std::to_string(options.fps) + " fps)");
  Retargeter r(model, m, motion.names, motion.twist_names, options.fps);
  r.calibrate(&motion.at(options.calibration_frame, 0));
  IkState state = r.initial_state();

  RetargetResult out;
  Trajectory& tr = out.trajectory;
  tr.fps = options.fps;
  for (const Joint& j : model.joints) tr.joint_names.push_back(j.name);
  tr.base.resize(motion.frames);
  tr.q.resize(model.nq(), motion.frames);
  RetargetRecord& rec = out.record;
  rec.positions = int(r.tasks().positions.size());
  rec.directions = int(r.tasks().directions.size());
  rec.contacts = int(r.tasks().contacts.size());
  for (const auto& c : r.tasks().contacts) rec.max_sole = std::max(rec.max_sole, int(c.sole_points.size()));
  const size_t T = size_t(motion.frames);
  rec.position_target.resize(T * rec.positions);
  rec.position_active.resize(T * rec.positions);
  rec.direction_target.resize(T * rec.directions);
  rec.in_contact.resize(T * rec.contacts);
  rec.anchors.resize(T * rec.contacts * rec.max_sole);
  rec.root_target.resize(T);
  rec.solve_us.resize(T);
  rec.solve_cpu_us.resize(T);
  rec.com_margin.assign(T, std::numeric_limits<double>::quiet_NaN());
  rec.balance_active.assign(T, 0);

  // Look-ahead: contact flags of the whole clip, and per frame how much each foot in contact
  // still supports (ramping to 0 over the lift_lookahead_s before it lifts).
  const int C = rec.contacts;
  std::vector<double> support(T * C, 1.0);
  if (C && options.lift_lookahead_s > 0) {
    std::vector<char> flags(T * C);
    for (int t = 0; t < motion.frames; ++t)
      r.detect_contacts(&motion.at(t, 0), t ? &motion.at(t - 1, 0) : nullptr, &flags[size_t(t) * C]);
    const double window = options.lift_lookahead_s * options.fps;
    for (int c = 0; c < C; ++c) {
      int lift = motion.frames;  // first frame without contact at or after t (scanning backwards)
      for (int t = motion.frames - 1; t >= 0; --t) {
        if (!flags[size_t(t) * C + c]) lift = t;
        const double ahead = double(lift - t);  // frames of contact left, this one included
        support[size_t(t) * C + c] = lift == motion.frames ? 1.0 : std::clamp((ahead - 1) / window, 0.0, 1.0);
      }
    }
  }

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const bool have_twists = !motion.twist_names.empty();
  for (int t = 0; t < motion.frames; ++t) {
    const auto t0 = clock::now();
    const double c0 = thread_cpu_us();
    const IkReport rep = r.step(&motion.at(t, 0), have_twists ? &motion.twists[size_t(t) * motion.twist_names.size()] : nullptr,
                                state, C ? &support[size_t(t) * C] : nullptr);
    rec.solve_us[t] = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
    rec.solve_cpu_us[t] = thread_cpu_us() - c0;
    tr.base[t] = state.base;
    tr.q.col(t) = state.q;
    const IkTasks& tk = r.tasks();
    for (int i = 0; i < rec.positions; ++i) {
      rec.position_target[t * rec.positions + i] = tk.positions[i].target;
      rec.position_active[t * rec.positions + i] = tk.positions[i].active;
    }
    for (int i = 0; i < rec.directions; ++i)
      rec.direction_target[t * rec.directions + i] = tk.directions[i].active ? tk.directions[i].target : Eigen::Vector3d::Zero();
    bool any_contact = false;
    for (int c = 0; c < rec.contacts; ++c) {
      rec.in_contact[t * rec.contacts + c] = tk.contacts[c].in_contact;
      any_contact |= tk.contacts[c].in_contact;
      for (size_t k = 0; k < tk.contacts[c].anchors.size(); ++k)
        rec.anchors[(t * rec.contacts + c) * rec.max_sole + k] = tk.contacts[c].anchors[k];
    }
    rec.root_target[t] = r.root_target();
    if (any_contact && m.balance) rec.com_margin[t] = rep.com_margin;
    rec.balance_active[t] = rep.balance_active;
  }
  if (options.offline) {
    OfflineSettings os;
    os.iterations = options.offline_iterations;
    os.velocity_weight = options.offline_velocity_weight;
    os.acceleration_weight = options.offline_acceleration_weight;
    os.jerk_weight = options.offline_jerk_weight;
    os.velocity_limit_weight = options.offline_velocity_limit_weight;
    os.dt = 1.0 / options.fps;
    os.posture_weight = m.posture_weight;
    os.balance = m.balance;
    os.balance_margin = m.balance_margin;
    os.balance_weight = m.balance_weight;
    offline_refine(model, r.tasks(), rec, os, tr);
  }
  out.seconds = std::chrono::duration<double>(clock::now() - start).count();
  return out;
}

}  // namespace stickbot::infer
