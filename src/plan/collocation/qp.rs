//! The convex subproblem of one SQP iteration, a sparse QP solved by clarabel:
//!
//! ```text
//! min  q'p + p'P p / 2
//! s.t. J p = -c                  (linearised defects; zero cone)
//!      p_i = 0, i fixed          (boundary configurations; zero cone)
//!      g + G p >= 0              (linearised clearance; nonnegative cone)
//!      lb - z <= p <= ub - z     (state, control and duration bounds; nonnegative cone)
//! ```
//!
//! The sparsity of P and A is the same at every iteration: the solver is set up once and its
//! data updated in place (clarabel's `update_P/q/A/b`, which requires presolve and
//! zero-dropping off); q too, since the elastic penalty `mu` changes between
//! iterations. Before clarabel, the QP is tried on the previous solution's active set
//! ([`super::active_set`]): one factorisation instead of an interior-point solve when the
//! set has not changed, and a solution only when it passes the QP's KKT conditions. On that
//! set too, [`Subproblem::correction`] gives the least correction onto the linearised
//! constraints that the SQP's feasibility restoration takes.

use super::active_set::ActiveSet;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// A sparse matrix whose values are filled in a fixed triplet order.
#[derive(Debug, Clone)]
pub(crate) struct Pattern {
    pub csc: CscMatrix<f64>,
    /// Position in `csc.nzval` of the i-th triplet.
    slot: Vec<usize>,
}

impl Pattern {
    /// From `(row, col)` triplets without duplicates.
    pub(crate) fn new(m: usize, n: usize, triplets: &[(usize, usize)]) -> Self {
        let mut order: Vec<usize> = (0..triplets.len()).collect();
        order.sort_by_key(|&i| (triplets[i].1, triplets[i].0));
        let mut colptr = vec![0; n + 1];
        let mut rowval = Vec::with_capacity(triplets.len());
        let mut slot = vec![0; triplets.len()];
        for (k, &i) in order.iter().enumerate() {
            let (r, c) = triplets[i];
            colptr[c + 1] += 1;
            rowval.push(r);
            slot[i] = k;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        let nnz = rowval.len();
        Pattern {
            csc: CscMatrix::new(m, n, colptr, rowval, vec![0.0; nnz]),
            slot,
        }
    }

    /// Position in `csc.nzval` of each triplet, in the order given.
    pub(crate) fn slot(&self) -> &[usize] {
        &self.slot
    }

    /// Writes the values, given in the triplet order.
    pub(crate) fn fill(&mut self, values: &[f64]) {
        for (i, v) in values.iter().enumerate() {
            self.csc.nzval[self.slot[i]] = *v;
        }
    }
}

/// Row counts of the constraint blocks, in order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rows {
    pub defects: usize,
    pub fixed: usize,
    pub clearance: usize,
    /// The elastic slacks' rows `-s <= 0` first (one per slack column, in column order: the
    /// slacks are the columns after the NLP's variables), then the variables' bounds.
    pub bounds: usize,
}

/// What clarabel returned: the step and the multipliers of the defect and clearance rows.
#[derive(Debug, Clone)]
pub(crate) struct Step {
    pub p: Vec<f64>,
    pub y_defects: Vec<f64>,
    pub y_clearance: Vec<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum QpFailure {
    Infeasible,
    Numerical,
}

pub(crate) struct Subproblem {
    pub p: Pattern,
    pub a: Pattern,
    pub q: Vec<f64>,
    pub b: Vec<f64>,
    rows: Rows,
    solver: Option<DefaultSolver<f64>>,
    /// The saddle-point solver on the last QP's active set (`active_set`), tried first.
    active: Option<ActiveSet>,
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        // At the SQP's defect tolerance: a tighter QP buys nothing (the next linearisation
        // corrects it) and costs interior-point iterations on the degenerate late QPs.
        tol_gap_abs: 1e-9,
        tol_gap_rel: 1e-9,
        tol_feas: 1e-9,
        max_iter: 60,
        // No iterative refinement of the KKT solves: on these quasi-definite systems, with
        // clarabel's static regularisation 1e-8, the refined steps change the plans by < 1e-9
        // relative (the bridge's total flight time moves by 8e-12 s) and the refinement was a
        // quarter of the QP time (bridge plan, single thread: 6.5 s -> 4.9 s of clarabel).
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    }
}

impl Subproblem {
    pub(crate) fn new(p: Pattern, a: Pattern, q: Vec<f64>, rows: Rows) -> Self {
        let m = a.csc.m;
        Subproblem {
            p,
            a,
            q,
            b: vec![0.0; m],
            rows,
            solver: None,
            active: None,
        }
    }

    fn cones(&self) -> [SupportedConeT<f64>; 2] {
        let r = self.rows;
        [
            SupportedConeT::ZeroConeT(r.defects + r.fixed),
            SupportedConeT::NonnegativeConeT(r.clearance + r.bounds),
        ]
    }

    /// Solves with the current P, q, A and b (q carries the elastic penalty, which the SQP
    /// raises).
    pub(crate) fn solve(&mut self) -> Result<Step, QpFailure> {
        if let Some(set) = self.active.as_mut() {
            if let Some(sol) = set.solve(&self.p.csc, &self.a.csc, &self.q, &self.b) {
                return Ok(Step::of(self.rows, sol.x, &sol.z));
            }
        }
        let updated = match self.solver.as_mut() {
            Some(s) => s
                .update_P(&self.p.csc.nzval)
                .and_then(|_| s.update_A(&self.a.csc.nzval))
                .and_then(|_| s.update_q(&self.q))
                .and_then(|_| s.update_b(&self.b))
                .is_ok(),
            None => false,
        };
        if !updated {
            let cones = self.cones();
            let s = DefaultSolver::new(
                &self.p.csc,
                &self.q,
                &self.a.csc,
                &self.b,
                &cones,
                settings(),
            )
            .map_err(|_| QpFailure::Numerical)?;
            self.solver = Some(s);
        }
        let Some(s) = self.solver.as_mut() else {
            return Err(QpFailure::Numerical);
        };
        s.solve();
        let sol = &s.solution;
        match sol.status {
            // A step that is merely approximate is still judged by the line search.
            SolverStatus::Solved
            | SolverStatus::AlmostSolved
            | SolverStatus::MaxIterations
            | SolverStatus::InsufficientProgress
                if sol.x.iter().all(|v| v.is_finite()) => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(QpFailure::Infeasible)
            }
            _ => return Err(QpFailure::Numerical),
        }
        let step = Step::of(self.rows, sol.x.clone(), &sol.z);
        let n_eq = self.rows.defects + self.rows.fixed;
        let guess: Vec<bool> = (n_eq..sol.z.len()).map(|i| sol.z[i] > sol.s[i]).collect();
        match self.active.as_mut() {
            Some(set) => set.active = guess,
            None => self.active = ActiveSet::new(&self.p.csc, &self.a.csc, n_eq, guess),
        }
        Ok(step)
    }

    /// The least correction `d` in the metric `diag(metric)` (one entry per NLP variable, the
    /// first columns) that meets the current `b`'s equalities and the last QP's active rows,
    /// with the elastic slacks (the other columns) kept at zero ([`ActiveSet::project`]);
    /// `None` before any QP was solved or when the rows cannot be met.
    pub(crate) fn correction(&mut self, metric: &[f64]) -> Option<Vec<f64>> {
        let set = self.active.as_mut()?;
        let mut m = self.p.csc.clone();
        for j in 0..m.n {
            for k in m.colptr[j]..m.colptr[j + 1] {
                let diagonal = m.rowval[k] == j && j < metric.len();
                m.nzval[k] = if diagonal { metric[j] } else { 0.0 };
            }
        }
        // The slacks' own rows (`Rows::bounds`) join the set.
        let slack_rows = self.rows.clearance..self.rows.clearance + (m.n - metric.len());
        let saved = set.active.clone();
        set.active[slack_rows].fill(true);
        let d = set.project(&m, &self.a.csc, &self.b);
        set.active = saved;
        d
    }
}

impl Step {
    /// The step and the defect and clearance multipliers of a QP solution `(x, z)`.
    fn of(r: Rows, x: Vec<f64>, z: &[f64]) -> Self {
        let c0 = r.defects + r.fixed;
        Step {
            p: x,
            y_defects: z[..r.defects].to_vec(),
            y_clearance: z[c0..c0 + r.clearance].to_vec(),
        }
    }
}
