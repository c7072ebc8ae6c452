#include "data/markers.h"

namespace stickbot::data {

int MarkerTable::find(const std::string& label) const {
  for (int i = 0; i < markers(); ++i)
    if (labels[i] == label) return i;
  return -1;
}

double MarkerTable::missing_fraction() const {
  if (positions.empty()) return 0;
  size_t n = 0;
  for (const auto& p : positions) n += !p.allFinite();
  return double(n) / double(positions.size());
}

}  // namespace stickbot::data
