// Table: piecewise-linear interpolation and its exact integral.
#include "mudcrack/table.h"

#include <algorithm>

namespace mudcrack {

double Table::At(double xq) const {
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const size_t k = static_cast<size_t>(it - x.begin());
  const double t = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

double Table::Integral(double a, double b) const {
  // breakpoints inside (a, b) split the integral into trapezoids, each exact.
  double sum = 0.0, xa = a, ya = At(a);
  for (size_t k = 0; k < x.size(); ++k) {
    if (x[k] <= a) continue;
    if (x[k] >= b) break;
    sum += 0.5 * (ya + y[k]) * (x[k] - xa);
    xa = x[k];
    ya = y[k];
  }
  sum += 0.5 * (ya + At(b)) * (b - xa);
  return sum;
}

Table Table::Scaled(double s) const {
  Table t = *this;
  for (double& v : t.y) v *= s;
  return t;
}

}  // namespace mudcrack
