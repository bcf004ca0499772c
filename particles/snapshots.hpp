// Snapshots of a DEM run (observables.snapshot_every), written while the run goes, each file
// atomically (a killed run keeps every snapshot it finished):
//  * <base>.snap/NNNNNN.h5   kind dem.snapshot: positions, velocities, spins, radii, fixed flags,
//                            ids and F_net of every grain (docs/hdf5-schema.md);
//  * <base>.snap/NNNNNN.dump the same as a LAMMPS text dump (ITEM: ATOMS id type x y z vx vy vz
//                            radius ...), which OVITO opens as a file sequence;
//  * <base>.snap.xmf         the XDMF index of all snapshots so far (a temporal collection with the
//                            velocity as a vector), which ParaView opens; rewritten after each one.
// A resumed run writes snapshot k again under the same name (the same bits: runs are deterministic).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "particles/grains.hpp"

namespace magpile::dem {

class SnapshotWriter {
 public:
  // base: the run's output without ".h5"; p: the run's parameters, recorded in every file.
  SnapshotWriter(std::string base, Params p);
  // Snapshot `index` (0, 1, ...) at step `step`; f_net per grain (F_v units, NaN where undefined);
  // length, width: the container, for the dump's bounds (width 0 in 2D). times, counts: every
  // snapshot's time and grain count so far (a checkpoint keeps them), for the index.
  void write(std::size_t index, std::int64_t step, const Grains& g, const std::vector<double>& f_net, double length,
             double width, const std::vector<double>& times, const std::vector<double>& counts) const;
  std::string folder() const { return base_ + ".snap"; }
  std::string index_path() const { return base_ + ".snap.xmf"; }

 private:
  std::string name(std::size_t index, const char* ext) const;  // "NNNNNN.h5" or "NNNNNN.dump"
  void write_h5(std::size_t index, double time, const Grains& g, const std::vector<double>& f_net) const;
  void write_dump(std::size_t index, std::int64_t step, const Grains& g, const std::vector<double>& f_net, double length,
                  double width) const;
  void write_index(const std::vector<double>& times, const std::vector<double>& counts) const;

  std::string base_;
  Params params_;
};

}  // namespace magpile::dem
