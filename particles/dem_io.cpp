#include "particles/dem_io.hpp"

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/provenance.hpp"

namespace magpile::dem {

void write_configuration(H5Writer& w, const std::string& group, const Grains& g, bool dynamics) {
  const std::string p = group + "/";
  std::vector<double> d(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) d[i] = 2.0 * g.radius[i];
  w.dataset(p + "x", g.x, "m", "horizontal position");
  w.dataset(p + "y", g.y, "m", "height");
  w.dataset(p + "vx", g.vx, "m s^-1", "horizontal velocity");
  w.dataset(p + "vy", g.vy, "m s^-1", "vertical velocity");
  w.dataset(p + "omega", g.w, "rad s^-1", "angular velocity about z");
  w.dataset(p + "phi", g.phi, "rad", "rotation angle about z");
  w.dataset(p + "diameter", d, "m", "grain diameter");
  w.dataset_int(p + "fixed", std::vector<std::int64_t>(g.fixed.begin(), g.fixed.end()), {g.size()}, "1",
                "1: stuck to the adhesive base");
  w.dataset_int(p + "id", g.id, {g.size()}, "1", "grain identity (insertion order)");
  if (g.dim == 3) {
    w.dataset(p + "z", g.z, "m", "transverse position (0: front wall)");
    w.dataset(p + "vz", g.vz, "m s^-1", "transverse velocity");
    w.dataset(p + "omega_x", g.wx, "rad s^-1", "angular velocity about x");
    w.dataset(p + "omega_y", g.wy, "rad s^-1", "angular velocity about y");
  }
  if (dynamics && g.dim == 3) {
    w.dataset(p + "fz", g.fz, "N", "force z");
    w.dataset(p + "torque_x", g.tqx, "N m", "torque about x");
    w.dataset(p + "torque_y", g.tqy, "N m", "torque about y");
    w.dataset(p + "ffz", g.ffz, "N", "far dipole force z of the last r-RESPA evaluation (0 without MTS)");
    w.dataset(p + "f_wall", g.f_wall, "N", "normal force on the front/back walls at the last force call");
    w.dataset(p + "wall_xi_lz", g.wall_xi_lz, "m", "static-friction spring of the left-wall contact, z");
    w.dataset(p + "wall_xi_fx", g.wall_xi_fx, "m", "static-friction spring of the front-wall contact, x");
    w.dataset(p + "wall_xi_fy", g.wall_xi_fy, "m", "static-friction spring of the front-wall contact, y");
    w.dataset(p + "wall_xi_bx", g.wall_xi_bx, "m", "static-friction spring of the back-wall contact, x");
    w.dataset(p + "wall_xi_by", g.wall_xi_by, "m", "static-friction spring of the back-wall contact, y");
  }
  if (dynamics) {
    w.dataset(p + "fx", g.fx, "N", "force x");
    w.dataset(p + "fy", g.fy, "N", "force y");
    w.dataset(p + "torque", g.torque, "N m", "torque about z");
    w.dataset(p + "wall_xi", g.wall_xi, "m", "static-friction spring of the left-wall contact");
    w.dataset(p + "ffx", g.ffx, "N", "far dipole force x of the last r-RESPA evaluation (0 without MTS)");
    w.dataset(p + "ffy", g.ffy, "N", "far dipole force y of the last r-RESPA evaluation (0 without MTS)");
  }
  w.attr(group, "count", std::int64_t(g.size()));
}

void read_configuration(const H5Reader& r, const std::string& group, Simulation& sim, bool dynamics) {
  const std::string p = group + "/";
  const auto x = r.doubles(p + "x"), y = r.doubles(p + "y"), vx = r.doubles(p + "vx"), vy = r.doubles(p + "vy");
  const auto w = r.doubles(p + "omega"), phi = r.doubles(p + "phi"), d = r.doubles(p + "diameter");
  const auto fixed = r.ints(p + "fixed"), id = r.ints(p + "id");
  const std::size_t n = x.size();
  for (const auto* v : {&y, &vx, &vy, &w, &phi, &d})
    if (v->size() != n) throw InputError("file '" + r.path() + "': " + group + " datasets differ in length");
  if (fixed.size() != n || id.size() != n) throw InputError("file '" + r.path() + "': " + group + " datasets differ in length");
  Grains& g = sim.grains();
  const auto& c = sim.config();
  const bool file3 = r.exists(p + "z");
  if (file3 != (c.dim == 3))
    throw InputError("file '" + r.path() + "': " + group + " holds a " + (file3 ? "3D" : "2D") + " configuration but the run has sim.dimension = " +
                     std::to_string(c.dim));
  // Reads a per-grain dataset of the 3D layout, checked for length.
  auto third = [&](const std::string& name) {
    auto v = r.doubles(p + name);
    if (v.size() != n) throw InputError("file '" + r.path() + "': " + group + " datasets differ in length");
    return v;
  };
  const std::vector<double> zero(n, 0.0);
  const auto z = file3 ? third("z") : zero, vz = file3 ? third("vz") : zero;
  const auto wxs = file3 ? third("omega_x") : zero, wys = file3 ? third("omega_y") : zero;
  std::int64_t next = sim.next_id();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(d[i] > 0)) throw InputError("file '" + r.path() + "': grain " + std::to_string(id[i]) + " has diameter " + std::to_string(d[i]));
    g.add(id[i], x[i], y[i], z[i], d[i], c.density, c.magnetisation);
    g.vz.back() = vz[i]; g.wx.back() = wxs[i]; g.wy.back() = wys[i];
    g.vx.back() = vx[i]; g.vy.back() = vy[i]; g.w.back() = w[i]; g.phi.back() = phi[i];
    g.fixed.back() = std::uint8_t(fixed[i] != 0);
    next = std::max(next, id[i] + 1);
  }
  if (dynamics) {
    const std::size_t o = g.size() - n;
    const auto fx = r.doubles(p + "fx"), fy = r.doubles(p + "fy"), tq = r.doubles(p + "torque"), wx = r.doubles(p + "wall_xi");
    for (std::size_t i = 0; i < n; ++i) {
      g.fx[o + i] = fx[i]; g.fy[o + i] = fy[i]; g.torque[o + i] = tq[i]; g.wall_xi[o + i] = wx[i];
    }
    if (file3) {
      const std::pair<const char*, std::vector<double>*> f3[] = {
          {"fz", &g.fz}, {"torque_x", &g.tqx}, {"torque_y", &g.tqy}, {"ffz", &g.ffz}, {"f_wall", &g.f_wall},
          {"wall_xi_lz", &g.wall_xi_lz}, {"wall_xi_fx", &g.wall_xi_fx}, {"wall_xi_fy", &g.wall_xi_fy},
          {"wall_xi_bx", &g.wall_xi_bx}, {"wall_xi_by", &g.wall_xi_by}};
      for (const auto& [name, dst] : f3) {
        const auto v = third(name);
        for (std::size_t i = 0; i < n; ++i) (*dst)[o + i] = v[i];
      }
    }
    if (r.exists(p + "ffx")) {  // checkpoints written before multiple time stepping have none
      const auto ffx = r.doubles(p + "ffx"), ffy = r.doubles(p + "ffy");
      if (ffx.size() != n || ffy.size() != n) throw InputError("file '" + r.path() + "': " + group + " datasets differ in length");
      for (std::size_t i = 0; i < n; ++i) { g.ffx[o + i] = ffx[i]; g.ffy[o + i] = ffy[i]; }
    }
  }
  sim.set_next_id(next);
}

void write_checkpoint(const std::string& path, const Params& p, const Simulation& sim, Observer& obs, RunCost cost) {
  H5Writer w(path, "dem.checkpoint", &p);
  write_configuration(w, "/state", sim.grains(), true);
  w.attr("/state", "step", sim.steps());
  w.attr("/state", "inserted", sim.inserted());
  w.attr("/state", "removed", sim.removed());
  w.attr("/state", "next_id", sim.next_id());
  w.attr("/state", "insert_pending", sim.insert_owed());  // insertions owed (0/1 unless insert.catch_up)
  w.attr("/state", "rng", sim.rng_state());
  w.attr("/state", "wall_s", cost.wall_s);
  w.attr("/state", "cpu_s", cost.cpu_s);
  w.attr("/state", "segments", cost.segments.dump());
  const auto h = sim.history();
  w.dataset_int("/state/history/a", h.a, {h.a.size()}, "1", "grain id of each static-friction spring");
  w.dataset_int("/state/history/b", h.b, {h.b.size()}, "1", "other grain id");
  w.dataset("/state/history/xi", h.xi, "m", "tangential spring extension (3D: x, y, z per pair)");
  for (auto& [name, v] : obs.fields()) w.dataset("/observer/" + name, *v, "mixed", "observer state");
  w.commit();
}

RunCost read_checkpoint(const std::string& path, Simulation& sim, Observer& obs) {
  H5Reader r(path);
  if (r.attr_string("/", "kind") != "dem.checkpoint")
    throw InputError("--resume " + path + ": not a DEM checkpoint (kind '" + r.attr_string("/", "kind") + "')");
  read_configuration(r, "/state", sim, true);
  Simulation::History h;
  h.a = r.ints("/state/history/a");
  h.b = r.ints("/state/history/b");
  h.xi = r.doubles("/state/history/xi");
  for (auto& [name, v] : obs.fields()) {
    if (name == "pd_n" && !r.exists("/observer/pd_n")) continue;  // older checkpoints: after_restore rebuilds it
    if (name == "alpha_full" && !r.exists("/observer/alpha_full")) continue;  // older checkpoints: padded with NaN
    *v = r.doubles("/observer/" + name);
  }
  obs.after_restore();
  sim.restore(r.attr_int("/state", "step"), r.attr_int("/state", "inserted"), r.attr_int("/state", "removed"),
              r.attr_int("/state", "next_id"), r.attr_int("/state", "insert_pending"), r.attr_string("/state", "rng"), h);
  RunCost cost;
  if (r.has_attr("/state", "wall_s")) cost.wall_s = r.attr_double("/state", "wall_s");
  if (r.has_attr("/state", "cpu_s")) cost.cpu_s = r.attr_double("/state", "cpu_s");
  if (r.has_attr("/state", "segments")) cost.segments = nlohmann::json::parse(r.attr_string("/state", "segments"));
  return cost;
}

nlohmann::json run_segments(const RunCost& earlier, std::int64_t from, std::int64_t to) {
  nlohmann::json s = earlier.segments;
  const Provenance& prov = provenance();
  s.push_back({{"git_commit", prov.git_commit},
               {"git_dirty", prov.git_dirty},
               {"simd_target", prov.simd_target},
               {"cpu_model", prov.cpu_model},
               {"from_step", from},
               {"to_step", to}});
  return s;
}

Params params_from_file(const H5Reader& r, const ParamSchema& schema) {
  const auto j = r.parameters_json();
  Params p(schema);
  for (const auto& s : schema.specs()) {
    if (!j.contains(s.key)) continue;  // a key added since the file was written keeps its default
    const auto& v = j.at(s.key).at("value");
    switch (s.type) {
      case ParamType::Real: p.set_value(s.key, v.get<double>(), r.path()); break;
      case ParamType::Integer: p.set_value(s.key, v.get<long long>(), r.path()); break;
      case ParamType::Boolean: p.set_value(s.key, v.get<bool>(), r.path()); break;
      case ParamType::Choice:
      case ParamType::Text: p.set_value(s.key, v.get<std::string>(), r.path()); break;
      case ParamType::Vector3: {
        const auto a = v.get<std::vector<double>>();
        if (a.size() != 3) throw InputError("file '" + r.path() + "': parameter " + s.key + " is not a 3-vector");
        p.set_value(s.key, Vec3{a[0], a[1], a[2]}, r.path());
        break;
      }
    }
  }
  return p;
}

}  // namespace magpile::dem
