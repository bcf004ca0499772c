#include "particles/snapshots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"

namespace magpile::dem {

namespace fs = std::filesystem;

SnapshotWriter::SnapshotWriter(std::string base, Params p) : base_(std::move(base)), params_(std::move(p)) {
  std::error_code ec;
  fs::create_directories(folder(), ec);
  if (ec) throw InputError("cannot create the snapshot folder '" + folder() + "': " + ec.message());
}

std::string SnapshotWriter::name(std::size_t index, const char* ext) const {
  char n[32];
  std::snprintf(n, sizeof n, "%06zu.%s", index, ext);
  return n;
}

void SnapshotWriter::write(std::size_t index, std::int64_t step, const Grains& g, const std::vector<double>& f_net,
                           double length, double width, const std::vector<double>& times,
                           const std::vector<double>& counts) const {
  write_h5(index, times.at(index), g, f_net);
  write_dump(index, step, g, f_net, length, width);
  write_index(times, counts);
}

void SnapshotWriter::write_h5(std::size_t index, double time, const Grains& g, const std::vector<double>& f_net) const {
  const std::size_t n = g.size();
  H5Writer w((fs::path(folder()) / name(index, "h5")).string(), "dem.snapshot", &params_);
  std::vector<double> xyz(3 * n), vel(3 * n), spin(3 * n), fixed(n), id(n);
  for (std::size_t i = 0; i < n; ++i) {
    xyz[3 * i] = g.x[i], xyz[3 * i + 1] = g.y[i], xyz[3 * i + 2] = g.z[i];
    vel[3 * i] = g.vx[i], vel[3 * i + 1] = g.vy[i], vel[3 * i + 2] = g.vz[i];
    spin[3 * i] = g.wx[i], spin[3 * i + 1] = g.wy[i], spin[3 * i + 2] = g.w[i];
    fixed[i] = g.fixed[i];
    id[i] = double(g.id[i]);
  }
  w.attr("/", "time_s", time);
  w.attr("/", "index", std::int64_t(index));
  w.dataset("/xyz", xyz, {n, 3}, "m", "positions (z = 0 in 2D)");
  w.dataset("/velocity", vel, {n, 3}, "m s^-1", "velocities");
  w.dataset("/omega", spin, {n, 3}, "rad s^-1", "angular velocities (2D: about z only)");
  w.dataset("/radius", g.radius, "m", "grain radius");
  w.dataset("/fixed", fixed, "1", "1: stuck to the base");
  w.dataset("/id", id, "1", "grain identity");
  w.dataset("/F_net", f_net, "F_v", "F_total / touching neighbours (NaN: no contacts or R = 0)");
  w.commit();
}

void SnapshotWriter::write_dump(std::size_t index, std::int64_t step, const Grains& g, const std::vector<double>& f_net,
                                double length, double width) const {
  double top = 0, rmax = 0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.y[i] + g.radius[i]), rmax = std::max(rmax, g.radius[i]);
  std::ostringstream o;
  o.precision(10);
  // OVITO and LAMMPS read this header; "ff" marks the boundaries as fixed (not periodic).
  o << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << g.size() << "\nITEM: BOX BOUNDS ff ff ff\n"
    << 0.0 << ' ' << length << '\n' << 0.0 << ' ' << std::max(top, rmax) << '\n'
    << (width > 0 ? 0.0 : -rmax) << ' ' << (width > 0 ? width : rmax) << '\n'
    << "ITEM: ATOMS id type x y z vx vy vz radius omegax omegay omegaz fnet\n";
  for (std::size_t i = 0; i < g.size(); ++i)
    o << g.id[i] << ' ' << (g.fixed[i] ? 2 : 1) << ' ' << g.x[i] << ' ' << g.y[i] << ' ' << g.z[i] << ' ' << g.vx[i] << ' '
      << g.vy[i] << ' ' << g.vz[i] << ' ' << g.radius[i] << ' ' << g.wx[i] << ' ' << g.wy[i] << ' ' << g.w[i] << ' '
      << (std::isfinite(f_net[i]) ? f_net[i] : 0.0) << '\n';
  write_file_atomically((fs::path(folder()) / name(index, "dump")).string(), o.str());
}

void SnapshotWriter::write_index(const std::vector<double>& times, const std::vector<double>& counts) const {
  const std::string dir = fs::path(folder()).filename().string();
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n <Domain>\n"
    << "  <Grid Name=\"dem\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const auto n = std::size_t(counts[k]);
    const std::string file = dir + "/" + name(k, "h5");
    auto item = [&](const char* path, const char* dims) {
      std::ostringstream d;
      d << "<DataItem Dimensions=\"" << n << dims << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":"
        << path << "</DataItem>";
      return d.str();
    };
    x << "   <Grid Name=\"t" << k << "\" GridType=\"Uniform\">\n    <Time Value=\"" << times[k] << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">" << item("/xyz", " 3") << "</Geometry>\n";
    for (const char* v : {"velocity", "omega"})
      x << "    <Attribute Name=\"" << v << "\" AttributeType=\"Vector\" Center=\"Node\">" << item((std::string("/") + v).c_str(), " 3")
        << "</Attribute>\n";
    for (const char* a : {"radius", "fixed", "id", "F_net"})
      x << "    <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">" << item((std::string("/") + a).c_str(), "")
        << "</Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomically(index_path(), x.str());
}

}  // namespace magpile::dem
