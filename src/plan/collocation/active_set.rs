//! The SQP's QP solved on a guessed active set, before clarabel is asked.
//!
//! Near a solution the SQP's consecutive QPs share their active set: the same controls sit on
//! the same bounds, the same clearances bind. On a known active set `W` the QP
//!
//! ```text
//! min q'p + p'Pp / 2   s.t.   A_E p = b_E (zero cone),   b_I - A_I p >= 0 (nonnegative cone)
//! ```
//!
//! is an equality-constrained QP (Nocedal & Wright, *Numerical Optimization*, 2nd ed., 16.1):
//! one solve of the saddle-point system
//!
//! ```text
//! [ P    A_E'  A_W' ] [ p   ]   [ -q  ]
//! [ A_E  0     0    ] [ y   ] = [ b_E ]       z_i = 0 for the inequality rows i outside W
//! [ A_W  0     0    ] [ z_W ]   [ b_W ]
//! ```
//!
//! (clarabel's sign convention: `P p + q + A'z = 0`, `z >= 0` on the nonnegative rows), one
//! LDL' factorisation against the 15-25 of an interior-point solve. Its solution is the QP's
//! when it is primal feasible on the rows outside `W` and dual feasible (`z_W >= 0`): those are
//! the KKT conditions of a convex QP, so a point that passes them is a minimiser, whatever
//! guess led to it. When it does not pass, the active set is corrected as in the primal-dual
//! active-set method (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13(3), 2002: add the violated
//! rows, drop the negative multipliers) a few times; then the caller falls back to clarabel.
//!
//! The saddle-point matrix is factored by clarabel's QDLDL (AMD ordering, once per SQP run: the
//! sparsity is fixed, rows outside `W` keep their place with zero entries and a unit diagonal)
//! with a static regularisation `+-REG` (as clarabel's own KKT solves), removed by iterative
//! refinement against the unregularised system.
//!
//! The same factorisation, with a diagonal metric for P and no objective, gives the least
//! correction onto the set's rows ([`ActiveSet::project`]): the SQP's feasibility restoration.

use clarabel::algebra::CscMatrix;
use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettings};

/// Static regularisation of the saddle-point matrix: clarabel's default
/// `static_regularization_constant`.
const REG: f64 = 1e-8;
/// Iterative refinement steps at most per solve.
const REFINE_STEPS: usize = 6;
/// Active-set corrections tried before giving up.
const MAX_CORRECTIONS: usize = 4;
/// Tolerance of the optimality checks, relative to the data's size: the interior-point
/// solve's own (`qp::settings`, 1e-9).
const TOL: f64 = 1e-9;

/// The saddle-point factorisation of one SQP run's QPs, and the last active set.
pub(crate) struct ActiveSet {
    n: usize,
    m: usize,
    /// Zero-cone rows (always active), the first of the rows.
    n_eq: usize,
    /// Position in the saddle-point matrix's values of each entry of P, of A, of the added
    /// primal diagonal (the columns P has none for), of each row's diagonal.
    p_slot: Vec<usize>,
    a_slot: Vec<usize>,
    extra_diag: Vec<(usize, usize)>,
    row_slot: Vec<usize>,
    values: Vec<f64>,
    all: Vec<usize>,
    ldl: QDLDLFactorisation<f64>,
    /// Inequality rows in the active set (index `i - n_eq`).
    pub active: Vec<bool>,
}

/// A QP solution: the step and every row's multiplier.
pub(crate) struct Solved {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
}

impl ActiveSet {
    /// For QPs with the sparsity of `p` (upper triangle) and `a`, `n_eq` zero-cone rows first,
    /// starting from the active set `active` (of the other rows). `None` when the matrix
    /// cannot be factored symbolically.
    pub(crate) fn new(
        p: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        n_eq: usize,
        active: Vec<bool>,
    ) -> Option<Self> {
        let (n, m) = (p.n, a.m);
        let dim = n + m;
        let mut triplets: Vec<(usize, usize)> = Vec::with_capacity(p.nnz() + a.nnz() + dim);
        let mut has_diag = vec![false; n];
        for (j, diag) in has_diag.iter_mut().enumerate() {
            for &r in &p.rowval[p.colptr[j]..p.colptr[j + 1]] {
                *diag |= r == j;
                triplets.push((r, j));
            }
        }
        for c in 0..n {
            for k in a.colptr[c]..a.colptr[c + 1] {
                triplets.push((c, n + a.rowval[k]));
            }
        }
        let missing: Vec<usize> = (0..n).filter(|j| !has_diag[*j]).collect();
        triplets.extend(missing.iter().map(|&j| (j, j)));
        triplets.extend((n..dim).map(|i| (i, i)));
        let pattern = super::qp::Pattern::new(dim, dim, &triplets);
        let slot = pattern.slot();
        let (np, na) = (p.nnz(), a.nnz());
        let p_slot = slot[..np].to_vec();
        let a_slot = slot[np..np + na].to_vec();
        let extra_diag = missing
            .iter()
            .zip(&slot[np + na..np + na + missing.len()])
            .map(|(&j, &s)| (j, s))
            .collect();
        let row_slot = slot[np + na + missing.len()..].to_vec();
        let mut signs = vec![1_i8; dim];
        signs[n..].fill(-1);
        let settings = QDLDLSettings {
            Dsigns: Some(signs),
            logical: true,
            ..QDLDLSettings::default()
        };
        let csc = pattern.csc;
        let nnz = csc.nnz();
        let ldl = QDLDLFactorisation::new(&csc, Some(settings)).ok()?;
        Some(ActiveSet {
            n,
            m,
            n_eq,
            p_slot,
            a_slot,
            extra_diag,
            row_slot,
            values: vec![0.0; nnz],
            all: (0..nnz).collect(),
            ldl,
            active,
        })
    }

    fn is_active(&self, i: usize) -> bool {
        i < self.n_eq || self.active[i - self.n_eq]
    }

    /// Whether the rows' values `ap` meet `b` to `tol` on every row of the set.
    fn rows_met(&self, ap: &[f64], b: &[f64], tol: f64) -> bool {
        (0..self.m)
            .filter(|&i| self.is_active(i))
            .all(|i| (ap[i] - b[i]).abs() <= tol)
    }

    /// Factors the saddle-point matrix of the current active set (regularised).
    fn factor(&mut self, p: &CscMatrix<f64>, a: &CscMatrix<f64>) -> bool {
        for j in 0..self.n {
            for k in p.colptr[j]..p.colptr[j + 1] {
                let d = if p.rowval[k] == j { REG } else { 0.0 };
                self.values[self.p_slot[k]] = p.nzval[k] + d;
            }
        }
        for &(_, s) in &self.extra_diag {
            self.values[s] = REG;
        }
        for k in 0..a.nnz() {
            let on = self.is_active(a.rowval[k]);
            self.values[self.a_slot[k]] = if on { a.nzval[k] } else { 0.0 };
        }
        for i in 0..self.m {
            let on = self.is_active(i);
            self.values[self.row_slot[i]] = if on { -REG } else { -1.0 };
        }
        self.ldl.update_values(&self.all, &self.values);
        self.ldl.refactor().is_ok() && self.ldl.D.iter().all(|d| d.is_finite())
    }

    /// The unregularised system's residual `rhs - K x` of the current active set.
    fn residual(
        &self,
        p: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        rhs: &[f64],
        x: &[f64],
        out: &mut [f64],
    ) {
        let n = self.n;
        out.copy_from_slice(rhs);
        let (xp, xz) = x.split_at(n);
        let (rp, rz) = out.split_at_mut(n);
        add_symmetric(p, -1.0, xp, rp);
        for c in 0..n {
            for k in a.colptr[c]..a.colptr[c + 1] {
                let (i, v) = (a.rowval[k], a.nzval[k]);
                if self.is_active(i) {
                    rp[c] -= v * xz[i];
                    rz[i] -= v * xp[c];
                }
            }
        }
        for i in 0..self.m {
            if !self.is_active(i) {
                rz[i] += xz[i];
            }
        }
    }

    /// The saddle-point solution of the current active set, refined.
    fn saddle_point(
        &mut self,
        p: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        q: &[f64],
        b: &[f64],
    ) -> Option<Vec<f64>> {
        if !self.factor(p, a) {
            return None;
        }
        let n = self.n;
        let mut rhs = vec![0.0; n + self.m];
        for (r, v) in rhs[..n].iter_mut().zip(q) {
            *r = -v;
        }
        for i in 0..self.m {
            if self.is_active(i) {
                rhs[n + i] = b[i];
            }
        }
        let mut x = rhs.clone();
        self.ldl.solve(&mut x);
        let mut r = vec![0.0; x.len()];
        let mut last = f64::INFINITY;
        for _ in 0..REFINE_STEPS {
            self.residual(p, a, &rhs, &x, &mut r);
            let norm = max_abs(&r);
            if !norm.is_finite() || norm >= 0.5 * last {
                break;
            }
            last = norm;
            self.ldl.solve(&mut r);
            x.iter_mut().zip(&r).for_each(|(xi, di)| *xi += di);
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    /// The QP's solution from the current active set, corrected up to `MAX_CORRECTIONS`
    /// times; `None` when none passes the optimality checks (module doc). On success the
    /// active set is the solution's.
    pub(crate) fn solve(
        &mut self,
        p: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        q: &[f64],
        b: &[f64],
    ) -> Option<Solved> {
        let n = self.n;
        let tol_p = TOL * (1.0 + max_abs(b));
        for _ in 0..=MAX_CORRECTIONS {
            let x = self.saddle_point(p, a, q, b)?;
            let (xp, z) = x.split_at(n);
            // Stationarity `P p + q + A'z` and the rows' values `A p`.
            let mut grad = q.to_vec();
            let mut ap = vec![0.0; self.m];
            add_symmetric(p, 1.0, xp, &mut grad);
            for c in 0..n {
                for k in a.colptr[c]..a.colptr[c + 1] {
                    let (i, v) = (a.rowval[k], a.nzval[k]);
                    grad[c] += v * z[i];
                    ap[i] += v * xp[c];
                }
            }
            let tol_d = TOL * (1.0 + max_abs(q).max(max_abs(z)));
            let stationary = max_abs(&grad) <= tol_d;
            if !stationary || !self.rows_met(&ap, b, tol_p) {
                return None;
            }
            let mut changed = false;
            for i in self.n_eq..self.m {
                let w = i - self.n_eq;
                if self.active[w] && z[i] < -tol_d {
                    self.active[w] = false;
                    changed = true;
                } else if !self.active[w] && b[i] - ap[i] < -tol_p {
                    self.active[w] = true;
                    changed = true;
                }
            }
            if !changed {
                return Some(Solved {
                    x: xp.to_vec(),
                    z: z.to_vec(),
                });
            }
        }
        None
    }

    /// The correction of least `d'Md` (M diagonal, given as `metric` on P's sparsity: zero
    /// off the diagonal) that meets the linearised equalities and the active rows,
    /// `A_E d = b_E`, `A_W d = b_W`, and keeps the other rows `A_I d <= b_I`: Nocedal &
    /// Wright's minimum-norm second-order correction (18.51 with 15.36), in the metric M,
    /// from the last QP's active set, to which the rows it would violate are added (up to
    /// `MAX_CORRECTIONS` times; none is released: the correction is small, and its rows'
    /// multipliers do not matter). `None` when the rows cannot be met (to the optimality
    /// checks' tolerance). The active set is left as it was.
    pub(crate) fn project(
        &mut self,
        metric: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        b: &[f64],
    ) -> Option<Vec<f64>> {
        let n = self.n;
        let saved = self.active.clone();
        let tol_p = TOL * (1.0 + max_abs(b));
        let mut out = None;
        for _ in 0..=MAX_CORRECTIONS {
            let Some(x) = self.saddle_point(metric, a, &vec![0.0; n], b) else {
                break;
            };
            let mut ap = vec![0.0; self.m];
            for (c, xc) in x[..n].iter().enumerate() {
                for k in a.colptr[c]..a.colptr[c + 1] {
                    ap[a.rowval[k]] += a.nzval[k] * xc;
                }
            }
            if !self.rows_met(&ap, b, tol_p) {
                break;
            }
            let mut added = false;
            for i in self.n_eq..self.m {
                let w = i - self.n_eq;
                // Each row to its own size: a bound at zero distance is met to 1e-9.
                if !self.active[w] && b[i] - ap[i] < -TOL * (1.0 + b[i].abs()) {
                    self.active[w] = true;
                    added = true;
                }
            }
            if !added {
                out = Some(x[..n].to_vec());
                break;
            }
        }
        self.active = saved;
        out
    }
}

/// `max_i |v_i|` (0 for an empty slice).
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// `out += alpha P x`, P symmetric given by its upper triangle.
fn add_symmetric(p: &CscMatrix<f64>, alpha: f64, x: &[f64], out: &mut [f64]) {
    for j in 0..p.n {
        for k in p.colptr[j]..p.colptr[j + 1] {
            let (r, v) = (p.rowval[k], alpha * p.nzval[k]);
            out[r] += v * x[j];
            if r != j {
                out[j] += v * x[r];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::collocation::qp::Pattern;
    use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};

    use crate::testing::Rng;

    /// Uniform in [0, 1).
    fn unit(rng: &mut Rng) -> f64 {
        0.5 * (rng.uniform() + 1.0)
    }

    /// A random strictly convex QP with `me` equalities and box bounds on every variable
    /// (two rows each), shaped as the SQP's: P banded, A sparse.
    fn random_qp(rng: &mut Rng, n: usize, me: usize) -> (Pattern, Pattern, Vec<f64>, Vec<f64>) {
        let mut pt = Vec::new();
        let mut pv = Vec::new();
        for j in 0..n {
            if j > 0 {
                pt.push((j - 1, j));
                pv.push(0.3 * (unit(rng) - 0.5));
            }
            pt.push((j, j));
            pv.push(1.0 + unit(rng));
        }
        let mut at = Vec::new();
        let mut av = Vec::new();
        for i in 0..me {
            for c in [i, i + 1, (i * 7 + 3) % n] {
                if !at.contains(&(i, c)) {
                    at.push((i, c));
                    av.push(unit(rng) - 0.5 + if c == i { 2.0 } else { 0.0 });
                }
            }
        }
        // Feasible by construction: the equalities hold at a point inside the box.
        let x0: Vec<f64> = (0..n).map(|_| 0.5 * (unit(rng) - 0.5)).collect();
        let mut b = vec![0.0; me + 2 * n];
        for (&(i, c), v) in at.iter().zip(&av) {
            b[i] += v * x0[c];
        }
        for j in 0..n {
            at.push((me + 2 * j, j));
            av.push(1.0);
            at.push((me + 2 * j + 1, j));
            av.push(-1.0);
            b[me + 2 * j] = 0.3 + 0.5 * unit(rng);
            b[me + 2 * j + 1] = 0.3 + 0.5 * unit(rng);
        }
        let mut p = Pattern::new(n, n, &pt);
        p.fill(&pv);
        let mut a = Pattern::new(me + 2 * n, n, &at);
        a.fill(&av);
        let q = (0..n).map(|_| 2.0 * (unit(rng) - 0.5)).collect();
        (p, a, q, b)
    }

    /// clarabel's solution: step, objective, multipliers and slacks.
    fn clarabel(
        p: &Pattern,
        a: &Pattern,
        q: &[f64],
        b: &[f64],
        me: usize,
    ) -> (Vec<f64>, f64, Vec<f64>, Vec<f64>) {
        let cones = [
            SupportedConeT::ZeroConeT(me),
            SupportedConeT::NonnegativeConeT(a.csc.m - me),
        ];
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-10,
            tol_gap_rel: 1e-10,
            tol_feas: 1e-10,
            ..DefaultSettings::default()
        };
        let mut s = DefaultSolver::new(&p.csc, q, &a.csc, b, &cones, settings).expect("setup");
        s.solve();
        assert_eq!(
            s.solution.status,
            clarabel::solver::SolverStatus::Solved,
            "n {} m {}",
            p.csc.n,
            a.csc.m
        );
        let sol = &s.solution;
        (sol.x.clone(), sol.obj_val, sol.z.clone(), sol.s.clone())
    }

    /// The KKT conditions of the QP at `(x, z)`, checked from scratch: the largest
    /// stationarity, equality, inequality and multiplier-sign violations.
    fn kkt_violation(
        p: &Pattern,
        a: &Pattern,
        q: &[f64],
        b: &[f64],
        me: usize,
        x: &[f64],
        z: &[f64],
    ) -> f64 {
        let (p, a) = (&p.csc, &a.csc);
        let mut grad = q.to_vec();
        let mut ax = vec![0.0; a.m];
        for j in 0..p.n {
            for k in p.colptr[j]..p.colptr[j + 1] {
                let r = p.rowval[k];
                grad[r] += p.nzval[k] * x[j];
                if r != j {
                    grad[j] += p.nzval[k] * x[r];
                }
            }
        }
        for c in 0..a.n {
            for k in a.colptr[c]..a.colptr[c + 1] {
                grad[c] += a.nzval[k] * z[a.rowval[k]];
                ax[a.rowval[k]] += a.nzval[k] * x[c];
            }
        }
        let mut worst = grad.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
        for i in 0..a.m {
            let s = b[i] - ax[i];
            worst = worst.max(if i < me {
                s.abs()
            } else {
                (-s).max(-z[i]).max((s * z[i]).abs())
            });
        }
        worst
    }

    /// From the interior-point solution's active set, one saddle-point solve gives a point
    /// that meets the QP's KKT conditions to 1e-8 (the data's entries are below 3 and the
    /// solver's checks are at 1e-9 relative) and agrees with the interior-point step to 1e-5
    /// (an interior point stopped at a 1e-10 gap is that close to the optimum along weakly
    /// active constraints). From an empty or a partly wrong guess the corrections find the
    /// solution or give up: never a wrong answer. (A guess with both bounds of a variable
    /// active has no solution at all: it is given up at once.)
    #[test]
    fn matches_the_interior_point_solution() {
        let mut rng = Rng(0x5eed_1234_abcd_0001);
        let mut found = [0; 3];
        for trial in 0..40 {
            let (n, me) = (8 + trial % 30, 3 + trial % 5);
            let (p, a, q, b) = random_qp(&mut rng, n, me);
            let (x, _, z, s) = clarabel(&p, &a, &q, &b, me);
            let truth: Vec<bool> = (me..a.csc.m).map(|i| z[i] > s[i]).collect();
            // Every third active row released (a bound the step leaves).
            let released = truth
                .iter()
                .enumerate()
                .map(|(i, t)| *t && i % 3 != 0)
                .collect();
            let guesses = [truth, vec![false; a.csc.m - me], released];
            for (g, guess) in guesses.into_iter().enumerate() {
                let mut set = ActiveSet::new(&p.csc, &a.csc, me, guess).expect("symbolic");
                let Some(sol) = set.solve(&p.csc, &a.csc, &q, &b) else {
                    assert!(
                        g > 0,
                        "trial {trial}: the true active set must solve at once"
                    );
                    continue;
                };
                found[g] += 1;
                let kkt = kkt_violation(&p, &a, &q, &b, me, &sol.x, &sol.z);
                assert!(kkt < 1e-8, "trial {trial} guess {g}: KKT violation {kkt:e}");
                for (u, v) in sol.x.iter().zip(&x) {
                    assert!(
                        (u - v).abs() < 1e-5,
                        "trial {trial} guess {g}: x {u} vs {v}"
                    );
                }
            }
        }
        assert_eq!(found[0], 40);
        // The corrections do recover from wrong guesses, most of the time.
        assert!(found[1] >= 20 && found[2] >= 20, "recovered: {found:?}");
    }

    /// The least correction in a diagonal metric against the closed form
    /// `d = M^-1 A_R' (A_R M^-1 A_R')^-1 b_R` over the equalities and active rows `R`, in
    /// dense arithmetic (nalgebra's LU); then, with one inactive row's bound moved inside the
    /// correction, against the closed form with that row added. These random systems are well
    /// conditioned; the regularised solve is refined until its residual stops halving, so the
    /// two agree to far better than the checks' `TOL` (1e-9 relative; measured: 1e-11).
    #[test]
    fn the_correction_is_the_least_in_its_metric() {
        let mut rng = Rng(0x5eed_0011);
        let mut crossed = 0;
        for trial in 0..20 {
            let (n, me) = (12 + trial % 7, 5 + trial % 4);
            let (p, a, _, b) = random_qp(&mut rng, n, me);
            let mut metric = p.csc.clone();
            let mut weight = vec![0.0; n];
            for (j, w) in weight.iter_mut().enumerate() {
                for k in metric.colptr[j]..metric.colptr[j + 1] {
                    metric.nzval[k] = if metric.rowval[k] == j {
                        *w = 0.5 + 2.0 * unit(&mut rng);
                        *w
                    } else {
                        0.0
                    };
                }
            }
            let closed_form = |rows: &[usize], b: &[f64]| {
                let mut ar = nalgebra::DMatrix::<f64>::zeros(rows.len(), n);
                for c in 0..n {
                    for k in a.csc.colptr[c]..a.csc.colptr[c + 1] {
                        if let Some(r) = rows.iter().position(|&i| i == a.csc.rowval[k]) {
                            ar[(r, c)] = a.csc.nzval[k];
                        }
                    }
                }
                let minv = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                    n,
                    weight.iter().map(|w| 1.0 / w),
                ));
                let br = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&i| b[i]));
                let gram = &ar * &minv * ar.transpose();
                let lambda = gram.lu().solve(&br).expect("full row rank");
                &minv * ar.transpose() * lambda
            };
            let agree = |d: &[f64], reference: &nalgebra::DVector<f64>, what: &str| {
                for (j, v) in d.iter().enumerate() {
                    assert!(
                        (v - reference[j]).abs() <= TOL * (1.0 + reference[j].abs()),
                        "trial {trial}, {what}: d[{j}] = {v} against {}",
                        reference[j]
                    );
                }
            };
            // Every other variable's upper bound active beyond the equalities' leading
            // (diagonally dominant, bidiagonal) columns `0..=me`, so that the active rows are
            // well conditioned (bounds on those columns can make them nearly dependent).
            let active: Vec<bool> = (0..2 * n).map(|w| w % 4 == 0 && w / 2 > me).collect();
            let mut set = ActiveSet::new(&p.csc, &a.csc, me, active.clone()).expect("symbolic");
            let rows: Vec<usize> = (0..a.csc.m).filter(|&i| i < me || active[i - me]).collect();
            let d = set
                .project(&metric, &a.csc, &b)
                .expect("the rows can be met");
            agree(&d, &closed_form(&rows, &b), "given rows");
            assert_eq!(set.active, active, "the active set is left as it was");
            // An upper bound beyond the leading columns, not active, that the correction
            // moves toward: put it halfway, so that the correction crosses it.
            let Some(j) = (me + 1..n).find(|&j| !active[2 * j] && d[j] > 1e-3) else {
                continue;
            };
            let row = me + 2 * j;
            let mut b2 = b.clone();
            b2[row] = 0.5 * d[j];
            let mut rows2 = rows.clone();
            rows2.push(row);
            let expected = closed_form(&rows2, &b2);
            // Only where adding that row alone is the answer (no other row crossed then).
            let crosses_another = (0..n).any(|c| {
                (expected[c] > b2[me + 2 * c] + 1e-9 && me + 2 * c != row)
                    || -expected[c] > b2[me + 2 * c + 1] + 1e-9
            });
            if crosses_another {
                continue;
            }
            let d2 = set
                .project(&metric, &a.csc, &b2)
                .expect("the rows can be met");
            agree(&d2, &expected, "a crossed row added");
            crossed += 1;
        }
        assert!(crossed >= 5, "only {crossed} trials crossed a row");
    }
}
