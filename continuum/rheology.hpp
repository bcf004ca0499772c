// The flow law of the dynamic column (flow_model.hpp), as an interface: what the solver needs from a
// rheology is its yield friction mu_s, its local fluidity g_loc(mu, p) (gamma_dot = g mu), the residual of
// its fluidity equation at one cell, and the fluidity of a given stress state on the whole grid (the steady
// profile and the state at rest).
//
// Why an abstract class rather than a concept + std::variant: the set of rheologies is open. A study or a
// test defines a law in its own file (tests/test_extend_continuum.cpp does) and hands it to the FlowSpec
// without editing a closed variant; the column copies the spec often (the fed grid is rebuilt per rhs call),
// so it holds a shared pointer to an immutable law. The one virtual call per cell is small beside the
// square roots each law evaluates there.
//
// One registry (rheology_registry.cpp) maps the continuum.rheology keyword to each law's parameter block and
// factory; the parameter schema's choice list reads it, so adding a law is its own file plus one registry line
// (docs/continuum.md, "Adding a rheology or an integrator").
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace magpile {
class Params;
class ParamSchema;
}  // namespace magpile

namespace magpile::continuum {

// The fluidity equation's inputs at one cell centre. Neighbours are mirrored at the ends (dg/dz = 0).
struct FluidityCell {
  double mu = 0, p = 0;               // stress ratio |tau| / p and pressure p = sigma_n + c / mu_s [Pa]
  double g = 0, g_up = 0, g_down = 0;  // fluidity here, in the cell above and below [1/s]
  double rho_s = 0, d = 0, dz = 0;     // grain density [kg/m^3], grain diameter and cell width [m]
  bool held = false;                   // static hold: no plastic flow, the local fluidity is 0
};

class Rheology {
 public:
  virtual ~Rheology() = default;
  virtual std::string name() const = 0;  // the continuum.rheology keyword
  // Yield friction: below mu = mu_s the law does not flow; also the mu_s of p = sigma_n + c / mu_s.
  virtual double mu_s() const = 0;
  // Local fluidity g_loc = gamma_dot / mu at stress ratio mu and pressure p [1/s].
  virtual double local_fluidity(double mu, double p, double rho_s, double d) const = 0;
  // F of the fluidity row: 0 = F in the DAE form (IDA), t_g dg/dt = F in the ODE form (CVODE, ARKODE).
  virtual double fluidity_residual(const FluidityCell& c) const = 0;
  // The fluidity that solves F = 0 for cell-centre mu, p on a grid of width dz.
  virtual std::vector<double> fluidity(const std::vector<double>& mu, const std::vector<double>& p, double rho_s,
                                       double d, double dz) const = 0;
  // The same law with its yield friction set to mu_s (the coupling calibrates it from the DEM's alpha_r(0)).
  virtual std::shared_ptr<const Rheology> with_mu_s(double mu_s) const = 0;
  // Throws InputError naming the offending continuum.* key.
  virtual void validate() const {}
};

// A local law: the fluidity equation is g = g_loc (held: g = 0), solved cell by cell.
class LocalRheology : public Rheology {
 public:
  double fluidity_residual(const FluidityCell& c) const override;
  std::vector<double> fluidity(const std::vector<double>& mu, const std::vector<double>& p, double rho_s, double d,
                               double dz) const override;
};

using RheologyPtr = std::shared_ptr<const Rheology>;

struct RheologyEntry {
  std::string name, doc, source;           // keyword, what it is, its citation
  void (*declare)(ParamSchema&);           // the law's own continuum.* keys
  RheologyPtr (*from_params)(const Params&);
};
// Every rheology, in the order of the continuum.rheology choice list (the first is the default).
const std::vector<RheologyEntry>& rheologies();
std::vector<std::string> rheology_names();
// The law continuum.rheology selects, with its constants from p.
RheologyPtr rheology_from_params(const Params& p);
// The default law with its default constants (nonlocal fluidity, Henann & Kamrin's glass beads).
RheologyPtr default_rheology();

}  // namespace magpile::continuum
