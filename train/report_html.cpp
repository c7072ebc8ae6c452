#include "train/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace stickbot::train {

using nlohmann::json;

std::string html_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string jfmt(const json& j, int digits = 2) { return j.is_number() ? fmt(j.get<double>(), digits) : "&ndash;"; }

// Nice axis bounds.
void bounds(const std::vector<double>& v, double& lo, double& hi) {
  lo = 1e300;
  hi = -1e300;
  for (double x : v)
    if (std::isfinite(x)) { lo = std::min(lo, x); hi = std::max(hi, x); }
  if (lo > hi) { lo = 0; hi = 1; }
  if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
}

}  // namespace

std::string svg_lines(const std::string& title, const std::vector<std::pair<std::string, std::vector<double>>>& series,
                      const std::string& x_label, const std::string& y_label) {
  const double W = 640, H = 260, L = 60, R = 20, T = 30, B = 40;
  std::vector<double> all;
  size_t n = 0;
  for (const auto& s : series) { all.insert(all.end(), s.second.begin(), s.second.end()); n = std::max(n, s.second.size()); }
  double lo, hi;
  bounds(all, lo, hi);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' role='img'><title>" << html_escape(title) << "</title>"
    << "<rect width='100%' height='100%' fill='white'/>"
    << "<text x='" << W / 2 << "' y='18' text-anchor='middle' font-size='13'>" << html_escape(title) << "</text>";
  auto X = [&](double i) { return L + (W - L - R) * (n > 1 ? i / double(n - 1) : 0.5); };
  auto Y = [&](double v) { return T + (H - T - B) * (1 - (v - lo) / (hi - lo)); };
  o << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='#444'/>"
    << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='#444'/>";
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    o << "<text x='" << L - 5 << "' y='" << Y(v) + 4 << "' text-anchor='end' font-size='10'>" << fmt(v, std::abs(hi - lo) < 10 ? 3 : 1)
      << "</text><line x1='" << L << "' y1='" << Y(v) << "' x2='" << W - R << "' y2='" << Y(v) << "' stroke='#eee'/>";
  }
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 8 << "' text-anchor='middle' font-size='11'>" << html_escape(x_label)
    << " (0&ndash;" << (n ? n - 1 : 0) << ")</text>"
    << "<text x='14' y='" << (T + H - B) / 2 << "' text-anchor='middle' font-size='11' transform='rotate(-90 14 "
    << (T + H - B) / 2 << ")'>" << html_escape(y_label) << "</text>";
  for (size_t si = 0; si < series.size(); ++si) {
    std::ostringstream pts;
    for (size_t i = 0; i < series[si].second.size(); ++i)
      if (std::isfinite(series[si].second[i])) pts << fmt(X(double(i)), 1) << "," << fmt(Y(series[si].second[i]), 1) << " ";
    o << "<polyline fill='none' stroke-width='1.5' stroke='" << kColors[si % 6] << "' points='" << pts.str() << "'/>"
      << "<text x='" << W - R - 150 + 0 << "' y='" << T + 14 * double(si + 1) << "' font-size='11' fill='" << kColors[si % 6]
      << "'>&#9632; " << html_escape(series[si].first) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

std::string svg_histogram(const std::string& title, const std::vector<double>& values, int bins, const std::string& x_label) {
  const double W = 640, H = 240, L = 60, R = 20, T = 30, B = 40;
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  std::sort(v.begin(), v.end());
  const double hi = v.empty() ? 1 : std::max(v[size_t(double(v.size() - 1) * 0.99)], 1e-9);  // the 99th percentile
  std::vector<long> count(size_t(bins), 0);
  for (double x : v) count[size_t(std::min(bins - 1, int(x / hi * bins)))]++;
  const long cmax = std::max<long>(1, *std::max_element(count.begin(), count.end()));
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' role='img'><title>" << html_escape(title) << "</title><rect width='100%' height='100%' fill='white'/>"
    << "<text x='" << W / 2 << "' y='18' text-anchor='middle' font-size='13'>" << html_escape(title) << "</text>";
  const double bw = (W - L - R) / bins;
  for (int b = 0; b < bins; ++b) {
    const double h = (H - T - B) * double(count[size_t(b)]) / double(cmax);
    o << "<rect x='" << fmt(L + b * bw, 1) << "' y='" << fmt(H - B - h, 1) << "' width='" << fmt(bw - 1, 1) << "' height='"
      << fmt(h, 1) << "' fill='#1f77b4'/>";
  }
  o << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='#444'/>";
  for (int k = 0; k <= 4; ++k)
    o << "<text x='" << L + (W - L - R) * k / 4 << "' y='" << H - B + 14 << "' text-anchor='middle' font-size='10'>"
      << fmt(hi * k / 4, 1) << "</text>";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 6 << "' text-anchor='middle' font-size='11'>" << html_escape(x_label)
    << " (last bin: up to the 99th percentile and beyond)</text>"
    << "<text x='" << L - 5 << "' y='" << T + 4 << "' text-anchor='end' font-size='10'>" << cmax << "</text></svg>";
  return o.str();
}

std::string render_report_html(const ReportInputs& in) {
  const json& m = in.metrics;
  const bool angles = m.value("task", "") != "lift";
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>stickbot evaluation: "
    << html_escape(m.value("task", "")) << "</title><style>"
    << "body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
    << "th{background:#f4f4f4}td:first-child,th:first-child{text-align:left}pre{background:#f8f8f8;padding:1em;overflow:auto}"
    << "</style></head><body>\n";
  o << "<h1>stickbot evaluation &mdash; " << html_escape(m.value("task", "")) << "</h1>\n<p>Model <code>"
    << html_escape(m.value("model", "")) << "</code>; test subjects <b>" << html_escape(m.at("subjects").dump())
    << "</b>; trained on " << html_escape(m.value("train_subjects", json::array()).dump()) << "; " << m.value("frames", 0)
    << " frames; data " << html_escape(m.value("data", json::array()).dump()) << ".</p>\n";

  const json& bo = m.at("baselines").at("ols");
  const json& bm = m.at("baselines").at("mean");
  o << "<h2>Summary</h2><table><tr><th>metric</th><th>model</th><th>OLS</th><th>training mean</th></tr>";
  auto row = [&](const std::string& name, const char* key, int digits) {
    o << "<tr><td>" << name << "</td><td>" << jfmt(m.value(key, json()), digits) << "</td><td>"
      << jfmt(bo.value(key, json()), digits) << "</td><td>" << jfmt(bm.value(key, json()), digits) << "</td></tr>";
  };
  if (angles) {
    row("RMSE (deg, mean over limbs)", "rmse_deg_mean", 2);
    row("R&sup2; (mean over limbs)", "r2_mean", 3);
    row("MPLAE (deg)", "mplae_deg", 2);
    row("MSE (deg&sup2;, mean)", "mse_deg2_mean", 1);
  } else {
    row("MPJPE, Protocol #1 (mm)", "mpjpe_mm", 1);
    row("PA-MPJPE, Protocol #2 (mm)", "pa_mpjpe_mm", 1);
    row("N-MPJPE, scale aligned (mm)", "n_mpjpe_mm", 1);
  }
  o << "</table><p>" << (angles ? "MSE ratio OLS / model: <b>" + jfmt(m.value("mse_ratio_vs_ols", json())) + "</b>"
                                : "MPJPE ratio OLS / model: <b>" + jfmt(m.value("mpjpe_ratio_vs_ols", json())) + "</b>")
    << ". Means skip constant targets";
  if (angles && !m.value("constant_limbs", json::array()).empty())
    o << " (constant here: " << html_escape(m.at("constant_limbs").dump()) << ")";
  o << ".</p>\n";

  if (angles) {
    o << "<h2>Per limb</h2><table><tr><th>limb</th><th>R&sup2;</th><th>MSE (deg&sup2;)</th><th>RMSE (deg)</th><th>MAE (deg)</th>"
      << "<th>ROM captured</th><th>ROM estimated</th><th>OLS RMSE</th><th>frames</th></tr>";
    for (auto it = m.at("per_limb").begin(); it != m.at("per_limb").end(); ++it) {
      const json& l = it.value();
      o << "<tr><td>" << html_escape(it.key()) << (l.value("constant", false) ? " (constant)" : "") << "</td><td>"
        << jfmt(l["r2"], 3) << "</td><td>" << jfmt(l["mse"], 1) << "</td><td>" << jfmt(l["rmse_deg"]) << "</td><td>"
        << jfmt(l["mae_deg"]) << "</td><td>" << jfmt(l["rom_true_deg"], 1) << "</td><td>" << jfmt(l["rom_pred_deg"], 1)
        << "</td><td>" << jfmt(bo["per_limb"][it.key()]["rmse_deg"]) << "</td><td>" << l.value("frames", 0) << "</td></tr>";
    }
    o << "</table>\n<h2>Arm limbs by elbow flexion</h2><p>RMSE (deg) of the arm twists by the elbow's flexion: with a "
      << "straight elbow the split of twist between upper arm and forearm is ill-defined.</p><table><tr><th>flexion (deg)</th>";
    const json& strata = m.at("strata");
    std::vector<std::string> limbs;
    if (!strata.empty())
      for (auto it = strata.begin().value().begin(); it != strata.begin().value().end(); ++it) limbs.push_back(it.key());
    for (const auto& l : limbs) o << "<th>" << html_escape(l) << "</th>";
    const json totals = m.value("arm_total_twist_strata", json::object());
    if (!totals.empty()) o << "<th>arm total, left</th><th>arm total, right</th>";
    o << "</tr>";
    for (auto it = strata.begin(); it != strata.end(); ++it) {
      o << "<tr><td>" << html_escape(it.key()) << "</td>";
      for (const auto& l : limbs)
        o << "<td>" << jfmt(it.value()[l]["rmse_deg"]) << " <small>(" << it.value()[l].value("frames", 0) << ")</small></td>";
      if (totals.contains(it.key()))
        for (const char* side : {"left", "right"})
          o << "<td>" << jfmt(totals[it.key()][side]["rmse_deg"]) << " <small>(" << totals[it.key()][side].value("frames", 0)
            << ")</small></td>";
      o << "</tr>";
    }
    o << "</table><p>Arm total twist (upper arm + forearm) RMSE: left <b>" << jfmt(m["arm_total_twist_rmse_deg"]["left"])
      << "</b>, right <b>" << jfmt(m["arm_total_twist_rmse_deg"]["right"]) << "</b> deg (OLS: "
      << jfmt(bo["arm_total_twist_rmse_deg"]["left"]) << ", " << jfmt(bo["arm_total_twist_rmse_deg"]["right"]) << ").</p>\n";
  } else {
    o << "<h2>Per joint</h2><table><tr><th>joint</th><th>MPJPE (mm)</th><th>OLS (mm)</th></tr>";
    for (auto it = m.at("per_joint").begin(); it != m.at("per_joint").end(); ++it)
      o << "<tr><td>" << html_escape(it.key()) << "</td><td>" << jfmt(it.value(), 1) << "</td><td>"
        << jfmt(bo["per_joint"][it.key()], 1) << "</td></tr>";
    o << "</table>\n";
  }
  o << "<h2>Per action</h2><table><tr><th>action</th>"
    << (angles ? "<th>RMSE (deg)</th><th>MPLAE (deg)</th>" : "<th>MPJPE (mm)</th><th>PA-MPJPE (mm)</th>") << "<th>frames</th></tr>";
  for (auto it = m.at("per_action").begin(); it != m.at("per_action").end(); ++it) {
    const json& a = it.value();
    o << "<tr><td>" << html_escape(it.key()) << "</td><td>" << jfmt(angles ? a["rmse_deg_mean"] : a["mpjpe_mm"], angles ? 2 : 1)
      << "</td><td>" << jfmt(angles ? a["mplae_deg"] : a["pa_mpjpe_mm"], angles ? 2 : 1) << "</td><td>" << a.value("frames", 0)
      << "</td></tr>";
  }
  if (!angles) o << "<tr><th>mean over actions</th><th>" << jfmt(m.value("mpjpe_mm_by_action_mean", json()), 1) << "</th><th></th><th></th></tr>";
  o << "</table>\n<h2>Errors</h2>\n"
    << svg_histogram(angles ? "Absolute twist error per label" : "Per-joint position error", in.abs_errors, 40,
                     angles ? "degrees" : "millimetres")
    << "\n";
  for (const Curve& c : in.curves)
    o << "<div>" << svg_lines(c.title, {{"captured", c.truth}, {"estimated", c.pred}}, "frame", angles ? "deg" : "mm") << "</div>\n";
  if (in.model_meta.contains("history") && !in.model_meta["history"].empty()) {
    std::vector<double> tl, vl, vm;
    for (const auto& r : in.model_meta["history"]) {
      tl.push_back(r[2].get<double>());
      vl.push_back(r[3].get<double>());
      vm.push_back(r[4].get<double>());
    }
    o << "<h2>Learning curves</h2>" << svg_lines("loss per epoch", {{"training", tl}, {"validation", vl}}, "epoch", "loss")
      << svg_lines("validation " + in.model_meta.value("metric", std::string("metric")), {{"validation", vm}}, "epoch",
                   in.model_meta.value("metric", std::string("metric")));
  }
  o << "<h2>Configuration</h2><pre>" << html_escape(in.model_meta.value("config", json::object()).dump(2)) << "</pre>\n"
    << "<p>Validation subjects during training: " << html_escape(in.model_meta.value("val_subjects", json::array()).dump())
    << "; seed " << in.model_meta.value("seed", 0) << ".</p></body></html>\n";
  return o.str();
}

}  // namespace stickbot::train
