// SvgFigure: axes with round ticks, dots or lines per series, a target line with its tolerance band.
#include "calibration/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mudcrack {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string Px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// Round tick values covering [lo, hi], about five of them.
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (raw <= f * mag) {
      step = f * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Finish() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (lo == hi) {
      const double d = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
      lo -= d, hi += d;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad, hi += pad;
  }
};

std::string Panel(const PlotPanel& p, double ox, double oy, double w, double h) {
  const double left = 62, right = 12, top = 28, bottom = 42;
  const double pw = w - left - right, ph = h - top - bottom;
  auto tx = [&](double x) { return p.log_x ? std::log10(x) : x; };
  Range rx, ry;
  for (const PlotSeries& s : p.series) {
    for (double x : s.x)
      if (!p.log_x || x > 0) rx.Add(tx(x));
    for (double y : s.y) ry.Add(y);
  }
  if (std::isfinite(p.target)) {
    ry.Add(p.target);
    if (std::isfinite(p.tolerance)) ry.Add(p.target - p.tolerance), ry.Add(p.target + p.tolerance);
  }
  rx.Finish();
  ry.Finish();
  auto X = [&](double x) { return ox + left + (tx(x) - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto Xt = [&](double t) { return ox + left + (t - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto Y = [&](double y) { return oy + top + ph - (y - ry.lo) / (ry.hi - ry.lo) * ph; };

  std::string g;
  g += "<text x=\"" + Px(ox + left + pw / 2) + "\" y=\"" + Px(oy + 18) +
       "\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" + Escape(p.title) + "</text>\n";
  if (std::isfinite(p.target) && std::isfinite(p.tolerance)) {
    const double y1 = Y(std::min(ry.hi, p.target + p.tolerance)), y0 = Y(std::max(ry.lo, p.target - p.tolerance));
    g += "<rect x=\"" + Px(ox + left) + "\" y=\"" + Px(y1) + "\" width=\"" + Px(pw) + "\" height=\"" + Px(y0 - y1) +
         "\" fill=\"#2ca02c\" fill-opacity=\"0.15\"/>\n";
  }
  if (std::isfinite(p.target))
    g += "<line x1=\"" + Px(ox + left) + "\" x2=\"" + Px(ox + left + pw) + "\" y1=\"" + Px(Y(p.target)) + "\" y2=\"" +
         Px(Y(p.target)) + "\" stroke=\"#2ca02c\" stroke-dasharray=\"5,3\"/>\n";
  g += "<rect x=\"" + Px(ox + left) + "\" y=\"" + Px(oy + top) + "\" width=\"" + Px(pw) + "\" height=\"" + Px(ph) +
       "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double t : Ticks(rx.lo, rx.hi)) {
    const std::string label = p.log_x ? Num(std::pow(10.0, t)) : Num(t);
    g += "<line x1=\"" + Px(Xt(t)) + "\" x2=\"" + Px(Xt(t)) + "\" y1=\"" + Px(oy + top + ph) + "\" y2=\"" +
         Px(oy + top + ph + 4) + "\" stroke=\"#444\"/><text x=\"" + Px(Xt(t)) + "\" y=\"" + Px(oy + top + ph + 16) +
         "\" text-anchor=\"middle\" font-size=\"10\">" + label + "</text>\n";
  }
  for (double t : Ticks(ry.lo, ry.hi))
    g += "<line x1=\"" + Px(ox + left - 4) + "\" x2=\"" + Px(ox + left) + "\" y1=\"" + Px(Y(t)) + "\" y2=\"" + Px(Y(t)) +
         "\" stroke=\"#444\"/><text x=\"" + Px(ox + left - 6) + "\" y=\"" + Px(Y(t) + 3) +
         "\" text-anchor=\"end\" font-size=\"10\">" + Num(t) + "</text>\n";
  g += "<text x=\"" + Px(ox + left + pw / 2) + "\" y=\"" + Px(oy + h - 8) + "\" text-anchor=\"middle\" font-size=\"11\">" +
       Escape(p.x_label) + (p.log_x ? " (log)" : "") + "</text>\n";
  g += "<text transform=\"translate(" + Px(ox + 14) + "," + Px(oy + top + ph / 2) +
       ") rotate(-90)\" text-anchor=\"middle\" font-size=\"11\">" + Escape(p.y_label) + "</text>\n";
  double legend_y = oy + top + 12;
  for (const PlotSeries& s : p.series) {
    std::string path;
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k]) || (p.log_x && s.x[k] <= 0)) continue;
      if (s.line) path += (path.empty() ? "M" : " L") + Px(X(s.x[k])) + "," + Px(Y(s.y[k]));
      else g += "<circle cx=\"" + Px(X(s.x[k])) + "\" cy=\"" + Px(Y(s.y[k])) + "\" r=\"3\" fill=\"" + s.color + "\"/>\n";
    }
    if (!path.empty()) g += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"1.5\"/>\n";
    if (!s.label.empty()) {
      g += "<text x=\"" + Px(ox + left + pw - 6) + "\" y=\"" + Px(legend_y) + "\" text-anchor=\"end\" font-size=\"10\" fill=\"" +
           s.color + "\">" + Escape(s.label) + "</text>\n";
      legend_y += 12;
    }
  }
  return g;
}

}  // namespace

std::string SvgFigure(const std::string& title, const std::vector<PlotPanel>& panels, int columns, int panel_w,
                      int panel_h) {
  columns = std::max(1, columns);
  const int rows = static_cast<int>((panels.size() + columns - 1) / columns);
  const int width = columns * panel_w, height = 30 + rows * panel_h;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
                    std::to_string(height) + "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + std::to_string(width / 2) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">" + Escape(title) + "</text>\n";
  for (size_t k = 0; k < panels.size(); ++k)
    svg += Panel(panels[k], static_cast<double>((k % columns) * panel_w), 30.0 + static_cast<double>((k / columns) * panel_h),
                 panel_w, panel_h);
  return svg + "</svg>\n";
}

}  // namespace mudcrack
