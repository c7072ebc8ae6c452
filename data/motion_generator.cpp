#include "data/motion_generator.h"

#include <cmath>
#include <stdexcept>

#include <filesystem>

#include "data/bvh.h"
#include "data/dataset.h"
#include "data/fk.h"

namespace stickbot::data {

namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180;

// A small deterministic generator (SplitMix64): no std:: distributions, so a seed gives the
// same motion with every standard library.
class Rand {
 public:
  explicit Rand(uint64_t seed) : s_(seed) {}
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  uint64_t next() {
    uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  uint64_t s_;
};

// Slow sway: three sinusoids of random frequency (0.1 - 0.6 Hz) and phase, amplitude `amp`.
struct Sway {
  double f[3], ph[3], a[3];
  Sway(Rand& r, double amp) {
    for (int i = 0; i < 3; ++i) {
      f[i] = r.uniform(0.1, 0.6);
      ph[i] = r.uniform(0, 2 * M_PI);
      a[i] = amp * r.uniform(0.3, 0.6);
    }
  }
  double at(double t) const {
    double v = 0;
    for (int i = 0; i < 3; ++i) v += a[i] * std::sin(2 * M_PI * f[i] * t + ph[i]);
    return v;
  }
};

double bump(double p) { return 0.5 - 0.5 * std::cos(2 * M_PI * p); }  // 0 -> 1 -> 0 over a rep
double ease(double p) { return 0.5 - 0.5 * std::cos(M_PI * std::clamp(p, 0.0, 1.0)); }  // 0 -> 1

// Joint angles of one frame, degrees. Arms: elevation from hanging (0) to overhead (180) in the
// plane `plane` (0 = sideways, 90 = forward); legs: flexion forward, abduction outward.
struct Arm { double elev = 8, plane = 20, twist = 0, elbow = 12, forearm = 0; };
struct Leg { double flex = 0, abd = 3, twist = 0, knee = 2, ankle = 0; };  // ankle: toes up (+) from level
struct Pose {
  double trunk_flex = 0, trunk_side = 0, trunk_axial = 0, neck_flex = 0;
  Arm arm[2];  // 0 = left, 1 = right
  Leg leg[2];
  double forward = 0;  // root displacement along the heading, metres
  double heading = 0;  // degrees
};

// The pose of an exercise at phase p in [0, 1] of repetition `rep` (amp scales the range).
Pose exercise_pose(Exercise e, double p, int rep, double amp) {
  Pose q;
  const double b = bump(p) * amp;
  const int side = rep % 2;  // alternating limb for one-sided exercises
  switch (e) {
    case Exercise::Squat:
      for (int s = 0; s < 2; ++s) {
        q.leg[s].flex = 100 * b;
        q.leg[s].knee = 2 + 118 * b;
        q.leg[s].abd = 3 + 12 * b;
        q.leg[s].twist = -15 * b;  // knees track out over the toes: external hip rotation
        q.arm[s].elev = 8 + 80 * b;
        q.arm[s].plane = 20 + 65 * b;  // arms come forward for balance
        q.arm[s].twist = -25 * b;
        q.arm[s].elbow = 12 + 15 * b;
        q.arm[s].forearm = -40 * b;    // palms down
      }
      q.trunk_flex = 35 * b;
      q.neck_flex = -15 * b;
      break;
    case Exercise::Lunge: {
      Leg& front = q.leg[side];
      Leg& back = q.leg[1 - side];
      front.flex = 85 * b;
      front.knee = 2 + 90 * b;
      front.twist = 8 * b;
      back.flex = -20 * b;
      back.knee = 2 + 80 * b;
      back.ankle = -35 * b;  // heel up
      back.twist = -10 * b;
      q.forward = 0.35 * b;
      for (int s = 0; s < 2; ++s) {  // hands on the hips
        q.arm[s].elev = 30 + 5 * b;
        q.arm[s].plane = -20;
        q.arm[s].elbow = 95;
        q.arm[s].twist = 30;
        q.arm[s].forearm = 50;
      }
      q.trunk_flex = 5 * b;
      break;
    }
    case Exercise::ArmRaise:
      for (int s = 0; s < 2; ++s) {
        q.arm[s].elev = 10 + 150 * b;
        q.arm[s].plane = 15 + 20 * b;
        q.arm[s].twist = 65 * ease(2 * b - 0.6);  // external rotation as the arm passes the shoulder
        q.arm[s].elbow = 8;
        q.arm[s].forearm = 35 * b;                // supination
      }
      q.trunk_flex = -5 * b;
      break;
    case Exercise::Reach: {
      Arm& a = q.arm[side];
      const double up = rep % 4 < 2 ? 1.0 : 0.45;  // high and middle reaches
      a.elev = 15 + 115 * up * b;
      a.plane = 85 - 40 * (rep % 3) * 0.5;
      a.elbow = 95 - 85 * b;                     // the elbow extends into the reach
      a.twist = -20 * b;
      a.forearm = -70 * b;                       // pronation: palm down towards the target
      q.arm[1 - side].elev = 10;
      q.arm[1 - side].elbow = 20;
      q.trunk_flex = 15 * b * (1 - up) + 5 * b;
      q.trunk_axial = (side ? -1 : 1) * 15 * b;
      q.trunk_side = (side ? 1 : -1) * 8 * b;
      break;
    }
    case Exercise::Wave: {
      Arm& a = q.arm[side];
      const double lift = ease(p * 4) * ease((1 - p) * 4);  // raise, wave, lower
      const double w = std::sin(2 * M_PI * 3 * p);          // three waves per rep
      a.elev = 10 + 110 * lift * amp;
      a.plane = 30;
      a.elbow = 12 + 80 * lift;
      a.twist = lift * (20 + 28 * w);    // waving is the humerus rotating...
      a.forearm = lift * (10 + 35 * w);  // ...and the forearm turning with it
      q.arm[1 - side].elev = 8;
      q.trunk_side = (side ? 1 : -1) * 4 * lift;
      break;
    }
    case Exercise::Kick: {
      Leg& k = q.leg[side];
      const double chamber = ease(p * 3), extend = ease((p - 0.35) * 4) * ease((0.85 - p) * 4);
      k.flex = (75 * chamber * (1 - ease((p - 0.7) * 3.3))) * amp;
      k.knee = 2 + 100 * chamber * (1 - extend) * (1 - ease((p - 0.8) * 5));
      k.ankle = -30 * extend;
      k.twist = 12 * extend;
      q.leg[1 - side].knee = 2 + 15 * b;
      q.leg[1 - side].flex = 10 * b;
      for (int s = 0; s < 2; ++s) {  // guard
        q.arm[s].elev = 35;
        q.arm[s].plane = 70;
        q.arm[s].elbow = 115;
        q.arm[s].twist = -10;
        q.arm[s].forearm = 60;
      }
      q.trunk_flex = -10 * b;
      break;
    }
    case Exercise::TrunkRotation: {
      const double r = std::sin(2 * M_PI * p) * amp;
      q.trunk_axial = 45 * r;
      for (int s = 0; s < 2; ++s) {
        q.arm[s].elev = 85;
        q.arm[s].plane = 10;
        q.arm[s].elbow = 10;
        q.arm[s].twist = 10 * r * (s ? -1 : 1);
        q.arm[s].forearm = -20 + 15 * r;
        q.leg[s].twist = (s ? -1 : 1) * 8 * r;
        q.leg[s].knee = 8;
      }
      break;
    }
  }
  return q;
}

// Segment rotation: swing the rest direction onto `dir`, then twist about the rest direction.
Quaterniond segment(const Vector3d& rest, const Vector3d& dir, double twist_deg) {
  return Quaterniond::FromTwoVectors(rest, dir.normalized()) * Quaterniond(AngleAxisd(twist_deg * kDeg, rest.normalized()));
}

struct Ids {
  int root, lowerback, upperback, thorax, lowerneck, upperneck, head;
  int clavicle[2], humerus[2], radius[2], wrist[2], hipjoint[2], femur[2], tibia[2], foot[2], toes_end[2];
};

Ids ids_of(const Skeleton& s) {
  Ids i;
  i.root = s.find("root");
  i.lowerback = s.find("lowerback");
  i.upperback = s.find("upperback");
  i.thorax = s.find("thorax");
  i.lowerneck = s.find("lowerneck");
  i.upperneck = s.find("upperneck");
  i.head = s.find("head");
  for (int k = 0; k < 2; ++k) {
    const std::string p = k == 0 ? "l" : "r";
    i.clavicle[k] = s.find(p + "clavicle");
    i.humerus[k] = s.find(p + "humerus");
    i.radius[k] = s.find(p + "radius");
    i.wrist[k] = s.find(p + "wrist");
    i.hipjoint[k] = s.find(p + "hipjoint");
    i.femur[k] = s.find(p + "femur");
    i.tibia[k] = s.find(p + "tibia");
    i.foot[k] = s.find(p + "foot");
    i.toes_end[k] = s.find(p + "toes_end");
  }
  return i;
}

}  // namespace

std::string exercise_name(Exercise e) {
  switch (e) {
    case Exercise::Squat: return "squat";
    case Exercise::Lunge: return "lunge";
    case Exercise::ArmRaise: return "armRaise";
    case Exercise::Reach: return "reach";
    case Exercise::Wave: return "wave";
    case Exercise::Kick: return "kick";
    case Exercise::TrunkRotation: return "trunkRotation";
  }
  return "unknown";
}

std::vector<Exercise> all_exercises() {
  return {Exercise::Squat, Exercise::Lunge, Exercise::ArmRaise, Exercise::Reach, Exercise::Wave, Exercise::Kick,
          Exercise::TrunkRotation};
}

std::vector<SubjectSpec> default_subjects() {
  return {{"s1", 1.62, 0.96, 1.00, 1.03, 0.94},
          {"s2", 1.75, 1.00, 1.00, 1.00, 1.00},
          {"s3", 1.88, 1.05, 1.04, 0.96, 1.08},
          {"s4", 1.70, 1.02, 0.95, 1.06, 1.03}};
}

Skeleton generated_skeleton(const SubjectSpec& sub) {
  const double h = sub.height / 1.75, L = h * sub.leg, A = h * sub.arm, T = h * sub.torso, S = h * sub.shoulders;
  Skeleton s;
  auto add = [&](const std::string& name, const std::string& parent, Vector3d offset) {
    s.joints.push_back({name, parent.empty() ? -1 : s.find(parent), offset});
  };
  add("root", "", Vector3d::Zero());
  for (int k = 0; k < 2; ++k) {
    const std::string p = k == 0 ? "l" : "r";
    const double x = k == 0 ? 1 : -1;  // +X is the subject's left
    add(p + "hipjoint", "root", Vector3d::Zero());
    add(p + "femur", p + "hipjoint", Vector3d(x * 0.09 * S, -0.07 * T, 0.01));
    add(p + "tibia", p + "femur", Vector3d(0, -0.44 * L, 0));
    add(p + "foot", p + "tibia", Vector3d(0, -0.43 * L, 0));
    add(p + "toes", p + "foot", Vector3d(x * 0.01, -0.06 * h, 0.13 * h));
    add(p + "toes_end", p + "toes", Vector3d(0, 0, 0.05 * h));
  }
  add("lowerback", "root", Vector3d::Zero());
  add("upperback", "lowerback", Vector3d(0, 0.11 * T, 0));
  add("thorax", "upperback", Vector3d(0, 0.11 * T, 0));
  add("lowerneck", "thorax", Vector3d(0, 0.14 * T, -0.01));
  add("upperneck", "lowerneck", Vector3d(0, 0.06 * T, 0.01));
  add("head", "upperneck", Vector3d(0, 0.06 * h, 0.01));
  add("head_end", "head", Vector3d(0, 0.17 * h, 0.02));
  for (int k = 0; k < 2; ++k) {
    const std::string p = k == 0 ? "l" : "r";
    const double x = k == 0 ? 1 : -1;
    add(p + "clavicle", "lowerneck", Vector3d::Zero());
    add(p + "humerus", p + "clavicle", Vector3d(x * 0.17 * S, -0.03 * T, -0.01));
    add(p + "radius", p + "humerus", Vector3d(x * 0.29 * A, 0, 0));
    add(p + "wrist", p + "radius", Vector3d(x * 0.255 * A, 0, 0));
    add(p + "hand", p + "wrist", Vector3d(x * 0.02 * A, 0, 0));
    add(p + "fingers", p + "hand", Vector3d(x * 0.07 * A, 0, 0));
    add(p + "fingers_end", p + "fingers", Vector3d(x * 0.06 * A, 0, 0));
    add(p + "thumb", p + "wrist", Vector3d(x * 0.02 * A, 0, 0.01));
    add(p + "thumb_end", p + "thumb", Vector3d(x * 0.035 * A, -0.005, 0.045 * A));  // forward: palms face the body
  }
  s.validate();
  return s;
}

SkeletalClip generate_take(const SubjectSpec& sub, const TakeSpec& take) {
  if (take.reps < 1 || !(take.fps > 0)) throw std::invalid_argument("generate_take: reps >= 1 and fps > 0");
  Rand r(take.seed ^ (0x5eedULL + uint64_t(int(take.exercise)) * 7919ULL));
  const double rep_s = r.uniform(1.8, 2.8) * (take.exercise == Exercise::Wave ? 1.4 : 1.0);
  const double amp = r.uniform(0.8, 1.1), rest_s = r.uniform(0.2, 0.6), lead = 0.5;
  const double heading = r.uniform(-180, 180);
  const double total = 2 * lead + take.reps * rep_s + (take.reps - 1) * rest_s;
  const int frames = int(std::round(total * take.fps));
  // Sway: trunk, neck, each arm and leg parameter.
  std::vector<Sway> sway;
  for (int i = 0; i < 24; ++i) sway.emplace_back(r, i < 4 ? 3.0 : 4.0);

  SkeletalClip clip;
  clip.skeleton = generated_skeleton(sub);
  clip.source = "generated";
  clip.up_axis = "y";
  const Skeleton& sk = clip.skeleton;
  const Ids id = ids_of(sk);
  Motion& m = clip.motion;
  m.fps = take.fps;
  m.resize(frames, sk.size());
  const Vector3d down(0, -1, 0), up(0, 1, 0);
  for (int t = 0; t < frames; ++t) {
    const double time = t / take.fps, local = time - lead;
    int rep = -1;
    double p = 0;
    if (local >= 0) {
      rep = int(local / (rep_s + rest_s));
      const double in_rep = local - rep * (rep_s + rest_s);
      if (rep < take.reps && in_rep < rep_s) p = in_rep / rep_s;
      else rep = -1;
    }
    Pose q = exercise_pose(take.exercise, rep >= 0 ? p : 0.0, std::max(rep, 0), amp);
    // Sway on every angle, smaller on the trunk.
    q.trunk_flex += sway[0].at(time);
    q.trunk_side += sway[1].at(time);
    q.trunk_axial += sway[2].at(time);
    q.neck_flex += sway[3].at(time);
    for (int k = 0; k < 2; ++k) {
      Arm& a = q.arm[k];
      a.elev += sway[size_t(4 + 5 * k)].at(time);
      a.plane += sway[size_t(5 + 5 * k)].at(time);
      a.twist += sway[size_t(6 + 5 * k)].at(time);
      a.elbow = std::max(3.0, a.elbow + sway[size_t(7 + 5 * k)].at(time));
      a.forearm += sway[size_t(8 + 5 * k)].at(time);
      Leg& l = q.leg[k];
      l.twist += sway[size_t(14 + 3 * k)].at(time);
      l.abd += 0.5 * sway[size_t(15 + 3 * k)].at(time);
      l.flex += 0.5 * sway[size_t(16 + 3 * k)].at(time);
    }
    q.heading = heading + sway[20].at(time) * 2;

    for (int j = 0; j < sk.size(); ++j) m.at(t, j) = Quaterniond::Identity();
    m.at(t, id.root) = Quaterniond(AngleAxisd(q.heading * kDeg, up));
    // Trunk: flexion about +X bends forward, lateral about +Z, axial about +Y; spread over three joints.
    const double spread[3] = {0.4, 0.3, 0.3};
    const int spine[3] = {id.lowerback, id.upperback, id.thorax};
    for (int i = 0; i < 3; ++i)
      m.at(t, spine[i]) = Quaterniond(AngleAxisd(spread[i] * q.trunk_axial * kDeg, up)) *
                          Quaterniond(AngleAxisd(spread[i] * q.trunk_flex * kDeg, Vector3d::UnitX())) *
                          Quaterniond(AngleAxisd(-spread[i] * q.trunk_side * kDeg, Vector3d::UnitZ()));
    m.at(t, id.upperneck) = Quaterniond(AngleAxisd(q.neck_flex * kDeg, Vector3d::UnitX()));
    for (int k = 0; k < 2; ++k) {
      const double x = k == 0 ? 1 : -1;
      const Vector3d lat(x, 0, 0), fwd(0, 0, 1);
      const Arm& a = q.arm[k];
      const double e = a.elev * kDeg, pl = a.plane * kDeg;
      const Vector3d arm_dir = std::cos(e) * down + std::sin(e) * (std::cos(pl) * lat + std::sin(pl) * fwd);
      m.at(t, id.humerus[k]) = segment(lat, arm_dir, x * a.twist);
      const double el = a.elbow * kDeg;
      m.at(t, id.radius[k]) = segment(lat, Vector3d(x * std::cos(el), 0, std::sin(el)), 0);  // hinge
      m.at(t, id.wrist[k]) = Quaterniond(AngleAxisd(x * a.forearm * kDeg, lat));           // forearm twist
      const Leg& l = q.leg[k];
      const double f = l.flex * kDeg, ab = l.abd * kDeg;
      const Vector3d thigh(x * std::sin(ab), -std::cos(ab) * std::cos(f), std::cos(ab) * std::sin(f));
      m.at(t, id.femur[k]) = segment(down, thigh, x * l.twist);
      const double kn = l.knee * kDeg;
      m.at(t, id.tibia[k]) = segment(down, Vector3d(0, -std::cos(kn), -std::sin(kn)), 0);  // hinge
      // The foot stays level (undoing the thigh's and shank's pitch) unless the ankle tilts it:
      // flexion swings the thigh by Rx(-flex), the knee the shank by Rx(+knee).
      m.at(t, id.foot[k]) = Quaterniond(AngleAxisd((l.flex - l.knee - l.ankle) * kDeg, Vector3d::UnitX()));
    }
    const double hr = q.heading * kDeg;
    m.root_translation[size_t(t)] = Vector3d(std::sin(hr) * q.forward, 0, std::cos(hr) * q.forward);
  }
  // Feet on the floor: lift the root so the lowest foot point of each frame touches y = 0.
  const Poses poses = forward_kinematics(sk, m);
  for (int t = 0; t < frames; ++t) {
    double low = 1e9;
    for (int k = 0; k < 2; ++k) {
      low = std::min(low, poses.pos(t, id.toes_end[k]).y() - 0.01);
      low = std::min(low, poses.pos(t, id.foot[k]).y() - 0.08);  // the ankle sits ~8 cm above the floor
    }
    m.root_translation[size_t(t)].y() -= low;
  }
  return clip;
}

std::vector<GeneratedTake> generate_takes(const GeneratorOptions& o) {
  const std::vector<SubjectSpec> subjects = default_subjects();
  if (o.subjects < 1 || o.subjects > int(subjects.size()))
    throw std::invalid_argument("the generator has 1 to " + std::to_string(subjects.size()) + " subjects");
  if (o.takes < 1) throw std::invalid_argument("takes must be >= 1");
  std::vector<GeneratedTake> out;
  for (int s = 0; s < o.subjects; ++s)
    for (const Exercise e : o.exercises)
      for (int k = 0; k < o.takes; ++k) {
        TakeSpec t;
        t.exercise = e;
        t.reps = o.reps;
        t.fps = o.fps;
        t.seed = o.seed * 1000003ULL + uint64_t(s) * 7777ULL + uint64_t(k) * 131ULL;
        GeneratedTake g;
        g.clip = generate_take(subjects[size_t(s)], t);
        const std::string take = (k + 1 < 10 ? "0" : "") + std::to_string(k + 1);
        g.meta.name = subjects[size_t(s)].name + "_" + exercise_name(e) + "_" + take;
        g.meta.subject = subjects[size_t(s)].name;
        g.meta.action = exercise_name(e);
        g.meta.source = "generated";
        g.meta.format = "generated";
        g.meta.up_axis = "y";
        out.push_back(std::move(g));
      }
  return out;
}

long write_generated_dataset(const std::string& path, const GeneratorOptions& gen, const SequenceOptions& seq,
                             const std::string& bvh_dir) {
  const std::vector<GeneratedTake> takes = generate_takes(gen);
  std::vector<Sequence> seqs(takes.size());
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < long(takes.size()); ++i) seqs[size_t(i)] = make_sequence(takes[size_t(i)].clip, seq, takes[size_t(i)].meta);
  DatasetWriter w(path);
  long frames = 0;
  for (const Sequence& s : seqs) {
    w.add(s);
    frames += s.frames;
  }
  w.close();
  if (!bvh_dir.empty()) {
    std::filesystem::create_directories(bvh_dir);
    for (const GeneratedTake& t : takes) write_bvh(bvh_dir + "/" + t.meta.name + ".bvh", bvh_from_clip(t.clip));
  }
  return frames;
}

}  // namespace stickbot::data
