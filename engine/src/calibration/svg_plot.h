// SvgFigure: small self-contained SVG charts (scatter and line panels on a grid) for the calibration's
// plots; no plotting library is needed to write them and any browser shows them.
#ifndef MUDCRACK_CALIBRATION_SVG_PLOT_H_
#define MUDCRACK_CALIBRATION_SVG_PLOT_H_

#include <limits>
#include <string>
#include <vector>

namespace mudcrack {

struct PlotSeries {
  std::vector<double> x, y;  // non-finite points are skipped
  std::string label;         // in the legend ("" : none)
  std::string color = "#1f77b4";
  bool line = false;         // joined by a line instead of dots
};

struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_x = false;
  std::vector<PlotSeries> series;
  double target = std::numeric_limits<double>::quiet_NaN();     // a horizontal target line (NaN: none)
  double tolerance = std::numeric_limits<double>::quiet_NaN();  // a band of ± this around it (NaN: none)
};

// The panels on a grid of `columns`, each panel_w × panel_h pixels, under a title.
std::string SvgFigure(const std::string& title, const std::vector<PlotPanel>& panels, int columns,
                      int panel_w = 360, int panel_h = 260);

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_SVG_PLOT_H_
