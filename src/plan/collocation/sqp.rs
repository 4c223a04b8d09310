//! Sequential quadratic programming with an l1 merit function and a backtracking line search
//! (Nocedal & Wright, *Numerical Optimization*, 2nd ed., 18.3 and 18.5; symbols: `z` the
//! variables, `c` the defects, `g >= 0` the clearances, `y`, `nu` their multipliers).
//!
//! - Model Hessian: the exact Hessian of the Lagrangian `T + y.c - nu.g` restricted to each
//!   point's attitude block (the only nonlinear terms of the dynamics), each block projected
//!   on the positive semidefinite cone (eigenvalues clamped at 0), plus a proximal term
//!   `rho diag(1 / s_i^2)` (`s_i` the variable's typical size) that keeps the QP strictly
//!   convex and acts as a trust region: `rho` shrinks after full steps and grows after short
//!   ones.
//! - Elastic mode (Sl1QP, N&W 18.5): the terminal configuration `X_N = X_f` and the
//!   clearances are relaxed in the QP by slacks penalised with `mu`, so that the subproblem is
//!   feasible even when its linearisation at a poor guess is not (the defects themselves can
//!   always be met: the controls are free inside their bounds and D is free).
//! - Merit: `phi = T / T_s + mu (||c||_1 + sum max(0, -g))`, `c` the defects and terminal
//!   error, `mu` kept above 1.5 times the
//!   largest multiplier so that the QP step is a descent direction (N&W 18.36); Armijo
//!   backtracking on `phi`.
//! - Converged when the defects and clearance violations are below `tol_defect` and either the
//!   projected gradient of the Lagrangian (the KKT residual, in scaled variables) is below
//!   `tol_kkt`, or the last step (scaled) or the merit decrease the last QP predicted is below
//!   `tol_step` (the QP's own accuracy, ~1e-9, puts a floor under the KKT residual). A run
//!   that is stationary but not yet feasible (violation up to `RESTORE_MAX_VIOLATION`) is
//!   first made feasible by least corrections ([`Nlp::restore`]), without another QP.
//! - Stopped early, as not converged: stalled at the proximal cap (`STUCK_LIMIT`), or at an
//!   infeasible stationary point (`INFEASIBLE_STALL`); abandoned ([`Failure::Outclassed`])
//!   when nearly converged above a duration another winding reaches.

use super::dynamics::Model;
use super::obstacles::signed_distance;
use super::qp::{Pattern, QpFailure, Rows, Subproblem};
use super::transcription::Transcription;
use crate::ir::Shape;
use nalgebra::{DMatrix, Vector3};
use std::sync::atomic::{AtomicU64, Ordering};

/// Cap of the proximal weight `rho` (the trust region at its smallest).
const RHO_MAX: f64 = 1e8;

/// Largest violation (m, rad, m/s) at which a rejected full step gets a second-order
/// correction: farther from feasibility the correction rarely passes (bridge plan: 7 of 50
/// tries at a violation of 1 or more, 7 of 19 between 0.1 and 1, 95 of 145 below 0.1), and
/// each try is one more QP; without those the plans need 7 % (bridge), 8 % (S1) and 10 %
/// (viaduct) less QP work (interior-point iterations times KKT size), with the same legs.
const SOC_MAX_VIOLATION: f64 = 0.1;

/// Largest violation (m, rad, m/s) at which a stationary run is made feasible by
/// `Nlp::restore` rather than by more SQP iterations, and the corrections it may take.
const RESTORE_MAX_VIOLATION: f64 = 1e-4;
const RESTORE_STEPS: usize = 3;

/// Rejected steps in a row, with `rho` at its cap, after which a run is stalled.
const STUCK_LIMIT: usize = 5;

/// Cap of the elastic penalty's steering (`mu` grows beyond it only with the multipliers).
const MU_MAX: f64 = 1e8;
/// Iterations at the penalty's cap without the violation falling by `STALL_PROGRESS`
/// (relative) after which a run has found an infeasible stationary point, a minimiser of
/// the violation that is not zero (S1 in the piecewise wind, winding 0, on the coarse grid:
/// the violation sits at 10.9 from iteration 6 to 24, the penalty at its cap from 9).
const INFEASIBLE_STALL: usize = 5;
const STALL_PROGRESS: f64 = 1e-3;

/// A run within these violation (m, rad, m/s) and scaled KKT residual is nearly converged:
/// its duration moves by little more. From a coarse optimum, S1's losing windings move by
/// 0.07 % (piecewise wind, k = -1: 16.8898 s at a violation of 1.7e-3 and a residual of
/// 1.2e-3, 16.8783 s at convergence 16 iterations later); `search::OUTCLASS_MARGIN` is 1 %.
const NEARLY_FEASIBLE: f64 = 1e-4;
const NEARLY_STATIONARY: f64 = 1e-2;

/// The nonlinear program of one heading winding and one wind hypothesis.
pub(crate) struct Nlp<'a> {
    pub tr: Transcription,
    pub lb: Vec<f64>,
    pub ub: Vec<f64>,
    /// Variables fixed by the initial configuration.
    pub fixed: Vec<(usize, f64)>,
    /// The terminal state `X_f` (the last point's state, an equality constraint).
    pub terminal: Vec<f64>,
    /// `(point, shape)` pairs kept at `clearance_m`.
    pub clearance: Vec<(usize, &'a Shape)>,
    pub clearance_m: f64,
    /// Altitude of a planar leg, m.
    pub altitude_m: f64,
    /// Typical size of each variable (scaling of the proximal term and of the residuals).
    pub scale: Vec<f64>,
    /// Objective scale T_s, s.
    pub time_scale_s: f64,
}

/// A duration to beat, s, that one run publishes and runs in parallel read (`f64` bits in an
/// atomic; infinite until set).
#[derive(Debug)]
pub(crate) struct Bar(AtomicU64);

impl Bar {
    pub(crate) fn new() -> Self {
        Bar(AtomicU64::new(f64::INFINITY.to_bits()))
    }

    pub(crate) fn set(&self, duration_s: f64) {
        self.0.store(duration_s.to_bits(), Ordering::Relaxed);
    }

    pub(crate) fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Settings<'a> {
    pub max_iterations: usize,
    pub tol_defect: f64,
    pub tol_kkt: f64,
    pub tol_step: f64,
    /// Initial proximal weight `rho`: 1 from a rough guess; small from a point near the
    /// optimum (a coarse grid's solution), whose full steps need no damping.
    pub rho0: f64,
    /// A duration, s, that another winding reaches with a margin (once it is known): the run
    /// is abandoned ([`Failure::Outclassed`]) when nearly converged above it.
    pub abandon_above: Option<&'a Bar>,
}

#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    pub z: Vec<f64>,
    pub iterations: usize,
    pub defect_residual: f64,
    pub kkt_residual: f64,
}

#[derive(Debug, Clone)]
pub(crate) enum Failure {
    Infeasible {
        iteration: usize,
    },
    /// Nearly converged (`NEARLY_FEASIBLE`, `NEARLY_STATIONARY`) to a duration above
    /// `Settings::abandon_above`: this winding cannot win. The point reached.
    Outclassed(Outcome),
    NotConverged(Outcome),
}

impl Nlp<'_> {
    fn position(&self, z: &[f64], p: usize) -> Vector3<f64> {
        let xc = self.tr.x_col(p);
        match self.tr.model {
            Model::Spatial => Vector3::new(z[xc], z[xc + 1], z[xc + 2]),
            Model::Planar => Vector3::new(z[xc], z[xc + 1], self.altitude_m),
        }
    }

    /// Clearances `g` and their position gradients.
    fn clearances(&self, z: &[f64]) -> Vec<(f64, Vector3<f64>)> {
        self.clearance
            .iter()
            .map(|(p, s)| {
                let (d, grad) = signed_distance(s, &self.position(z, *p));
                (d - self.clearance_m, grad)
            })
            .collect()
    }

    fn project(&self, z: &mut [f64]) {
        for (i, v) in z.iter_mut().enumerate() {
            *v = v.clamp(self.lb[i], self.ub[i]);
        }
        for (i, v) in &self.fixed {
            z[*i] = *v;
        }
    }

    fn violation(&self, c: &[f64], g: &[(f64, Vector3<f64>)]) -> (f64, f64) {
        let l1 = c.iter().map(|v| v.abs()).sum::<f64>()
            + g.iter().map(|(v, _)| (-v).max(0.0)).sum::<f64>();
        let inf = c
            .iter()
            .map(|v| v.abs())
            .chain(g.iter().map(|(v, _)| (-v).max(0.0)))
            .fold(0.0, f64::max);
        (l1, inf)
    }

    fn bound_rows(&self) -> Vec<(usize, bool)> {
        let mut fixed = vec![false; self.lb.len()];
        for (i, _) in &self.fixed {
            fixed[*i] = true;
        }
        let mut rows = Vec::new();
        for (i, is_fixed) in fixed.iter().enumerate() {
            if *is_fixed {
                continue;
            }
            if self.ub[i].is_finite() {
                rows.push((i, true));
            }
            if self.lb[i].is_finite() {
                rows.push((i, false));
            }
        }
        rows
    }

    /// A's triplets at `z`: defects, fixed variables, clearances, bounds.
    fn a_triplets(
        &self,
        z: &[f64],
        g: &[(f64, Vector3<f64>)],
        bounds: &[(usize, bool)],
        out: &mut Vec<(usize, usize, f64)>,
    ) {
        out.clear();
        self.tr.jacobian(z, &mut |r, c, v| out.push((r, c, v)));
        let mut row = self.tr.n_defects();
        let xc = self.tr.x_col(self.tr.last_point());
        let nt = self.terminal.len();
        let n = self.tr.n_vars();
        // Terminal rows with their elastic slacks s+ (columns n..n+nt) and s- (n+nt..n+2nt).
        for i in 0..nt {
            out.push((row, xc + i, 1.0));
            out.push((row, n + i, -1.0));
            out.push((row, n + nt + i, 1.0));
            row += 1;
        }
        for (i, _) in &self.fixed {
            out.push((row, *i, 1.0));
            row += 1;
        }
        let dims = if self.tr.model == Model::Spatial {
            3
        } else {
            2
        };
        let t0 = n + 2 * nt;
        for (j, ((p, _), (_, grad))) in self.clearance.iter().zip(g).enumerate() {
            let xc = self.tr.x_col(*p);
            for k in 0..dims {
                out.push((row, xc + k, -grad[k]));
            }
            out.push((row, t0 + j, -1.0));
            row += 1;
        }
        // Slacks are nonnegative.
        for j in 0..2 * nt + self.clearance.len() {
            out.push((row, n + j, -1.0));
            row += 1;
        }
        for (i, upper) in bounds {
            out.push((row, *i, if *upper { 1.0 } else { -1.0 }));
            row += 1;
        }
    }

    /// P's upper-triangle triplets: attitude blocks and the diagonal.
    fn p_triplets(&self, blocks: &[f64], rho: f64, out: &mut Vec<(usize, usize, f64)>) {
        out.clear();
        let (nu, np) = (self.tr.nu(), self.tr.model.npos());
        let n = self.tr.n_vars();
        let prox = |j: usize| rho / (self.scale[j] * self.scale[j]);
        for j in 0..n {
            let in_point = j < self.tr.d_col();
            let local = j % self.tr.stride();
            if in_point && (np..np + nu).contains(&local) {
                let p = j / self.tr.stride();
                let a = local - np;
                let base = j - a;
                for r in 0..=a {
                    let h = blocks[p * nu * nu + r * nu + a];
                    let d = if r == a { prox(j) } else { 0.0 };
                    out.push((base + r, j, h + d));
                }
            } else {
                out.push((j, j, prox(j)));
            }
        }
    }

    /// The convexified attitude blocks of the Lagrangian's Hessian.
    fn hessian_blocks(&self, z: &[f64], y: &[f64]) -> Vec<f64> {
        let nu = self.tr.nu();
        let mut out = vec![0.0; self.tr.points.len() * nu * nu];
        self.tr.attitude_hessians(z, y, &mut |p, h| {
            let m = DMatrix::from_row_slice(nu, nu, h);
            let mut e = m.symmetric_eigen();
            e.eigenvalues.iter_mut().for_each(|v| *v = v.max(0.0));
            let psd = e.recompose();
            for r in 0..nu {
                for c in 0..nu {
                    out[p * nu * nu + r * nu + c] = 0.5 * (psd[(r, c)] + psd[(c, r)]);
                }
            }
        });
        out
    }

    /// Projected gradient of the Lagrangian, scaled: `max_i s_i |r_i|` over free directions.
    fn kkt_residual(&self, z: &[f64], a: &[(usize, usize, f64)], y: &[f64], nu: &[f64]) -> f64 {
        let n = self.tr.n_vars();
        let m = self.n_eq();
        let nfix = self.fixed.len();
        let mut r = vec![0.0; n + 2 * self.terminal.len() + nu.len()];
        r[self.tr.d_col()] = 1.0 / self.time_scale_s;
        for &(row, col, v) in a {
            if row < m {
                r[col] += v * y[row];
            } else if row >= m + nfix && row < m + nfix + nu.len() {
                r[col] += v * nu[row - m - nfix];
            }
        }
        let mut fixed = vec![false; n];
        for (i, _) in &self.fixed {
            fixed[*i] = true;
        }
        let mut worst: f64 = 0.0;
        for i in 0..n {
            if fixed[i] {
                continue;
            }
            let eps = 1e-9 * self.scale[i];
            let ri = if z[i] <= self.lb[i] + eps {
                (-r[i]).max(0.0)
            } else if z[i] >= self.ub[i] - eps {
                r[i].max(0.0)
            } else {
                r[i].abs()
            };
            worst = worst.max(ri * self.scale[i]);
        }
        worst
    }

    /// Number of equality constraints: defects, then the terminal state.
    fn n_eq(&self) -> usize {
        self.tr.n_defects() + self.terminal.len()
    }

    /// Defects and terminal error into `c` (length [`Self::n_eq`]).
    fn equalities(&self, z: &[f64], c: &mut [f64]) {
        let m = self.tr.n_defects();
        self.tr.defects(z, &mut c[..m]);
        let xc = self.tr.x_col(self.tr.last_point());
        for (i, xf) in self.terminal.iter().enumerate() {
            c[m + i] = z[xc + i] - xf;
        }
    }

    fn merit(&self, z: &[f64], mu: f64, c: &mut [f64]) -> f64 {
        self.equalities(z, c);
        let g = self.clearances(z);
        self.tr.total(z) / self.time_scale_s + mu * self.violation(c, &g).0
    }

    /// Largest defect, terminal error or clearance violation at `z`.
    pub(crate) fn infeasibility(&self, z: &[f64]) -> f64 {
        let mut c = vec![0.0; self.n_eq()];
        self.equalities(z, &mut c);
        self.violation(&c, &self.clearances(z)).1
    }

    /// The QP's right-hand side at `z`: `-c` (defects, terminal error), zero (fixed
    /// variables), the clearances, zero (slacks), the distances to the bounds.
    fn fill_b(
        &self,
        z: &[f64],
        c: &[f64],
        g: &[(f64, Vector3<f64>)],
        bounds: &[(usize, bool)],
        b: &mut [f64],
    ) {
        let m = self.n_eq();
        for (i, ci) in c.iter().enumerate() {
            b[i] = -ci;
        }
        let mut row = m;
        for _ in &self.fixed {
            b[row] = 0.0;
            row += 1;
        }
        for (gi, _) in g {
            b[row] = *gi;
            row += 1;
        }
        for _ in 0..2 * self.terminal.len() + self.clearance.len() {
            b[row] = 0.0;
            row += 1;
        }
        for (i, upper) in bounds {
            b[row] = if *upper {
                (self.ub[*i] - z[*i]).max(0.0)
            } else {
                (z[*i] - self.lb[*i]).max(0.0)
            };
            row += 1;
        }
    }

    /// Feasibility restoration at a stationary point that is nearly feasible: up to
    /// `RESTORE_STEPS` least corrections in the variables' scaling (`Subproblem::correction`:
    /// on the last QP's active set and the rows the correction would cross; A kept at `z`, a
    /// chord iteration), each clamped to the bounds and required to halve the violation.
    /// Instead of more QPs: near a solution of a problem with flat directions (S1's
    /// horizontal path does not set its duration) a QP step moves along them by what the
    /// QP's tolerance leaves undetermined, and its full step then fails the merit test on the
    /// quadratic part of the defects (S1 in the piecewise wind, winding +1, fine grid: three
    /// iterations and five QPs from a violation of 3.8e-6 at a residual of 5.6e-7). The
    /// point, its violation and KKT residual (with the last multipliers) when it converges
    /// (`tol_defect`, and `tol_kkt` unless the last step already met `tol_step`).
    fn restore(
        &self,
        sub: &mut Subproblem,
        z: &[f64],
        bounds: &[(usize, bool)],
        (y, nu): (&[f64], &[f64]),
        by_step: bool,
        s: &Settings,
    ) -> Option<(Vec<f64>, f64, f64)> {
        let metric: Vec<f64> = self.scale.iter().map(|v| 1.0 / (v * v)).collect();
        let mut c = vec![0.0; self.n_eq()];
        let mut last_violation = self.infeasibility(z);
        // The corrections move `b` to each corrected point; the QP that follows a failed
        // restoration needs it at `z` again.
        let b_at_z = sub.b.clone();
        let mut z = z.to_vec();
        for _ in 0..RESTORE_STEPS {
            let Some(d) = sub.correction(&metric) else {
                break;
            };
            z.iter_mut().zip(&d).for_each(|(zi, di)| *zi += di);
            self.project(&mut z);
            self.equalities(&z, &mut c);
            let g = self.clearances(&z);
            let viol = self.violation(&c, &g).1;
            if viol <= s.tol_defect {
                let mut a = Vec::new();
                self.a_triplets(&z, &g, bounds, &mut a);
                let kkt = self.kkt_residual(&z, &a, y, nu);
                if kkt <= s.tol_kkt || by_step {
                    return Some((z, viol, kkt));
                }
                break;
            }
            if viol > 0.5 * last_violation {
                break;
            }
            last_violation = viol;
            self.fill_b(&z, &c, &g, bounds, &mut sub.b);
        }
        sub.b = b_at_z;
        None
    }

    /// Runs SQP from `z0` (projected on the bounds first).
    pub(crate) fn solve(&self, z0: Vec<f64>, s: &Settings) -> Result<Outcome, Failure> {
        let n = self.tr.n_vars();
        let m = self.n_eq();
        let nt = self.terminal.len();
        let nc = self.clearance.len();
        let n_qp = n + 2 * nt + nc;
        let mut z = z0;
        self.project(&mut z);
        let bounds = self.bound_rows();
        let rows = Rows {
            defects: m,
            fixed: self.fixed.len(),
            clearance: nc,
            bounds: 2 * nt + nc + bounds.len(),
        };
        let n_rows = m + rows.fixed + rows.clearance + rows.bounds;
        let mut c = vec![0.0; m];
        let mut c_trial = vec![0.0; m];
        let mut y = vec![0.0; m];
        let mut nu = vec![0.0; nc];
        let mut a_trip = Vec::new();
        let mut p_trip = Vec::new();
        let mut qp: Option<Subproblem> = None;
        let (mut mu, mut rho) = (1.0_f64, s.rho0);
        let mut last_step = f64::INFINITY;
        let mut last_decrease = f64::INFINITY;
        // Consecutive rejected steps with the proximal weight at its cap.
        let mut stuck = 0;
        // The violation when the penalty last reached its cap or fell since, and the
        // iterations since.
        let (mut capped_violation, mut flat) = (f64::INFINITY, 0);
        let mut outcome = Outcome {
            z: z.clone(),
            iterations: 0,
            defect_residual: f64::INFINITY,
            kkt_residual: f64::INFINITY,
        };
        for it in 0..=s.max_iterations {
            self.equalities(&z, &mut c);
            let g = self.clearances(&z);
            let (viol, viol_inf) = self.violation(&c, &g);
            self.a_triplets(&z, &g, &bounds, &mut a_trip);
            let kkt = self.kkt_residual(&z, &a_trip, &y, &nu);
            outcome = Outcome {
                z: z.clone(),
                iterations: it,
                defect_residual: viol_inf,
                kkt_residual: kkt,
            };
            let by_step = last_step <= s.tol_step || last_decrease <= s.tol_step;
            let stationary = kkt <= s.tol_kkt || by_step;
            if it > 0 && viol_inf <= s.tol_defect && stationary {
                return Ok(outcome);
            }
            if it == s.max_iterations {
                break;
            }
            if viol_inf <= NEARLY_FEASIBLE
                && kkt <= NEARLY_STATIONARY
                && s.abandon_above.is_some_and(|b| self.tr.total(&z) > b.get())
            {
                return Err(Failure::Outclassed(outcome));
            }
            if mu >= MU_MAX {
                if viol < (1.0 - STALL_PROGRESS) * capped_violation {
                    (capped_violation, flat) = (viol, 0);
                } else {
                    flat += 1;
                    if flat >= INFEASIBLE_STALL {
                        break;
                    }
                }
            }
            let blocks = self.hessian_blocks(&z, &y);
            self.p_triplets(&blocks, rho, &mut p_trip);
            let sub = qp.get_or_insert_with(|| {
                let pp: Vec<_> = p_trip.iter().map(|t| (t.0, t.1)).collect();
                let ap: Vec<_> = a_trip.iter().map(|t| (t.0, t.1)).collect();
                Subproblem::new(
                    Pattern::new(n_qp, n_qp, &pp),
                    Pattern::new(n_rows, n_qp, &ap),
                    vec![0.0; n_qp],
                    rows,
                )
            });
            let pv: Vec<f64> = p_trip.iter().map(|t| t.2).collect();
            let av: Vec<f64> = a_trip.iter().map(|t| t.2).collect();
            sub.p.fill(&pv);
            sub.a.fill(&av);
            sub.q.fill(0.0);
            sub.q[self.tr.d_col()] = 1.0 / self.time_scale_s;
            sub.q[n..].fill(mu);
            self.fill_b(&z, &c, &g, &bounds, &mut sub.b);
            if it > 0 && stationary && viol_inf <= RESTORE_MAX_VIOLATION {
                let restored = self.restore(sub, &z, &bounds, (&y, &nu), by_step, s);
                if let Some((z_r, viol_r, kkt_r)) = restored {
                    return Ok(Outcome {
                        z: z_r,
                        iterations: it,
                        defect_residual: viol_r,
                        kkt_residual: kkt_r,
                    });
                }
            }
            let step = match sub.solve() {
                Ok(step) => step,
                Err(QpFailure::Infeasible) => return Err(Failure::Infeasible { iteration: it }),
                Err(QpFailure::Numerical) => {
                    if rho >= RHO_MAX {
                        // The next QP would be this one again (same z, multipliers, mu, rho).
                        break;
                    }
                    rho = (rho * 10.0).min(RHO_MAX);
                    continue;
                }
            };
            let mu_before = mu;
            let slack: f64 = step.p[n..].iter().map(|v| v.abs()).sum();
            let lam = step
                .y_defects
                .iter()
                .chain(&step.y_clearance)
                .fold(0.0_f64, |a, v| a.max(v.abs()));
            mu = mu.max(1.5 * lam);
            let phi0 = self.tr.total(&z) / self.time_scale_s + mu * viol;
            // Model decrease of the l1 merit: the linearised violation left is the slacks'.
            let dphi = step.p[self.tr.d_col()] / self.time_scale_s - mu * (viol - slack);
            if viol_inf <= s.tol_defect && dphi.abs() <= s.tol_step {
                // Feasible and the QP predicts no decrease: a KKT point (with the QP's
                // multipliers).
                let kkt = self.kkt_residual(&z, &a_trip, &step.y_defects, &step.y_clearance);
                return Ok(Outcome {
                    z: z.clone(),
                    iterations: it + 1,
                    defect_residual: viol_inf,
                    kkt_residual: kkt,
                });
            }
            let mut alpha = 1.0;
            let mut accepted = None;
            let mut direction = step.p.clone();
            for attempt in 0..13 {
                let mut trial: Vec<f64> = z
                    .iter()
                    .zip(&direction)
                    .map(|(a, b)| a + alpha * b)
                    .collect();
                self.project(&mut trial);
                let phi = self.merit(&trial, mu, &mut c_trial);
                if phi <= phi0 + 1e-4 * alpha * dphi.min(0.0) {
                    accepted = Some(trial);
                    break;
                }
                if attempt == 0 && viol_inf <= SOC_MAX_VIOLATION {
                    // Second-order correction (N&W 18.51): re-solve with the defects at the
                    // full step, `J p = J p_full - c(z + p_full)`, and try the corrected step
                    // once at full length before backtracking (against the Maratos effect,
                    // which is a matter near a solution: see `SOC_MAX_VIOLATION`).
                    let mut jp = vec![0.0; m];
                    for &(r, col, v) in &a_trip {
                        if r < m {
                            jp[r] += v * step.p[col];
                        }
                    }
                    for i in 0..m {
                        sub.b[i] = jp[i] - c_trial[i];
                    }
                    if let Ok(soc) = sub.solve() {
                        let mut trial: Vec<f64> =
                            z.iter().zip(&soc.p).map(|(a, b)| a + b).collect();
                        self.project(&mut trial);
                        let phi = self.merit(&trial, mu, &mut c_trial);
                        if phi <= phi0 + 1e-4 * dphi.min(0.0) {
                            direction = soc.p;
                            accepted = Some(trial);
                            break;
                        }
                    }
                }
                alpha *= 0.5;
            }
            // Steering: a QP that needs its slacks asks for a larger penalty.
            if slack > 0.5 * viol && slack > 1e-9 {
                mu = (mu * 3.0).min(MU_MAX);
            }
            match accepted {
                Some(trial) => {
                    stuck = 0;
                    last_step = direction
                        .iter()
                        .zip(&self.scale)
                        .fold(0.0_f64, |a, (p, s)| a.max((alpha * p / s).abs()));
                    last_decrease = (alpha * dphi).abs();
                    z = trial;
                    y = step.y_defects;
                    nu = step.y_clearance;
                    rho = if alpha >= 1.0 {
                        (rho * 0.2).max(1e-8)
                    } else if alpha < 0.25 {
                        (rho * 4.0).min(RHO_MAX)
                    } else {
                        rho
                    };
                }
                None => {
                    // Stalled: nothing moved, and the next QP would be this one again (same
                    // z and multipliers, the penalty unchanged, the proximal weight at its
                    // cap), so would every later iteration: give up now rather than at
                    // `max_iterations`. So too after `STUCK_LIMIT` rejections in a row at the
                    // cap, where only the QP's round-off still moves the multipliers and the
                    // penalty (S1 in the piecewise wind, winding 0: 90 such iterations).
                    if rho >= RHO_MAX {
                        stuck += 1;
                        let unchanged =
                            mu <= mu_before && y == step.y_defects && nu == step.y_clearance;
                        if unchanged || stuck >= STUCK_LIMIT {
                            break;
                        }
                    }
                    // The multipliers still carry the curvature the next QP needs.
                    y = step.y_defects;
                    nu = step.y_clearance;
                    rho = (rho * 10.0).min(RHO_MAX);
                }
            }
        }
        Err(Failure::NotConverged(outcome))
    }
}
