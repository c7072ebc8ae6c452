#include "infer/runtime/limb_groups.h"

#include <algorithm>

namespace stickbot::infer {

namespace {

std::vector<int> chain_joints(const RobotModel& m, int link) {
  std::vector<int> q;
  for (const int* l = m.support_begin(link); l != m.support_end(link); ++l)
    if (m.links[size_t(*l)].q_index >= 0 && !m.links[size_t(*l)].mimic) q.push_back(m.links[size_t(*l)].q_index);
  return q;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

LimbGroups::LimbGroups(const RobotModel& model, const RetargetMap& map, const std::vector<std::string>& names)
    : nq_(model.nq()), joints_(names.size()), whole_(names.size(), 0) {
  std::vector<int> trunk;
  for (const MapPosition& p : map.positions)
    if (p.human == "chest" && p.link_index >= 0) trunk = chain_joints(model, p.link_index);
  // the joints on `link`'s branch beyond the trunk: from the first non-trunk joint outwards
  auto limb_of = [&](int link) {
    const std::vector<int> chain = chain_joints(model, link);
    int first = -1;
    for (int q : chain)
      if (!contains(trunk, q)) {
        first = q;
        break;
      }
    if (first < 0) return chain;  // on the trunk
    std::vector<int> out;
    const int first_link = model.joints[size_t(first)].link;
    for (int j = 0; j < model.nq(); ++j)
      if (model.is_ancestor(first_link, model.joints[size_t(j)].link)) out.push_back(j);
    return out;
  };
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& n = names[k];
    std::vector<int> links;
    for (const MapPosition& p : map.positions)
      if (p.human == n) links.push_back(p.link_index);
    for (const MapDirection& d : map.directions)
      if (d.from == n || d.to == n || d.ortho_from == n || d.ortho_to == n) links.push_back(d.link_index);
    for (const MapContact& c : map.contacts)
      if (std::find(c.human.begin(), c.human.end(), n) != c.human.end()) links.push_back(c.link_index);
    std::vector<int>& out = joints_[k];
    for (int l : links) {
      if (l < 0) continue;
      for (int j : limb_of(l))
        if (!contains(out, j)) out.push_back(j);
    }
    std::sort(out.begin(), out.end());
    whole_[k] = n == map.root_human;
  }
}

bool LimbGroups::freeze(const uint8_t* lost, uint8_t* frozen) const {
  bool whole = false;
  for (int j = 0; j < nq_; ++j) frozen[j] = 0;
  for (size_t k = 0; k < joints_.size(); ++k) {
    if (!lost[k]) continue;
    whole |= whole_[k] != 0;
    for (int j : joints_[k]) frozen[j] = 1;
  }
  return whole;
}

}  // namespace stickbot::infer
