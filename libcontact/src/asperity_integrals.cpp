// Gaussian-summit integrals F_n(s) and tails T_n(s, c) (Greenwood & Williamson 1966, eq. 8); see the header.
#include "hdi/contact/asperity_integrals.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>
#include <vector>

namespace hdi::contact {

namespace {

// Gauss-Kronrod 7-15 abscissae and weights on [-1, 1] (QUADPACK qk15).
constexpr std::array<double, 8> xgk{0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> wgk{0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> wg{0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                   0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// One GK15 panel: Kronrod estimate and |Kronrod - Gauss|.
template <class F>
std::pair<double, double> gk15(const F& f, double a, double b) {
  double c = 0.5 * (a + b), hw = 0.5 * (b - a);
  double fc = f(c);
  double k = wgk[7] * fc, g = wg[3] * fc;
  for (std::size_t j = 0; j < 7; ++j) {
    double dx = hw * xgk[j];
    double f1 = f(c - dx), f2 = f(c + dx);
    k += wgk[j] * (f1 + f2);
    if (j % 2 == 1) g += wg[j / 2] * (f1 + f2);
  }
  return {k * hw, std::abs((k - g) * hw)};
}

// integral_a^b f to relative tolerance rel by globally adaptive GK15: the panel with the largest error estimate is
// halved until the summed estimate meets the tolerance, or round-off stalls it (at most 1000 panels).
template <class F>
double integrate(const F& f, double a, double b, double rel) {
  struct Panel {
    double a, b, value, err;
    bool operator<(const Panel& o) const { return err < o.err; }
  };
  std::vector<Panel> heap;
  heap.reserve(1024);
  constexpr int initial = 8;
  double total = 0, total_err = 0, h = (b - a) / initial;
  for (int i = 0; i < initial; ++i) {
    double pa = a + i * h, pb = i + 1 == initial ? b : a + (i + 1) * h;
    auto [v, e] = gk15(f, pa, pb);
    heap.push_back({pa, pb, v, e});
    total += v;
    total_err += e;
  }
  std::make_heap(heap.begin(), heap.end());
  while (total_err > rel * std::abs(total) && heap.size() < 1000) {
    std::pop_heap(heap.begin(), heap.end());
    Panel worst = heap.back();
    heap.pop_back();
    double c = 0.5 * (worst.a + worst.b);
    auto [v1, e1] = gk15(f, worst.a, c);
    auto [v2, e2] = gk15(f, c, worst.b);
    total += v1 + v2 - worst.value;
    total_err += e1 + e2 - worst.err;
    heap.push_back({worst.a, c, v1, e1});
    std::push_heap(heap.begin(), heap.end());
    heap.push_back({c, worst.b, v2, e2});
    std::push_heap(heap.begin(), heap.end());
    if (e1 + e2 >= worst.err && worst.err <= 1e-15 * std::abs(total)) break;  // round-off level reached
  }
  // re-sum to remove drift of the running totals
  double sum = 0;
  for (const auto& p : heap) sum += p.value;
  return sum;
}

}  // namespace

double normal_density(double s) { return std::exp(-0.5 * s * s) / std::sqrt(2.0 * std::numbers::pi); }

double normal_tail(double s) { return 0.5 * std::erfc(s / std::numbers::sqrt2); }

double asperity_f1(double s) { return normal_density(s) - s * normal_tail(s); }

double asperity_integral_tail(double n, double s, double c) {
  assert(n >= 0 && c >= 0);
  // x = s + u^2, u in [sqrt(c), u_hi]: integral of 2 u^(2n+1) phi(s + u^2) du. The upper end drops a relative
  // part below exp(-50) of the integral: phi(x_hi)/phi(max(x_lo, 0)) < exp(-50).
  double x_lo = s + c;
  double base = std::max(x_lo, 0.0);
  double x_hi = std::sqrt(base * base + 100.0) + 1.0;
  double u_lo = std::sqrt(c), u_hi = std::sqrt(x_hi - s);
  if (!(u_hi > u_lo)) return 0.0;
  const double p = 2.0 * n + 1.0;
  auto f = [&](double u) { return 2.0 * std::pow(u, p) * normal_density(s + u * u); };
  return integrate(f, u_lo, u_hi, 1e-13);
}

double asperity_integral(double n, double s) { return asperity_integral_tail(n, s, 0.0); }

LogHermiteTable::LogHermiteTable(double s_lo, double s_hi, double h, const ValueAndSlope& f,
                                 std::function<double(double)> fallback)
    : s_lo_(s_lo), h_(h), inv_h_(1.0 / h), fallback_(std::move(fallback)) {
  auto n = static_cast<std::size_t>(std::llround((s_hi - s_lo) / h)) + 1;
  log_value_.resize(n);
  log_slope_.resize(n);
  s_hi_ = s_lo + h * static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    auto [v, d] = f(s_lo + h * static_cast<double>(k));
    log_value_[k] = std::log(v);
    log_slope_[k] = d / v;
  }
}

double asperity_f32_fast(double s) {
  static const LogHermiteTable table(
      -10.0, 30.0, 1.0 / 32.0,
      [](double x) { return std::pair{asperity_integral(1.5, x), -1.5 * asperity_integral(0.5, x)}; },
      [](double x) { return asperity_integral(1.5, x); });
  return table(s);
}

}  // namespace hdi::contact
