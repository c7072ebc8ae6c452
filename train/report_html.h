// train/report_html.h — the self-contained HTML evaluation report (inline SVG charts).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stickbot::train {

struct Curve {  // one predicted-vs-true trace of a clip
  std::string title;
  std::vector<double> truth, pred;  // degrees or millimetres
};

struct ReportInputs {
  nlohmann::json metrics;       // evaluate()'s object
  nlohmann::json model_meta;    // the model file's metadata (config, subjects, history)
  std::vector<double> abs_errors;  // |error| per label (deg) or per joint (mm), for the histogram
  std::vector<Curve> curves;
};

std::string render_report_html(const ReportInputs& in);

// Pieces, exposed for tests: an SVG line chart of named series, a histogram.
std::string svg_lines(const std::string& title, const std::vector<std::pair<std::string, std::vector<double>>>& series,
                      const std::string& x_label, const std::string& y_label);
std::string svg_histogram(const std::string& title, const std::vector<double>& values, int bins, const std::string& x_label);
std::string html_escape(const std::string& s);

}  // namespace stickbot::train
