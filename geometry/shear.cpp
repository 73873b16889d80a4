#include "geometry/shear.hpp"

#include <cmath>

namespace froth {

void film_tangent_integral(Vec2 c, double kappa, double& xx, double& xy, double& yy) {
  const double d = norm(c);
  if (d == 0.0) {
    xx = xy = yy = 0.0;
    return;
  }
  const Vec2 u = (1.0 / d) * c;
  // Along the chord a = R (alpha + sin cos), across it b = R (alpha - sin cos), with
  // x = 2 alpha: R (x + sin x) / 2 and R (x - sin x) / 2, R = d / (2 sin alpha).
  double a = d, b = 0.0;
  const double s = 0.5 * std::fabs(kappa) * d;  // sin(alpha)
  if (s > 0.0) {
    const double alpha = std::asin(std::min(1.0, s)), x = 2.0 * alpha;
    const double R = d / (2.0 * s);
    // x - sin x by its series where the subtraction would cancel (x < 0.1: five terms leave
    // a relative error below 1e-17).
    double x_minus_sin;
    if (x < 0.1) {
      const double x2 = x * x;
      x_minus_sin = x * x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0 * (1.0 - x2 / 110.0))));
    } else {
      x_minus_sin = x - std::sin(x);
    }
    a = 0.5 * R * (2.0 * x - x_minus_sin);
    b = 0.5 * R * x_minus_sin;
  }
  // a u u^T + b n n^T with n = (-u.y, u.x).
  xx = a * u.x * u.x + b * u.y * u.y;
  xy = (a - b) * u.x * u.y;
  yy = a * u.y * u.y + b * u.x * u.x;
}

Stress froth_stress(const Froth& f, double sigma) {
  Stress st;
  for (int32_t e = 0; e < f.num_films(); ++e) {
    double xx, xy, yy;
    film_tangent_integral(f.chord(2 * e), f.kappa[e], xx, xy, yy);
    st.film_xx += xx;
    st.film_xy += xy;
    st.film_yy += yy;
  }
  const double A = f.box.area();
  st.film_xx *= sigma / A;
  st.film_xy *= sigma / A;
  st.film_yy *= sigma / A;
  // P_b A_b = N_b: the pressure part is the gas over the box.
  double gas = 0.0;
  for (double g : f.gas) gas += g;
  st.pressure = -gas / A;
  return st;
}

Texture film_texture(const Froth& f) {
  Texture t;
  const int32_t E = f.num_films();
  for (int32_t e = 0; e < E; ++e) {
    const Vec2 c = f.chord(2 * e);
    t.xx += c.x * c.x;
    t.xy += c.x * c.y;
    t.yy += c.y * c.y;
  }
  if (E > 0) {
    t.xx /= E;
    t.xy /= E;
    t.yy /= E;
  }
  return t;
}

void shear_affinely(Froth& f, double d_strain) {
  for (int32_t v = 0; v < f.num_vertices(); ++v) {
    const Vec2 p = f.box.wrap({f.x[v] + d_strain * f.y[v], f.y[v]});
    f.x[v] = p.x;
    f.y[v] = p.y;
  }
  f.strain += d_strain;
  f.box.set_strain(f.strain);
}

}  // namespace froth
