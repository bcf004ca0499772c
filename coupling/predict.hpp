// The continuum as a forecast of the DEM: calibrated once at R = 0, it predicts alpha_r, lambda and the
// failure depth at every R of a 2D sweep (the realisation means of the results ledger), with no parameter
// refitted beyond R = 0. The column is the time-averaged creep column of continuum/creep_column.hpp.
//
// Inputs measured by the DEM, per R: the cohesive stress profile sigma_c(z) = kappa(z) R phi rho g d with
// kappa(z) = -F_net(z) / F_v of that R's piles (negative where contacts repel: coupling/kappa_probe.hpp) (§4.2.6, Fig 4.12: the surface layer and the base are not the
// bulk), the solid fraction phi and the pile height H at x = L/4.
// Calibration at R = 0 only: the creep column's parameters are fitted by weighted least squares
// (slip::least_squares, Levenberg-Marquardt, finite-difference Jacobian over column solves) to the R = 0
// piles' time-averaged speed v(z) over 0 <= z <= 0.8 H, each at its own alpha_r(0) and H. One zero-field
// condition does NOT identify the nonlocal amplitude A: with no cohesion mu is the same at every depth, and
// the profile depends on A and mu_s only through xi_0 = A d / sqrt(mu_s - tan alpha_r(0))
// (continuum/creep_column.hpp's closed form). With one condition A is therefore a run-time choice (default
// Henann & Kamrin's 0.48) and mu_s and g_s are fitted; with zero-field piles at other feed rates as well
// (studies/feed_r0.toml: a faster feed steepens the heap, so tan alpha_r(0) differs) A and mu_s are fitted
// together, with one surface fluidity g_s per feed rate. Only where their angles differ enough does that fit
// identify A: when it leaves A with a relative error above kMaxRelativeAError (or a singular covariance),
// the calibration falls back to the fixed A and says so (CreepCalibration::A_note).
// b does not enter while mu < mu_s everywhere.
// Prediction at R > 0:
//   alpha_r(R)  the tilt at which the column carries the R = 0 column's flux q_0: every pile is fed at the same
//               rate (one grain per insert.interval steps), so in steady state the same flux passes x = L/4
//               whatever R is; cohesion lowers mu(z) and slows the creep, and the heap steepens until it
//               carries the feed again;
//   lambda(R)   the one decay-length definition (slipmodel/decay_length.hpp, unweighted) of the predicted
//               v(z) at that tilt, over 0 <= z <= 0.8 H;
//   failure     the depth where the predicted v first falls to 0.1 v(0) (as the DEM's is read).
// Errors: the DEM's are the realisations' sems; the prediction's propagate the calibration's covariance
// (mu_s, ln g_s) by finite differences. Verdicts are three-valued (slipmodel/ensemble.hpp) against the
// tolerances of the continuum-prediction targets: lambda within 30 % of the DEM's, failure depth within 3 d,
// d alpha/dR within 0.1 deg per unit R.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::coupling {

// One sweep point of a DEM ensemble: realisation means and their sems (NaN where no realisation has it).
struct EnsemblePoint {
  double R = 0;
  int n = 0;  // realisations
  double alpha_deg = 0, alpha_err = 0;
  double lambda_d = 0, lambda_err = 0;
  double failure_d = 0, failure_err = 0;
  double H_d = 0;  // pile height at x = L/4 [d]
  double phi = 0;  // solid fraction of the column's bulk
  std::vector<double> height_norm, kappa;             // -F_net / F_v per normalised height (0: base, 1: surface)
  std::vector<double> depth_d, speed, speed_err;      // time-averaged speed at x = L/4 [d], [m/s], [m/s]
  // 3D piles between front and back walls (thesis §4.3): the gap, the grain-wall friction and the wall
  // layer's transverse magnetic force F_a / F_v (towards the bulk +, the DEM's realisation mean).
  double wall_gap_d = 0;      // W [d]; 0: no side walls (2D)
  double wall_friction = 0;   // mu_w
  double wall_pull_Fv = NAN;  // F_a / F_v
  // The wall layer's packing (the bins next to the walls across the width, studies/wall_layer.hpp) in the
  // surface layer and the bulk, against the sweep's zero-field point's: the fraction of wall contacts left
  // (PredictOptions::wall_contacts). NaN: not measured.
  double wall_contact_surface = NAN, wall_contact_bulk = NAN;
  // alpha_r(0) - alpha_r(R) taken per base pile (the zero-field and this point's runs continuing the same piles;
  // the studies' matched contrasts): the DEM's dip without the scatter between base piles. NaN: not paired.
  double drop_from_zero_deg = NAN, drop_from_zero_err = NAN;
};

// A 3D point whose side walls rub (a gap and wall friction): the column's wall terms act on it.
inline bool rubbing_walls(const EnsemblePoint& p) { return p.wall_gap_d > 0 && p.wall_friction > 0; }

struct Grains {
  double d = 0.8e-3, rho = 7500, g = 9.81;  // diameter [m], density [kg/m^3], gravity [m/s^2]
};

inline constexpr double kMaxRelativeAError = 0.5;

struct PredictOptions {
  double A = 0.48;              // nonlocal amplitude: fixed, or the fit's start when zero-field piles at other feeds are given
  bool fit_A = true;            // fit A when the calibration has more than one zero-field condition
  double b = 0.9377;            // rate coefficient of g_loc (enters only where mu > mu_s)
  bool depth_resolved_kappa = true;  // false: kappa(z) replaced by its bulk mean over 0.2-0.8 of the height
  bool flux_balance = true;          // false: alpha_r(R) taken from the DEM (lambda and failure at the DEM's tilt)
  double lambda_tol_rel = 0.3, failure_tol_d = 3.0, slope_tol = 0.1;
  double slope_R_min = 2.0;     // d alpha/dR over R >= this (thesis §4.2.4: non-linear below R = 2)
  int cells = 200;
  // Side walls (3D points; continuum/creep_column.hpp): Jop et al.'s sidewall friction with Janssen's ratio K,
  // and the wall layer's magnetic pull sigma_a = (F_a / F_v) R phi rho g d (continuum::wall_suction_stress, one
  // wall contact per grain of the wall layer, as the static column's).
  bool side_walls = true;       // false: the 1D column without walls (the ablation)
  double wall_ratio = 1.0;      // K: fixed (Jop et al. take 1), or the fit's start
  bool fit_wall_ratio = false;  // fit K with mu_s and g_s to the R = 0 profile of a sweep with side walls
  bool wall_pull = true;        // false: the walls' normal stress without the magnetic pull
  // true: the walls' stress scaled by the DEM's wall contacts left at each R (EnsemblePoint::wall_contact_*,
  // the surface value at depth 1 d, the bulk's at H / 2, continuum/creep_column.hpp's c_w(z)) instead of the
  // pull (the ablation row "the DEM's wall contacts").
  bool wall_contacts = false;
  double dip_tol_deg = 1.0;     // the dip alpha_r(0) - alpha_r(R_min) compared within this
};

// One zero-field condition of the calibration: the DEM's angle, height and lambda, the fitted column's.
struct ZeroFieldFit {
  std::string label;               // "sweep" (the predicted sweep's own R = 0 point) or the other study's point
  double alpha0_deg = 0, H0_d = 0, dem_lambda_d = 0, dem_lambda_err = 0;
  double g_s = 0, ln_g_s_err = 0;  // surface fluidity [1/s] and the error of its logarithm
  double xi0_d = 0;                // A / sqrt(mu_s - tan alpha0)
  double lambda_d = 0;             // the fitted column's lambda (the one definition)
};

struct CreepCalibration {
  double alpha0_deg = 0, H0_d = 0;  // the sweep's own R = 0 point
  double mu_s = 0, mu_s_err = 0;
  double A = 0, A_err = 0;          // A_err = 0: A was fixed
  bool A_fitted = false;
  std::string A_note;               // why A was fixed although zero-field conditions were given
  double g_s = 0, ln_g_s_err = 0;   // of the sweep's own R = 0 point
  double xi0_d = 0;                 // its A / sqrt(mu_s - tan alpha0)
  bool walls = false;               // the column has side walls
  double K = 0, K_err = 0;          // their Janssen ratio (K_err = 0: fixed)
  double reduced_chi2 = 0;
  bool singular = false;            // the covariance is singular: the prediction's errors are unknown
  int points = 0;                   // depths fitted, all conditions
  double flux0 = 0;                 // q_0 [m^2/s] of the calibrated column at the sweep's feed
  std::vector<ZeroFieldFit> conditions;  // the sweep's own first
};

struct PredictedPoint {
  double R = 0;
  double alpha_deg = 0, alpha_err = 0;    // flux balance (or the DEM's)
  double lambda_d = 0, lambda_err = 0;
  double failure_d = 0, failure_err = 0;
  std::string lambda_note;                // why lambda is missing, when it is
  std::string lambda_verdict, failure_verdict;
  std::vector<double> depth_d, speed;     // predicted v(z) [d], [m/s]
};

struct Prediction {
  PredictOptions opts;
  CreepCalibration cal;
  std::vector<EnsemblePoint> dem;        // sorted by R
  std::vector<PredictedPoint> points;    // the same R
  double slope = 0, slope_err = 0;       // predicted d alpha/dR over R >= slope_R_min
  double dem_slope = 0, dem_slope_err = 0, dem_slope_chi2 = 0;
  std::string slope_verdict;
  // 3D: the dip alpha_r(0) - alpha_r(R_min), R_min the R > 0 of the DEM's lowest mean alpha_r (thesis
  // Figs 4.24-4.25: R = 1.5), the continuum's at the same R; NaN without side walls.
  double dip_R = NAN, dem_dip = NAN, dem_dip_err = NAN, dip = NAN, dip_err = NAN;
  std::string dip_verdict;
};

// A column's packing, grains and height from one sweep point: the fields a continuum column (CreepColumn,
// ColumnSpec) shares with the DEM.
template <class Column>
void set_column_of_point(Column& c, const EnsemblePoint& pt, const Grains& gr) {
  c.phi = pt.phi;
  c.rho = gr.rho;
  c.g = gr.g;
  c.d = gr.d;
  c.H = pt.H_d * gr.d;
}

// The bulk of kappa(z): its mean over 0.2-0.8 of the height (Fig 4.12's bulk, as coupling/calibration.hpp);
// 0 without magnetic data.
double bulk_kappa(const EnsemblePoint& pt);

// dem: the sweep (it must hold R = 0). zero_field: R = 0 piles at other feed rates (may be empty; their
// labels name them). InputError (naming the field) without an R = 0 point, with a profile too short to fit,
// with a zero_field point at R != 0, or with options out of range.
Prediction predict(const std::vector<EnsemblePoint>& dem, const Grains& grains, const PredictOptions& opts,
                   const std::vector<EnsemblePoint>& zero_field = {}, const std::vector<std::string>& zero_field_labels = {});

// The ablation: the prediction with one ingredient changed per row (A fixed at other values, one zero-field
// condition only, kappa(z) or constant kappa, the flux balance or the DEM's tilt), each recalibrated at R = 0;
// the summary numbers of each row.
nlohmann::json ablation(const std::vector<EnsemblePoint>& dem, const Grains& grains, const PredictOptions& base,
                        const std::vector<EnsemblePoint>& zero_field = {}, const std::vector<std::string>& zero_field_labels = {});

nlohmann::json to_json(const Prediction& p);
std::string prediction_markdown(const Prediction& p);
// Why zero-field conditions leave the nonlocal amplitude A unidentified, for the calibration's note. The column's
// decay length xi = A d / sqrt(mu_s - tan alpha) rises with the angle for every A and mu_s: conditions whose DEM
// lambda falls as tan alpha_r(0) rises (a line fit, 2 sigma with the scatter) are outside the column, not
// short of leverage; otherwise their angles differ too little.
std::string why_A_unidentified(const std::vector<const EnsemblePoint*>& conds);
// Its first part: the calibration and the table of zero-field conditions (the column at each one's tilt).
std::string calibration_markdown(const Prediction& p);
std::string ablation_markdown(const nlohmann::json& rows);

}  // namespace magpile::coupling
