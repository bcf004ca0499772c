// Structure-of-arrays state of the 2D grains (thesis §2.5: spheres confined to the x-y plane,
// so each grain keeps the mass rho pi d^3/6 and moment of inertia m d^2/10 of a sphere and
// rotates about z only). Immutable per-grain properties (diameter, mass, moment) sit beside the
// dynamic arrays; per-contact history lives in the contact list, not here.
#pragma once
#include <cstdint>
#include <vector>

namespace magpile::dem {

struct Grains {
  std::vector<double> x, y, vx, vy, fx, fy;  // position (m), velocity (m/s), force (N)
  std::vector<double> w, torque, phi;        // angular velocity about z (rad/s), torque (N m), angle (rad)
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia, moment;  // moment: dipole (A m^2)
  std::vector<double> ffx, ffy;              // far dipole force of the last r-RESPA evaluation (N; MTS only)
  std::vector<double> fn_sum;                // sum of |F_n| over contacts (walls model "fraction")
  std::vector<double> wall_xi;               // static-friction spring of the left-wall contact (history)
  std::vector<std::int32_t> contacts;        // touching neighbours (walls included) at the last force call
  std::vector<std::int64_t> id;              // stable identity (insertion order)
  std::vector<std::uint8_t> fixed;           // stuck to the adhesive base (§2.5.4)

  std::size_t size() const { return x.size(); }

  void add(std::int64_t gid, double px, double py, double diameter, double density, double magnetisation) {
    constexpr double pi = 3.14159265358979323846;
    const double r = 0.5 * diameter;
    const double vol = pi * diameter * diameter * diameter / 6.0;
    const double m = density * vol;
    x.push_back(px); y.push_back(py); vx.push_back(0); vy.push_back(0); fx.push_back(0); fy.push_back(0);
    w.push_back(0); torque.push_back(0); phi.push_back(0);
    radius.push_back(r); mass.push_back(m); inv_mass.push_back(1.0 / m);
    const double I = 0.4 * m * r * r;
    inertia.push_back(I); inv_inertia.push_back(1.0 / I);
    moment.push_back(magnetisation * vol);
    ffx.push_back(0); ffy.push_back(0);
    fn_sum.push_back(0);
    wall_xi.push_back(0);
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
    f(x); f(y); f(vx); f(vy); f(fx); f(fy); f(w); f(torque); f(phi); f(radius); f(mass); f(inv_mass);
    f(inertia); f(inv_inertia); f(moment); f(ffx); f(ffy); f(fn_sum); f(wall_xi); f(contacts); f(id); f(fixed);
  }
  void move(std::size_t from, std::size_t to) {
    each([&](auto& v) { v[to] = v[from]; });
  }
  void resize(std::size_t n) {
    each([&](auto& v) { v.resize(n); });
  }
};

}  // namespace magpile::dem
