#include "infer/runtime/pipeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickbot::infer {

namespace {

int up_index(const std::string& up) {
  if (up == "x") return 0;
  if (up == "y") return 1;
  if (up == "z") return 2;
  throw std::invalid_argument("--up '" + up + "': expected x, y or z");
}

FilterSettings twist_filter(FilterSettings s) {
  s.kalman_measurement *= 5;  // ~0.1 rad: predicted twists are noisier than keypoints
  s.gate_speed = 0;
  return s;
}

double require_fps(double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("--fps must be a positive number");
  return fps;
}

}  // namespace

const char* command_status_name(CommandStatus s) {
  switch (s) {
    case CommandStatus::Tracking: return "tracking";
    case CommandStatus::Holding: return "holding";
    case CommandStatus::Frozen: return "frozen";
    case CommandStatus::Hold: return "hold";
    case CommandStatus::Timeout: return "timeout";
  }
  return "?";
}

Pipeline::Pipeline(const RobotModel& model, const RetargetMap& map, const PipelineOptions& o)
    : model_(model),
      map_(map),
      options_(o),
      set_(data::load_keypoint_set(o.keypoints)),
      points_(set_.size(), 3, 1.0 / require_fps(o.fps), o.filter, o.hold_frames),
      twists_(data::kLimbs, 1, 1.0 / o.fps, twist_filter(o.filter), o.hold_frames, true),
      safety_(model, o.safety, 1.0 / o.fps),
      dt_(1.0 / o.fps) {
  if (o.dims != 2 && o.dims != 3) throw std::invalid_argument("--dims must be 2 or 3");
  if (o.hold_frames < 0) throw std::invalid_argument("--hold-frames must be >= 0");
  up_ = up_index(o.up);
  map_.bind(model);
  const int K = set_.size();
  if (o.dims == 2) {
    if (o.lift_model.empty())
      throw std::invalid_argument("a 2D stream (--dims 2, keypoints2d, OpenPose) needs --lift-model MODEL.h5 to become 3D");
    const CameraPlacement cam = o.camera_file.empty() ? upright_camera() : camera_from_file(o.camera_file, o.camera_index, o.camera_up);
    camera_ = cam.description;
    lift_ = std::make_unique<LiftStage>(o.lift_model, set_, cam, FrameNetworkOptions{o.carry_state, o.half_weights});
  } else if (!o.lift_model.empty()) {
    throw std::invalid_argument("--lift-model lifts 2D keypoints: declare a 2D stream with --dims 2");
  }
  if (!o.rot_model.empty()) {
    rot_ = std::make_unique<RotStage>(o.rot_model, set_, FrameNetworkOptions{o.carry_state, o.half_weights});
    if (rot_->input_dims() == 2 && o.dims != 2)
      throw std::invalid_argument(o.rot_model + ": a rot2d model needs a 2D stream (--dims 2)");
  }
  layout_ = canonical_layout(set_, set_.names());
  if (rot_) {  // the model's twists drive the palms: the keypoints' thumbs must not override them
    for (size_t i = layout_.names.size(); i-- > 0;)
      if (layout_.names[i] == "l_thumb" || layout_.names[i] == "r_thumb") {
        layout_.names.erase(layout_.names.begin() + long(i));
        layout_.column.erase(layout_.column.begin() + long(i));
        layout_.column2.erase(layout_.column2.begin() + long(i));
      }
  }
  const std::vector<std::string> twist_names = rot_ ? rot_->twist_names() : std::vector<std::string>();
  retargeter_ = std::make_unique<Retargeter>(model_, map_, layout_.names, twist_names, o.fps);
  limbs_ = std::make_unique<LimbGroups>(model_, map_, layout_.names);
  for (const Joint& j : model.joints) joint_names_.push_back(j.name);

  world_.assign(size_t(K) * 3, NAN);
  last2d_.assign(size_t(K) * 2, NAN);
  last3d_.assign(size_t(K) * 3, NAN);
  est_.assign(size_t(K) * 3, NAN);
  twist_raw_.assign(data::kLimbs, 0.0);
  twist_est_.assign(data::kLimbs, 0.0);
  valid_.assign(size_t(K), 0);
  valid3d_.assign(size_t(K), 0);
  seen2d_.assign(size_t(K), 0);
  seen3d_.assign(size_t(K), 0);
  twist_ok_.assign(data::kLimbs, 0);
  lost_.assign(layout_.names.size(), 0);
  frozen_.assign(size_t(model.nq()), 0);
  est_points_.assign(size_t(K), Eigen::Vector3d::Zero());
  canon_.assign(layout_.names.size(), Eigen::Vector3d::Zero());
  state_ = retargeter_->initial_state();
  command_.state = state_;
  previous_ = state_;
  if (!(o.lookahead_s >= 0) || !std::isfinite(o.lookahead_s)) throw std::invalid_argument("--lookahead must be >= 0 seconds");
  if (o.lookahead_s > 0) {
    window_ = o.lookahead_s * o.fps;
    lookahead_ = int(std::ceil(window_ - 1e-9));
    const size_t C = retargeter_->tasks().contacts.size();
    ring_.resize(size_t(lookahead_) + 1);
    for (Pending& e : ring_) {
      e.canon.assign(layout_.names.size(), Eigen::Vector3d::Zero());
      e.twists.assign(data::kLimbs, 0.0);
      e.frozen.assign(size_t(model.nq()), 0);
      e.contact.assign(C, 1);
    }
    support_.assign(C, 1.0);
    prev_canon_.assign(layout_.names.size(), Eigen::Vector3d::Zero());
  }
}

void Pipeline::prefetch_models() const {
  if (lift_) lift_->prefetch();
  if (rot_) rot_->prefetch();
}

std::string Pipeline::describe() const {
  std::string s = set_.name + " " + std::to_string(options_.dims) + "D at " + std::to_string(int(std::lround(options_.fps))) +
                  " Hz";
  if (lookahead_) s += " (look-ahead " + std::to_string(lookahead_) + " frames)";
  if (lift_) s += " -> lift " + options_.lift_model + " (" + camera_ + ")";
  if (rot_) s += " -> twists " + options_.rot_model;
  s += std::string(" -> filter ") + filter_kind_name(options_.filter.kind) + " -> IK " + model_.name + " (" +
       std::to_string(model_.nq()) + " joints) -> safety";
  return s;
}

bool Pipeline::keypoint_valid(const InputFrame& f, int k) const {
  const double c = f.confidence[size_t(k)];
  if (!(c >= options_.min_confidence)) return false;
  const double bound = f.dims == 2 ? options_.max_abs_2d : options_.max_abs_3d;
  for (int d = 0; d < f.dims; ++d) {
    const double v = f.values[size_t(k) * 3 + d];
    if (!(std::abs(v) <= bound)) return false;  // NaN fails too
  }
  return true;
}

void Pipeline::run_models() {
  const int K = set_.size();
  bool all2d = true, all3d = true;
  for (int k = 0; k < K; ++k) all2d &= seen2d_[size_t(k)] != 0;
  if (lift_) {
    bool ok = all2d && lift_->run(last2d_.data(), world_.data());
    if (all2d && !ok) ++counters_.model_failures;
    for (int k = 0; k < K; ++k) valid3d_[size_t(k)] = ok && valid_[size_t(k)];
  }
  for (int k = 0; k < K; ++k)
    if (valid3d_[size_t(k)]) {
      for (int d = 0; d < 3; ++d) last3d_[size_t(k) * 3 + d] = world_[size_t(k) * 3 + d];
      seen3d_[size_t(k)] = 1;
    }
  for (int k = 0; k < K; ++k) all3d &= seen3d_[size_t(k)] != 0;
  if (!rot_) return;
  const bool ready = rot_->input_dims() == 3 ? all3d : all2d;
  bool ok = ready && rot_->run(rot_->input_dims() == 3 ? last3d_.data() : last2d_.data(), twist_raw_.data());
  if (ready && !ok) ++counters_.model_failures;
  for (int l = 0; l < data::kLimbs; ++l) twist_ok_[size_t(l)] = ok;
  twists_.update(twist_raw_.data(), twist_ok_.data(), twist_est_.data());
}

const Command* Pipeline::process(const InputFrame& f) {
  ++counters_.frames_in;
  const int K = set_.size();
  if (f.dims != 0 && f.dims != options_.dims) {
    counters_.reject(f.dims == 2 ? "2D keypoints in a stream declared 3D (--dims 3)" : "3D keypoints in a stream declared 2D (--dims 2)");
    return nullptr;
  }
  if (f.count != 0 && f.count != K) {
    counters_.reject(f.count < K ? "too few keypoints for the declared set" : "too many keypoints for the declared set");
    return nullptr;
  }
  const double t = std::isfinite(f.t) ? f.t : (std::isfinite(last_t_) ? last_t_ + dt_ : 0.0);
  last_t_ = t;

  // validate; world_ gets this frame's 3D points (3D stream) — the lift writes them otherwise
  int invalid = 0;
  for (int k = 0; k < K; ++k) {
    const bool ok = f.count == K && keypoint_valid(f, k);
    valid_[size_t(k)] = ok;
    invalid += !ok;
    if (!ok) continue;
    const double* v = &f.values[size_t(k) * 3];
    if (options_.dims == 2) {
      last2d_[size_t(k) * 2] = v[0];
      last2d_[size_t(k) * 2 + 1] = v[1];
      seen2d_[size_t(k)] = 1;
    } else {
      // the stream's axes -> z up (cyclic, as infer/retarget/human_from_clip.h)
      const double x = v[0], y = v[1], z = v[2];
      double* w = &world_[size_t(k) * 3];
      if (up_ == 1) w[0] = z, w[1] = x, w[2] = y;
      else if (up_ == 0) w[0] = y, w[1] = z, w[2] = x;
      else w[0] = x, w[1] = y, w[2] = z;
    }
  }
  if (f.count == 0) ++counters_.frames_empty;
  else counters_.keypoints_invalid += invalid;
  if (options_.dims == 3) valid3d_ = valid_;  // same size: no allocation
  run_models();
  counters_.keypoints_gated += points_.update(world_.data(), valid3d_.data(), est_.data());

  // canonical keypoints for the retargeter, and which are lost
  int held = 0;
  for (int k = 0; k < K; ++k) {
    est_points_[size_t(k)] = Eigen::Vector3d(est_[size_t(k) * 3], est_[size_t(k) * 3 + 1], est_[size_t(k) * 3 + 2]);
    held += points_.age(k) > 0 && !points_.lost(k);
  }
  counters_.keypoints_held += held;
  bool any_lost = false, all_fresh = true;
  for (size_t i = 0; i < layout_.names.size(); ++i) {
    canon_[i] = layout_.point(est_points_.data(), i);
    const int a = layout_.column[i], b = layout_.column2[i];
    lost_[i] = points_.lost(a) || points_.lost(b);
    any_lost |= lost_[i] != 0;
    all_fresh &= points_.age(a) == 0 && points_.age(b) == 0;
  }
  if (!calibrated_) {
    if (!all_fresh) {
      ++counters_.frames_waiting;
      return nullptr;
    }
    retargeter_->calibrate(canon_.data());
    state_ = retargeter_->initial_state();
    safety_.restart();
    calibrated_ = true;
  }
  const bool whole = any_lost && limbs_->freeze(lost_.data(), frozen_.data());
  if (!any_lost)
    for (uint8_t& z : frozen_) z = 0;
  const double* twists = rot_ ? twist_est_.data() : nullptr;
  if (lookahead_ == 0) {
    if (whole) return hold(t, CommandStatus::Hold);
    return step_frame(t, canon_.data(), twists, frozen_.data(), held, nullptr);
  }
  // look-ahead: this frame joins the delay line; the frame lookahead_ frames older leaves it
  Pending& e = ring_[(head_ + pending_) % ring_.size()];
  e.t = t;
  e.hold = whole;
  e.held = held;
  e.canon = canon_;  // same sizes: no allocation
  if (twists) e.twists = twist_est_;
  e.frozen = frozen_;
  if (whole) {  // no usable keypoints: the feet keep the contact state they had
    const Pending& before = ring_[(head_ + pending_ + ring_.size() - 1) % ring_.size()];
    for (size_t c = 0; c < e.contact.size(); ++c) e.contact[c] = pending_ ? before.contact[c] : 1;
  } else {
    retargeter_->detect_contacts(canon_.data(), have_prev_canon_ ? prev_canon_.data() : nullptr, e.contact.data());
    prev_canon_ = canon_;
    have_prev_canon_ = true;
  }
  ++pending_;
  if (pending_ <= size_t(lookahead_)) return nullptr;
  return pop_pending();
}

const Command* Pipeline::drain() { return pending_ ? pop_pending() : nullptr; }

const Command* Pipeline::pop_pending() {
  const Pending& e = ring_[head_];
  // support of each foot in contact, as retarget_sequence computes it with the whole clip: the
  // frames of contact it has left (this one included), ramping to 0 over the look-ahead window;
  // a lift beyond the delay line (or none before the stream ends) leaves it at 1
  for (size_t c = 0; c < support_.size(); ++c) {
    support_[c] = 1.0;
    for (size_t i = 0; i < pending_; ++i)
      if (!ring_[(head_ + i) % ring_.size()].contact[c]) {
        support_[c] = std::clamp((double(i) - 1) / window_, 0.0, 1.0);
        break;
      }
  }
  head_ = (head_ + 1) % ring_.size();
  --pending_;  // e stays intact until the next frame is pushed
  if (e.hold) return hold(e.t, CommandStatus::Hold);
  return step_frame(e.t, e.canon.data(), rot_ ? e.twists.data() : nullptr, e.frozen.data(), e.held,
                    support_.empty() ? nullptr : support_.data());
}

const Command* Pipeline::step_frame(double t, const Eigen::Vector3d* canon, const double* twists, const uint8_t* frozen_joints,
                                    int held, const double* support) {
  if (support) retargeter_->step(canon, twists, state_, support);
  else retargeter_->step(canon, twists, state_);
  const double error = tracking_error();
  int frozen = 0;
  if (safety_.started())
    for (int j = 0; j < model_.nq(); ++j)
      if (frozen_joints[j]) {
        state_.q[j] = safety_.last().q[j];  // a frozen limb keeps its last command
        ++frozen;
      }
  const CommandStatus status = frozen ? CommandStatus::Frozen : held ? CommandStatus::Holding : CommandStatus::Tracking;
  return finish(t, status, held, frozen, error);
}

double Pipeline::tracking_error() const {
  const IkTasks& tasks = retargeter_->tasks();
  RobotData& d = retargeter_->solver().data();  // FK of the IK's solution
  double sum = 0;
  int n = 0;
  for (const PositionTask& p : tasks.positions) {
    if (!p.active || p.weight <= 0) continue;
    sum += (d.link_pose[size_t(p.link)].act(p.local) - p.target).norm();
    ++n;
  }
  return n ? sum / n : 0.0;
}

const Command* Pipeline::hold(double t, CommandStatus status) {
  if (!calibrated_ || !safety_.started()) return nullptr;
  state_.base = safety_.last().base;
  state_.q = safety_.last().q;
  return finish(t, status, 0, model_.nq(), NAN);
}

void Pipeline::input_silence() {
  have_prev_canon_ = false;
  points_.reset();
  twists_.reset();
  if (lift_) lift_->reset();
  if (rot_) rot_->reset();
}

void Pipeline::check(bool had_previous, const IkState& prev, const IkState& now) {
  for (int j = 0; j < model_.nq(); ++j) {
    const double q = now.q[j];
    if (!(q >= safety_.lower()[j] - 1e-9 && q <= safety_.upper()[j] + 1e-9)) ++counters_.limit_violations;
    if (had_previous && !(std::abs(q - prev.q[j]) <= safety_.step_limit(j) + 1e-9)) ++counters_.velocity_violations;
  }
}

const Command* Pipeline::finish(double t, CommandStatus status, int held, int frozen, double error) {
  const bool had_previous = safety_.started();
  previous_.base = safety_.last().base;  // same sizes: no allocation
  previous_.q = safety_.last().q;
  const int clamped = safety_.apply(state_, command_.state);
  check(had_previous, previous_, command_.state);  // independent of the layer's own logic
  state_.base = command_.state.base;  // the command is the next warm start
  state_.q = command_.state.q;
  command_.t = t;
  command_.index = emitted_++;
  command_.status = status;
  command_.keypoints_held = held;
  command_.joints_frozen = frozen;
  command_.clamped = clamped;
  command_.tracking_error = error;
  ++counters_.frames_out;
  if (clamped) ++counters_.safety_clamped;
  if (status == CommandStatus::Hold || status == CommandStatus::Timeout) ++counters_.frames_held;
  if (status == CommandStatus::Frozen) ++counters_.frames_frozen;
  if (std::isfinite(error)) {
    counters_.tracking_error_sum += error;
    ++counters_.tracking_frames;
    counters_.tracking_error_max = std::max(counters_.tracking_error_max, error);
  }
  return &command_;
}

}  // namespace stickbot::infer
