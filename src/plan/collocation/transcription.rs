//! The transcription: variables, time grid, defects and their Jacobian.
//!
//! Free final time by time scaling (the chapter 3 conclusion's "calculus of variations to a
//! nonlinear program"): the leg is split into phases at the wind's switching times, phase
//! `j` has `N_j` uniform intervals of step `h_j = D_j / N_j`, and only the last phase's
//! duration `D` is a variable (the earlier ones end at a switching time). Every defect row
//! has the form
//!
//! ```text
//! c = sum_p a_p X_p - h sum_p w_p f(X_p, U_p, W_j)
//! ```
//!
//! over the points `p` (nodes, and midpoints for Hermite-Simpson) of one interval:
//! - trapezoidal: `X_k+1 - X_k - h/2 (f_k + f_k+1)`;
//! - Hermite-Simpson, separated form: `X_m - (X_k + X_k+1)/2 - h/8 (f_k - f_k+1)` and
//!   `X_k+1 - X_k - h/6 (f_k + 4 f_m + f_k+1)`
//!
//! (Betts, *Practical Methods for Optimal Control*, 2nd ed., 4.6; the same transcriptions as
//! the peer `mintime_casadi.py`). Variables are laid out point by point, `[X_p, U_p]`, then `D`.

use super::dynamics::Model;
use super::Defects;
use nalgebra::Vector3;

/// One phase of constant forecast wind.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Phase {
    pub wind_mps: Vector3<f64>,
    pub intervals: usize,
    /// Fixed duration (ends at a switching time); `None` for the last, free phase.
    pub fixed_s: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct Term {
    point: usize,
    a: f64,
    w: f64,
}

/// `nx` defect rows of one interval.
#[derive(Debug, Clone)]
struct Block {
    phase: usize,
    terms: Vec<Term>,
}

/// Where a point sits in time: phase and fraction of the phase, in `[0, 1]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointTime {
    pub phase: usize,
    pub fraction: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct Transcription {
    pub model: Model,
    pub defects: Defects,
    pub phases: Vec<Phase>,
    pub points: Vec<PointTime>,
    blocks: Vec<Block>,
    /// Node point indices in time order (for HS the midpoints sit between them).
    pub nodes: Vec<usize>,
}

impl Transcription {
    /// Phases must be non-empty, every phase with at least one interval, only the last free.
    pub(crate) fn new(model: Model, defects: Defects, phases: Vec<Phase>) -> Self {
        let mut points = vec![PointTime {
            phase: 0,
            fraction: 0.0,
        }];
        let mut nodes = vec![0];
        let mut blocks = Vec::new();
        for (j, ph) in phases.iter().enumerate() {
            let n = ph.intervals.max(1) as f64;
            for k in 0..ph.intervals {
                let start = points.len() - 1;
                let at = |f: f64| PointTime {
                    phase: j,
                    fraction: f / n,
                };
                match defects {
                    Defects::Trapezoidal => {
                        points.push(at(k as f64 + 1.0));
                        let end = points.len() - 1;
                        blocks.push(Block {
                            phase: j,
                            terms: vec![
                                Term {
                                    point: start,
                                    a: -1.0,
                                    w: 0.5,
                                },
                                Term {
                                    point: end,
                                    a: 1.0,
                                    w: 0.5,
                                },
                            ],
                        });
                        nodes.push(end);
                    }
                    Defects::HermiteSimpson => {
                        points.push(at(k as f64 + 0.5));
                        let mid = points.len() - 1;
                        points.push(at(k as f64 + 1.0));
                        let end = points.len() - 1;
                        blocks.push(Block {
                            phase: j,
                            terms: vec![
                                Term {
                                    point: start,
                                    a: -0.5,
                                    w: 0.125,
                                },
                                Term {
                                    point: mid,
                                    a: 1.0,
                                    w: 0.0,
                                },
                                Term {
                                    point: end,
                                    a: -0.5,
                                    w: -0.125,
                                },
                            ],
                        });
                        blocks.push(Block {
                            phase: j,
                            terms: vec![
                                Term {
                                    point: start,
                                    a: -1.0,
                                    w: 1.0 / 6.0,
                                },
                                Term {
                                    point: mid,
                                    a: 0.0,
                                    w: 4.0 / 6.0,
                                },
                                Term {
                                    point: end,
                                    a: 1.0,
                                    w: 1.0 / 6.0,
                                },
                            ],
                        });
                        nodes.push(end);
                    }
                }
            }
        }
        Transcription {
            model,
            defects,
            phases,
            points,
            blocks,
            nodes,
        }
    }

    pub(crate) fn nx(&self) -> usize {
        self.model.nx()
    }
    pub(crate) fn nu(&self) -> usize {
        self.model.nu()
    }
    pub(crate) fn stride(&self) -> usize {
        self.nx() + self.nu()
    }
    pub(crate) fn x_col(&self, p: usize) -> usize {
        p * self.stride()
    }
    pub(crate) fn u_col(&self, p: usize) -> usize {
        p * self.stride() + self.nx()
    }
    /// Index of the free duration D.
    pub(crate) fn d_col(&self) -> usize {
        self.points.len() * self.stride()
    }
    pub(crate) fn n_vars(&self) -> usize {
        self.d_col() + 1
    }
    pub(crate) fn n_defects(&self) -> usize {
        self.blocks.len() * self.nx()
    }
    pub(crate) fn last_point(&self) -> usize {
        self.points.len() - 1
    }

    /// Phase durations, s.
    pub(crate) fn durations(&self, z: &[f64]) -> Vec<f64> {
        self.phases
            .iter()
            .map(|p| p.fixed_s.unwrap_or(z[self.d_col()]))
            .collect()
    }

    /// Time of every point since the leg's start, s.
    pub(crate) fn times(&self, z: &[f64]) -> Vec<f64> {
        let d = self.durations(z);
        let mut starts = Vec::with_capacity(d.len());
        let mut t = 0.0;
        for dj in &d {
            starts.push(t);
            t += dj;
        }
        self.points
            .iter()
            .map(|p| starts[p.phase] + p.fraction * d[p.phase])
            .collect()
    }

    /// The leg's duration T, s.
    pub(crate) fn total(&self, z: &[f64]) -> f64 {
        self.durations(z).iter().sum()
    }

    fn f_at(&self, z: &[f64], p: usize, phase: usize, out: &mut [f64]) {
        let (xc, uc) = (self.x_col(p), self.u_col(p));
        self.model.f(
            &z[xc..xc + self.nx()],
            &z[uc..uc + self.nu()],
            &self.phases[phase].wind_mps,
            out,
        );
    }

    /// The defects into `c` (length [`Self::n_defects`]).
    pub(crate) fn defects(&self, z: &[f64], c: &mut [f64]) {
        let nx = self.nx();
        let d = self.durations(z);
        let mut f = [0.0; 6];
        for (b, blk) in self.blocks.iter().enumerate() {
            let h = d[blk.phase] / self.phases[blk.phase].intervals as f64;
            let row = &mut c[b * nx..(b + 1) * nx];
            row.fill(0.0);
            for t in &blk.terms {
                let xc = self.x_col(t.point);
                if t.a != 0.0 {
                    for (r, v) in row.iter_mut().enumerate() {
                        *v += t.a * z[xc + r];
                    }
                }
                if t.w != 0.0 {
                    self.f_at(z, t.point, blk.phase, &mut f[..nx]);
                    for (r, v) in row.iter_mut().enumerate() {
                        *v -= h * t.w * f[r];
                    }
                }
            }
        }
    }

    /// The defects' Jacobian as `(row, col, value)` in a fixed order (the same for every `z`,
    /// structural zeros included, no duplicates), so that the sparsity pattern is reused.
    pub(crate) fn jacobian(&self, z: &[f64], sink: &mut impl FnMut(usize, usize, f64)) {
        let (nx, nu, np) = (self.nx(), self.nu(), self.model.npos());
        let d = self.durations(z);
        let mut f = [0.0; 6];
        let mut a = [0.0; 9];
        let mut fsum = [0.0; 6];
        for (b, blk) in self.blocks.iter().enumerate() {
            let ph = &self.phases[blk.phase];
            let n = ph.intervals as f64;
            let h = d[blk.phase] / n;
            let row0 = b * nx;
            fsum.fill(0.0);
            for t in &blk.terms {
                let xc = self.x_col(t.point);
                if t.a != 0.0 {
                    for r in 0..nx {
                        sink(row0 + r, xc + r, t.a);
                    }
                }
                if t.w != 0.0 {
                    self.model.jac(&z[xc..xc + nx], &mut a[..np * nu]);
                    for r in 0..np {
                        for c in 0..nu {
                            sink(row0 + r, xc + np + c, -h * t.w * a[r * nu + c]);
                        }
                    }
                    let uc = self.u_col(t.point);
                    for j in 0..nu {
                        sink(row0 + np + j, uc + j, -h * t.w);
                    }
                    if ph.fixed_s.is_none() {
                        self.f_at(z, t.point, blk.phase, &mut f[..nx]);
                        for r in 0..nx {
                            fsum[r] += t.w * f[r];
                        }
                    }
                }
            }
            if ph.fixed_s.is_none() {
                for (r, fs) in fsum.iter().take(nx).enumerate() {
                    sink(row0 + r, self.d_col(), -fs / n);
                }
            }
        }
    }

    /// The Hessian of `sum_b y_b . c_b` restricted to each point's attitude block (the
    /// position rows of f are the only nonlinear terms; the coupling with D is left out):
    /// `H_p = -sum_b h_b w_bp sum_r y_br d2 f_r / dA2`. Calls `sink(p, block)` per point with
    /// a row-major `nu x nu` block.
    pub(crate) fn attitude_hessians(
        &self,
        z: &[f64],
        y: &[f64],
        sink: &mut impl FnMut(usize, &[f64]),
    ) {
        let (nx, nu, np) = (self.nx(), self.nu(), self.model.npos());
        let d = self.durations(z);
        let mut acc = vec![0.0; self.points.len() * nu * nu];
        let mut hb = [0.0; 9];
        for (b, blk) in self.blocks.iter().enumerate() {
            let h = d[blk.phase] / self.phases[blk.phase].intervals as f64;
            let yb = &y[b * nx..b * nx + np];
            for t in blk.terms.iter().filter(|t| t.w != 0.0) {
                let xc = self.x_col(t.point);
                self.model
                    .weighted_hessian(&z[xc..xc + nx], yb, &mut hb[..nu * nu]);
                let dst = &mut acc[t.point * nu * nu..(t.point + 1) * nu * nu];
                for (o, v) in dst.iter_mut().zip(&hb[..nu * nu]) {
                    *o -= h * t.w * v;
                }
            }
        }
        for p in 0..self.points.len() {
            sink(p, &acc[p * nu * nu..(p + 1) * nu * nu]);
        }
    }
}
