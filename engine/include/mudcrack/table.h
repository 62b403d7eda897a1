// Table: a piecewise-linear function y(x) given by points with strictly increasing x, held constant
// beyond its ends. Used for E*(w), σt(w), u0(w) and the evaporation rate E(t).
#ifndef MUDCRACK_TABLE_H_
#define MUDCRACK_TABLE_H_

#include <vector>

namespace mudcrack {

struct Table {
  std::vector<double> x;  // abscissae, strictly increasing
  std::vector<double> y;  // ordinates, same length as x

  // Linear interpolation; clamps to the end values outside [x.front(), x.back()]. Requires !x.empty().
  double At(double xq) const;
  // ∫ y dx from a to b (a ≤ b), exact for the piecewise-linear function with clamped ends.
  double Integral(double a, double b) const;
  // Every ordinate multiplied by s (returns a copy).
  Table Scaled(double s) const;
  bool empty() const { return x.empty(); }
};

}  // namespace mudcrack

#endif  // MUDCRACK_TABLE_H_
