#include "infer/runtime/filter_settings.h"

#include <stdexcept>

namespace stickbot::infer {

FilterKind parse_filter_kind(const std::string& s) {
  if (s == "none" || s == "off") return FilterKind::None;
  if (s == "kalman") return FilterKind::Kalman;
  if (s == "one-euro" || s == "one_euro" || s == "1euro") return FilterKind::OneEuro;
  throw std::invalid_argument("--filter '" + s + "': expected kalman, one-euro or none");
}

const char* filter_kind_name(FilterKind k) {
  switch (k) {
    case FilterKind::None: return "none";
    case FilterKind::Kalman: return "kalman";
    case FilterKind::OneEuro: return "one-euro";
  }
  return "?";
}

}  // namespace stickbot::infer
