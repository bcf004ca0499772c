// Structure-of-arrays state of the grains, one layout for both dimensions. In 2D (thesis §2.5)
// spheres are confined to the x-y plane: they keep the mass rho pi d^3/6 and moment of inertia
// m d^2/10 of a sphere, rotate about z only, and the z, vz, fz, omega_x/y and torque_x/y arrays stay
// exactly zero. In 3D (§2.6) every component is live. Immutable per-grain properties (diameter,
// mass, moment) sit beside the dynamic arrays; per-contact history lives in the contact list.
#pragma once
#include <cstdint>
#include <vector>

namespace magpile::dem {

struct Grains {
  std::vector<double> x, y, vx, vy, fx, fy;  // position (m), velocity (m/s), force (N)
  std::vector<double> z, vz, fz;             // the third components (3D; zero in 2D)
  std::vector<double> w, torque, phi;        // angular velocity about z (rad/s), torque (N m), angle (rad)
  std::vector<double> wx, wy, tqx, tqy;      // angular velocity and torque about x and y (3D; zero in 2D)
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia, moment;  // moment: dipole (A m^2)
  std::vector<double> ffx, ffy, ffz;         // far dipole force of the last r-RESPA evaluation (N; MTS only)
  std::vector<double> fn_sum;                // sum of |F_n| over contacts (walls model "fraction")
  std::vector<double> f_wall;                // 3D: normal force the grain exerts on the front/back walls (N, >= 0)
  // Static-friction springs of the wall contacts (history): the left wall's along y (and z in
  // 3D); in 3D the front and back walls' along x and y. A flat wall's tangent plane never turns,
  // so these stay plain components.
  std::vector<double> wall_xi, wall_xi_lz, wall_xi_fx, wall_xi_fy, wall_xi_bx, wall_xi_by;
  std::vector<std::int32_t> contacts;        // touching neighbours (walls included) at the last force call
  std::vector<std::int64_t> id;              // stable identity (insertion order)
  std::vector<std::uint8_t> fixed;           // stuck to the adhesive base (§2.5.4)
  int dim = 2;                               // 2 or 3 (set by the Simulation; decides what the files hold)

  std::size_t size() const { return x.size(); }

  void add(std::int64_t gid, double px, double py, double pz, double diameter, double density, double magnetisation) {
    constexpr double pi = 3.14159265358979323846;
    const double r = 0.5 * diameter;
    const double vol = pi * diameter * diameter * diameter / 6.0;
    const double m = density * vol;
    x.push_back(px); y.push_back(py); vx.push_back(0); vy.push_back(0); fx.push_back(0); fy.push_back(0);
    z.push_back(pz); vz.push_back(0); fz.push_back(0);
    w.push_back(0); torque.push_back(0); phi.push_back(0);
    wx.push_back(0); wy.push_back(0); tqx.push_back(0); tqy.push_back(0);
    radius.push_back(r); mass.push_back(m); inv_mass.push_back(1.0 / m);
    const double I = 0.4 * m * r * r;
    inertia.push_back(I); inv_inertia.push_back(1.0 / I);
    moment.push_back(magnetisation * vol);
    ffx.push_back(0); ffy.push_back(0); ffz.push_back(0);
    fn_sum.push_back(0);
    f_wall.push_back(0);
    for (auto* v : {&wall_xi, &wall_xi_lz, &wall_xi_fx, &wall_xi_fy, &wall_xi_bx, &wall_xi_by}) v->push_back(0);
    contacts.push_back(0);
    id.push_back(gid);
    fixed.push_back(0);
  }

  // Remove the grains flagged in `gone`, keeping the order of the rest (deterministic and
  // cache-friendly: neighbours stay near each other in memory).
  void remove_flagged(const std::vector<std::uint8_t>& gone) {
    std::size_t o = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (gone[i]) continue;
      if (o != i) move(i, o);
      ++o;
    }
    resize(o);
  }

 private:
  template <class F>
  void each(F f) {
    f(x); f(y); f(vx); f(vy); f(fx); f(fy); f(z); f(vz); f(fz); f(w); f(torque); f(phi); f(wx); f(wy); f(tqx); f(tqy);
    f(radius); f(mass); f(inv_mass); f(inertia); f(inv_inertia); f(moment); f(ffx); f(ffy); f(ffz); f(fn_sum);
    f(f_wall); f(wall_xi); f(wall_xi_lz); f(wall_xi_fx); f(wall_xi_fy); f(wall_xi_bx); f(wall_xi_by);
    f(contacts); f(id); f(fixed);
  }
  void move(std::size_t from, std::size_t to) {
    each([&](auto& v) { v[to] = v[from]; });
  }
  void resize(std::size_t n) {
    each([&](auto& v) { v.resize(n); });
  }
};

}  // namespace magpile::dem
