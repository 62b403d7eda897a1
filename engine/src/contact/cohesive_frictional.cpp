// CohesiveFrictionalLaw: elastic trial, then the implicit return mapping derived in the header.
#include "contact/cohesive_frictional.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack {
namespace {

struct Material {
  double kn, ks;   // stiffness per unit area [Pa/m]
  double c, t;     // shear and tensile strength [Pa]
  double tan_phi;  // T
  double psi;      // Ψ
  double u0;       // softening [m]
  double c0;       // (c − tT)² [Pa²]
  double tol;      // absolute tolerance on F [Pa²]
};

// Safeguarded Newton for a decreasing function r on [lo, hi] with r(lo) > 0 ≥ r(hi). Returns a point
// with r ≤ tol_r (the feasible side when the bracket collapses first).
template <typename Fn>
double SolveDecreasing(Fn&& r_and_slope, double lo, double hi, double tol_r) {
  double x = lo, slope = 0.0;
  double rx = r_and_slope(x, &slope);
  // first Newton step from lo
  double next = slope < 0.0 ? x - rx / slope : 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
    rx = r_and_slope(x, &slope);
    if (rx > 0.0) {
      lo = x;
    } else {
      hi = x;
      if (-rx <= tol_r) return x;
    }
    if (hi - lo <= 1e-15 * hi) break;
    next = slope < 0.0 ? x - rx / slope : 0.5 * (lo + hi);
  }
  return hi;
}

// For r with r(x_top) > 0 that becomes negative as x → −∞ (not necessarily monotone): steps down from
// x_top by doubling steps from 1e-6·scale to the first x with r ≤ 0, then bisects that bracket to
// −tol_r ≤ r ≤ 0 (or a collapsed bracket), returning the feasible end. Returns x_top when r(x_top) ≤ 0,
// NaN when no x with r ≤ 0 was found.
template <typename Fn>
double BisectDownward(Fn&& r, double x_top, double scale, double tol_r) {
  double x_hi = x_top, x_lo = x_top;
  double r_lo = r(x_lo);
  for (double step = 1e-6 * scale; r_lo > 0.0 && step < 1e300; step *= 2.0) {
    x_hi = x_lo;
    x_lo = x_top - step;
    r_lo = r(x_lo);
  }
  if (r_lo > 0.0) return std::numeric_limits<double>::quiet_NaN();
  for (int it = 0; it < 200 && -r_lo > tol_r && x_hi - x_lo > 1e-15 * (scale + std::abs(x_lo)); ++it) {
    const double x = 0.5 * (x_lo + x_hi);
    const double rm = r(x);
    if (rm > 0.0) {
      x_hi = x;
    } else {
      x_lo = x;
      r_lo = rm;
    }
  }
  return x_lo;
}

// Tension branch in effective stress. On success sets δλ̄ and the end effective normal stress.
struct TensionReturn {
  bool ok = false;
  double dl = 0.0;       // δλ̄
  double sbn = 0.0;      // σ̄_n at the end
  double shear_scale = 1.0;  // τ̄ / τ̄^tr
};

TensionReturn ReturnTension(const Material& m, double sbn_tr, double taub_tr) {
  const double e = 2.0 * m.kn * m.psi * m.psi;
  const double b = 2.0 * m.kn * m.psi * m.c;
  const double dl_sing = 1.0 / e;
  auto r = [&](double dl, double* slope) {
    const double den = 1.0 - e * dl;
    const double sbn = (sbn_tr - b * dl) / den;
    const double q = 1.0 + 2.0 * m.ks * dl;
    const double taub = taub_tr / q;
    const double mm = std::max(m.c - sbn * m.tan_phi, 0.0);
    const double dsbn = (e * sbn_tr - b) / (den * den);
    *slope = -4.0 * m.ks * taub_tr * taub_tr / (q * q * q) + 2.0 * mm * m.tan_phi * dsbn;
    return taub * taub - mm * mm + m.c0;
  };
  TensionReturn out;
  double slope;
  // bracket: grow hi geometrically, staying below the singular multiplier
  double hi = std::min(0.5 / (2.0 * m.ks + e), 0.5 * dl_sing) * 1e-6;
  bool found = false;
  for (int k = 0; k < 200; ++k) {
    if (r(hi, &slope) <= 0.0) {
      found = true;
      break;
    }
    hi = std::min(4.0 * hi, 0.5 * (hi + dl_sing));
  }
  if (!found) {
    // σ̄_n^tr ≥ c/Ψ (an elastic opening of more than c/(Ψ k_n) in one step): in δλ̄ the return lies past
    // the pole δλ̄ = 1/(2 k_n Ψ²) of σ̄_n(δλ̄). Solve in the end normal stress x = σ̄_n instead, which is
    // regular: δλ̄(x) = (σ̄_n^tr − x) / (2 k_n Ψ (c − Ψ x)), τ̄(x) = τ̄^tr / (1 + 2 k_s δλ̄(x)), and
    // F̄(x) = τ̄² − (c − T x)₊² + (c − tT)² is ≥ 0 at x = t and → −∞ as x → −∞: bisect the first sign
    // change below t, ending on the feasible side.
    auto dl_of = [&](double x) { return (sbn_tr - x) / (2.0 * m.kn * m.psi * (m.c - m.psi * x)); };
    auto rx = [&](double x) {
      const double taub = taub_tr / (1.0 + 2.0 * m.ks * dl_of(x));
      const double mm = std::max(m.c - x * m.tan_phi, 0.0);
      return taub * taub - mm * mm + m.c0;
    };
    const double x = BisectDownward(rx, m.t, m.c, 1e-3 * m.tol);
    if (!std::isfinite(x)) return out;
    out.sbn = x;
    out.dl = dl_of(x);
    out.shear_scale = 1.0 / (1.0 + 2.0 * m.ks * out.dl);
    out.ok = true;
    return out;
  }
  out.dl = SolveDecreasing(r, 0.0, hi, 1e-3 * m.tol);
  out.sbn = (sbn_tr - b * out.dl) / (1.0 - e * out.dl);
  out.shear_scale = 1.0 / (1.0 + 2.0 * m.ks * out.dl);
  out.ok = true;
  return out;
}

// Compression branch for a given end-of-step ξ: δλ, σ_n, τ and the damage increment Δκ.
struct CompressionAt {
  double dl = 0.0, sn = 0.0, tau = 0.0, dkappa = 0.0;
};

CompressionAt CompressionForXi(const Material& m, double sn_tr, double taub_tr, double xi) {
  const double e = 2.0 * m.kn * m.psi * m.psi;
  const double b = 2.0 * m.kn * m.psi * m.c * xi;
  auto state = [&](double dl, double* sn, double* tau) {
    *sn = (sn_tr - b * dl) / (1.0 - e * dl);
    *tau = xi * taub_tr / (1.0 + 2.0 * xi * m.ks * dl);
  };
  auto r = [&](double dl, double* slope) {
    double sn, tau;
    state(dl, &sn, &tau);
    const double den = 1.0 - e * dl;
    const double q = 1.0 + 2.0 * xi * m.ks * dl;
    const double mm = m.c * xi - sn * m.tan_phi;
    const double dsn = (e * sn_tr - b) / (den * den);
    *slope = -4.0 * xi * xi * xi * m.ks * taub_tr * taub_tr / (q * q * q) + 2.0 * mm * m.tan_phi * dsn;
    return tau * tau - mm * mm + xi * xi * m.c0;
  };
  CompressionAt out;
  if (sn_tr > 0.0) {
    // an opening trial whose tension return ended in compression (σ̄_n < 0): the end state has σ_n ≤ 0,
    // where σ_n = k_n (u_n − u_n^p) holds, but in δλ the formula above reaches σ_n = 0 only past its pole
    // once σ_n^tr > cξ/Ψ (a damaged bond), and before it admits spurious roots with σ_n > cξ/T (the
    // hyperbola's far branch: a tension far above the damaged strength). Solve in x = σ_n ≤ 0 instead:
    // δλ(x) = (σ_n^tr − x) / (2 k_n Ψ (cξ − Ψ x)); F(0; ξ) = ξ² F̄ > 0 at the corner (the tension
    // return's root lies beyond it) and F → −∞ as x → −∞.
    auto dl_of = [&](double x) { return (sn_tr - x) / (2.0 * m.kn * m.psi * (m.c * xi - m.psi * x)); };
    auto tau_of = [&](double x) { return xi * taub_tr / (1.0 + 2.0 * xi * m.ks * dl_of(x)); };
    auto rx = [&](double x) {
      const double tau = tau_of(x);
      const double mm = m.c * xi - x * m.tan_phi;
      return tau * tau - mm * mm + xi * xi * m.c0;
    };
    double x = BisectDownward(rx, 0.0, m.c, 1e-3 * m.tol);
    if (!std::isfinite(x)) x = 0.0;
    out.sn = x;
    out.dl = dl_of(x);
    out.tau = tau_of(x);
    out.dkappa = out.dl * (2.0 * m.psi * (m.c * xi - out.sn * m.psi) + 2.0 * out.tau) / m.u0;
    return out;
  }
  double slope;
  const double r0 = r(0.0, &slope);
  if (r0 > m.tol * 1e-3) {
    const double dl_sing = e > 0.0 ? 1.0 / e : 1e300;
    double hi = std::min(0.5 / (2.0 * xi * m.ks + e + 1e-300), 0.5 * dl_sing) * 1e-6;
    for (int k = 0; k < 400 && r(hi, &slope) > 0.0; ++k) hi = std::min(4.0 * hi, 0.5 * (hi + dl_sing));
    out.dl = SolveDecreasing(r, 0.0, hi, 1e-3 * m.tol);
  }
  state(out.dl, &out.sn, &out.tau);
  out.dkappa = out.dl * (2.0 * m.psi * (m.c * xi - out.sn * m.psi) + 2.0 * out.tau) / m.u0;
  return out;
}

}  // namespace

double CohesiveFrictionalLaw::YieldAngle(double sigma_n, double tau, double c, double t) {
  return std::atan2(std::abs(tau) / c, sigma_n / t);
}

void CohesiveFrictionalLaw::FoldModeAngle(double theta, double d_old, double d_new, double d_break, double* mean) {
  // weights are κ = −ln(1 − D) increments, the damage driving force, counted up to the break
  const double d_cap = std::min(d_new, d_break);
  if (!(d_cap > d_old)) return;
  const double kappa_old = -std::log1p(-d_old);
  const double kappa_new = d_cap < 1.0 ? -std::log1p(-d_cap) : std::numeric_limits<double>::infinity();
  const double w = std::isfinite(kappa_new) && kappa_new > 0.0 ? (kappa_new - kappa_old) / kappa_new : 1.0;
  *mean += w * (theta - *mean);
}

double CohesiveFrictionalLaw::Yield(double sigma_n, double tau, double damage, double c, double t, double tan_phi) {
  const double xi = 1.0 - damage;
  const double a = c * xi - sigma_n * tan_phi;
  const double b = c * xi - t * xi * tan_phi;
  return tau * tau - a * a + b * b;
}

namespace {

// The pair's material as the returns use it: stiffnesses, strength and cohesion, dilatancy, softening.
Material MaterialOf(const ContactInput& in) {
  const BondParams& bp = *in.bond;
  Material m;
  m.kn = in.pair.kn;
  m.ks = in.pair.kn / bp.stiffness_ratio;
  m.c = in.pair.strength;
  m.t = in.pair.strength;
  m.tan_phi = bp.tan_friction;
  m.psi = std::max(bp.tan_dilatancy, 1e-6);
  m.u0 = std::max(in.pair.softening, 1e-300);
  m.c0 = (m.c - m.t * m.tan_phi) * (m.c - m.t * m.tan_phi);
  m.tol = bp.yield_tolerance * m.c * m.c;
  return m;
}

// The end of a step: σ_n, the integrity ξ, σ_s = ξ τ̄^tr·shear_scale along es, the yield-point stress
// angle θ [rad], and the plastic increments δu_n^p and δu_s^p = dus_p_factor · es (a radial shear return).
struct StepEnd {
  double sigma_n = 0.0, xi = 1.0, shear_scale = 1.0, theta = 0.0;
  double dun_p = 0.0, dus_p_factor = 0.0;
};

// A tension return that ended in tension (σ̄_n ≥ 0).
StepEnd FromTensionReturn(const Material& m, const TensionReturn& tr, double taub_tr, double es_norm, double xi0) {
  StepEnd e;
  e.dun_p = tr.dl * 2.0 * m.psi * (m.c - tr.sbn * m.psi);
  const double taub = taub_tr * tr.shear_scale;
  const double dus_p_mag = tr.dl * 2.0 * taub;
  const double dkappa = (std::abs(e.dun_p) + dus_p_mag) / m.u0;
  e.xi = xi0 * std::exp(-dkappa);
  e.dus_p_factor = es_norm > 0.0 ? dus_p_mag / es_norm : 0.0;
  e.sigma_n = e.xi * tr.sbn;
  e.shear_scale = tr.shear_scale;
  e.theta = CohesiveFrictionalLaw::YieldAngle(tr.sbn, taub, m.c, m.t);  // σ = ξ σ̄: the angle is that of σ̄
  return e;
}

// The compression branch: an outer Illinois iteration on ξ ∈ (0, ξ0] for h(ξ) = ξ − ξ0 exp(−Δκ(ξ)).
StepEnd ReturnCompression(const Material& m, double sbn_tr, double taub_tr, double es_norm, double xi0) {
  double a = 0.0, ha = -xi0;
  double b = xi0;
  CompressionAt cb = CompressionForXi(m, sbn_tr, taub_tr, b);
  double hb = b - xi0 * std::exp(-cb.dkappa);
  CompressionAt best = cb;
  double best_xi = b;
  int side = 0;
  for (int it = 0; it < 200 && hb != 0.0; ++it) {
    double x = (a * hb - b * ha) / (hb - ha);
    if (!(x > a && x < b)) x = 0.5 * (a + b);
    const CompressionAt cx = CompressionForXi(m, sbn_tr, taub_tr, x);
    const double hx = x - xi0 * std::exp(-cx.dkappa);
    best = cx;
    best_xi = x;
    if (std::abs(hx) <= 1e-15 * xi0 || b - a <= 1e-15 * xi0) break;
    if ((hx > 0.0) == (hb > 0.0)) {
      b = x;
      hb = hx;
      if (side == -1) ha *= 0.5;
      side = -1;
    } else {
      a = x;
      ha = hx;
      if (side == 1) hb *= 0.5;
      side = 1;
    }
  }
  StepEnd e;
  e.xi = best_xi;
  e.dun_p = best.dl * 2.0 * m.psi * (m.c * e.xi - best.sn * m.psi);
  const double dus_p_mag = best.dl * 2.0 * best.tau;
  e.dus_p_factor = es_norm > 0.0 ? dus_p_mag / es_norm : 0.0;
  e.sigma_n = best.sn;
  // τ = ξ τ̄^tr / (1 + 2 ξ k_s δλ): as a fraction of ξ τ̄^tr
  e.shear_scale = 1.0 / (1.0 + 2.0 * e.xi * m.ks * best.dl);
  e.theta = CohesiveFrictionalLaw::YieldAngle(best.sn, best.tau, m.c, m.t);
  return e;
}

// The plastic increments of a step into the history.
void AddPlasticFlow(const StepEnd& e, const Vec3& es, ContactHistory& h) {
  const Vec3 dus_p = e.dus_p_factor * es;
  h.un_plastic += e.dun_p;
  h.us_plastic += dus_p;
  h.plastic_n += std::abs(e.dun_p);
  h.plastic_s += dus_p.norm();
}

}  // namespace

ContactForce CohesiveFrictionalLaw::Compute(const ContactInput& in, ContactHistory& h) const {
  const BondParams& bp = *in.bond;
  const Material m = MaterialOf(in);
  ContactForce out;
  out.kn = m.kn * in.pair.area;
  out.ks = m.ks * in.pair.area;
  h.us += in.dus;
  const double xi0 = 1.0 - h.damage;
  const double en = in.un - h.un_plastic;
  const Vec3 es = h.us - h.us_plastic;
  const double es_norm = es.norm();
  const double sbn_tr = m.kn * en;        // effective (undamaged) normal trial stress
  const double taub_tr = m.ks * es_norm;  // effective shear trial stress

  StepEnd end;
  end.xi = xi0;
  const bool elastic =
      ElasticTrial(m.kn, m.ks, m.c, m.tan_phi, bp.yield_tolerance, h.damage, en, es.squaredNorm(), &end.sigma_n);
  if (!elastic) {
    bool done = false;
    if (en > 0.0) {
      const TensionReturn tr = ReturnTension(m, sbn_tr, taub_tr);
      if (!tr.ok) {
        // no return found (non-finite input): treat it as an opening far past the softening length
        FoldModeAngle(0.0, h.damage, 1.0, bp.break_damage, &h.mode_angle);  // an opening: the tension cap
        h.damage = 1.0;
        out.broken = true;
        out.sigma_n = 0.0;
        return out;
      }
      if (tr.sbn >= 0.0) {
        end = FromTensionReturn(m, tr, taub_tr, es_norm, xi0);
        done = true;
      }
    }
    if (!done) end = ReturnCompression(m, sbn_tr, taub_tr, es_norm, xi0);
    AddPlasticFlow(end, es, h);
  }
  const double d_old = h.damage;
  h.damage = std::clamp(1.0 - end.xi, h.damage, 1.0);
  const double xi = 1.0 - h.damage;
  if (!elastic) FoldModeAngle(end.theta, d_old, h.damage, bp.break_damage, &h.mode_angle);
  // end-of-step shear stress vector: ξ k_s (u_s − u_s^p) along es
  const Vec3 sigma_s = (xi * m.ks * end.shear_scale) * es;
  out.sigma_n = end.sigma_n;
  out.force = in.pair.area * (end.sigma_n * in.normal + sigma_s);
  if (h.damage >= bp.break_damage) out.broken = true;
  return out;
}

const ContactLaw* CohesiveFrictionalLaw::Instance() {
  static const CohesiveFrictionalLaw kLaw;
  return &kLaw;
}

}  // namespace mudcrack
