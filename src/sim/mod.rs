//! The simulation core: flying a model in a wind field under a controller, with the control
//! held over each control period (zero-order hold, saturated to the model's limits), integrated
//! by fixed-step RK4 or adaptive Dormand-Prince 5(4), and recorded at a chosen output rate.
//!
//! The trace is allocated once for the whole run ([`Trace::for_run`]); stepping never allocates.
//! [`flight`] flies a compiled plan with supervision (`missionc sim`), [`report`] is what it
//! reports, [`plot`] draws it and [`html`] makes the report one self-contained page.

pub mod flight;
pub mod html;
pub mod integrate;
pub mod monte_carlo;
pub mod plot;
pub mod report;

use crate::model::{Dynamics, WindSample};
use integrate::{dp5_step, next_step_factor, rk4_step_from, HermiteStep, Tolerance};
use nalgebra::{SVector, Vector3};
use thiserror::Error;

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical RK4 with this step (shortened to land on control and end times).
    Rk4 { step_s: f64 },
    /// Adaptive Dormand-Prince 5(4) with error control; steps never exceed `max_step_s`.
    DormandPrince {
        tolerance: Tolerance,
        max_step_s: f64,
    },
}

/// One run: from `start_s` to `end_s`, a new control every `control_period_s`, a sample every
/// `output_period_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub start_s: f64,
    pub end_s: f64,
    pub control_period_s: f64,
    pub output_period_s: f64,
    pub method: Method,
}

/// Why a run stopped early.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SimError {
    #[error("invalid simulation settings: {0}")]
    InvalidSettings(&'static str),
    #[error("the state became non-finite at t = {t_s} s")]
    NonFinite { t_s: f64 },
    #[error("the adaptive step fell below {step_s} s at t = {t_s} s (the dynamics are too stiff)")]
    StepTooSmall { t_s: f64, step_s: f64 },
}

/// Samples of a run at the output rate: time, state and the (saturated) control held then.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace<const N: usize, const M: usize> {
    pub t_s: Vec<f64>,
    pub x: Vec<SVector<f64, N>>,
    pub u: Vec<SVector<f64, M>>,
}

impl<const N: usize, const M: usize> Trace<N, M> {
    /// An empty trace with room for every sample of a run with these settings.
    pub fn for_run(settings: &Settings) -> Self {
        let n = samples(settings);
        Trace {
            t_s: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
        }
    }

    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    #[inline]
    fn push(&mut self, t: f64, x: SVector<f64, N>, u: SVector<f64, M>) {
        self.t_s.push(t);
        self.x.push(x);
        self.u.push(u);
    }
}

/// Counts of the work done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    pub steps: usize,
    pub rejected_steps: usize,
    pub evaluations: usize,
}

/// Number of output samples of a run, the start included.
fn samples(s: &Settings) -> usize {
    let n = ((s.end_s - s.start_s) / s.output_period_s + 1e-9).floor();
    if n.is_finite() && n >= 0.0 {
        n as usize + 1
    } else {
        1
    }
}

fn validate(s: &Settings) -> Result<(), SimError> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !(s.start_s.is_finite() && s.end_s.is_finite() && s.end_s >= s.start_s) {
        return Err(SimError::InvalidSettings(
            "the run must end after it starts",
        ));
    }
    if !positive(s.control_period_s) || !positive(s.output_period_s) {
        return Err(SimError::InvalidSettings(
            "control and output periods must be positive",
        ));
    }
    match s.method {
        Method::Rk4 { step_s } if !positive(step_s) => {
            Err(SimError::InvalidSettings("the RK4 step must be positive"))
        }
        Method::DormandPrince {
            tolerance,
            max_step_s,
        } if !positive(max_step_s)
            || !positive(tolerance.rtol)
            || !tolerance.atol.is_finite()
            || tolerance.atol < 0.0 =>
        {
            Err(SimError::InvalidSettings(
                "tolerances and maximum step must be positive",
            ))
        }
        _ => Ok(()),
    }
}

/// Output times falling in `(t0, t1]` are interpolated on this step and pushed.
struct Output {
    next_index: usize,
    start_s: f64,
    period_s: f64,
    total: usize,
}

impl Output {
    /// Records the samples in `(t0, t0 + h]` of a step from `x0` (derivative `f0`) to `x1`
    /// (derivative `f1`).
    #[allow(clippy::too_many_arguments)]
    fn record<const N: usize, const M: usize>(
        &mut self,
        trace: &mut Trace<N, M>,
        t0: f64,
        h: f64,
        x0: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
        f1: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) {
        // The output times in (t0, t0 + h]; one within a rounding error of the end is the end.
        let end = t0 + h;
        let last = ((end - self.start_s) / self.period_s + 1e-9).floor();
        // (`last` is finite: settings were validated.)
        if last < self.next_index as f64 || self.next_index >= self.total {
            return;
        }
        let last = (last as usize).min(self.total - 1);
        let slack = 1e-9 * self.period_s;
        let interpolant = HermiteStep::new(x0, f0, x1, f1, h);
        for k in self.next_index..=last {
            let t = self.start_s + k as f64 * self.period_s;
            let x = if (end - t).abs() <= slack {
                *x1
            } else {
                interpolant.at(((t - t0) / h).clamp(0.0, 1.0))
            };
            trace.push(t, x, *u);
        }
        self.next_index = last + 1;
    }
}

/// Flies `model` from `x0` under `controller` in `wind`, recording into `trace` (cleared first).
///
/// `controller(t, x)` is called once per control period; its output is saturated by the
/// model and held. `wind(t, p)` is sampled at every stage at the vehicle's position.
pub fn simulate<D, C, W, const N: usize, const M: usize>(
    model: &D,
    x0: &SVector<f64, N>,
    settings: &Settings,
    mut controller: C,
    wind: W,
    trace: &mut Trace<N, M>,
) -> Result<Stats, SimError>
where
    D: Dynamics<N, M>,
    C: FnMut(f64, &SVector<f64, N>) -> SVector<f64, M>,
    W: Fn(f64, &Vector3<f64>) -> WindSample,
{
    validate(settings)?;
    trace.t_s.clear();
    trace.x.clear();
    trace.u.clear();
    let mut stats = Stats::default();
    let mut out = Output {
        next_index: 1,
        start_s: settings.start_s,
        period_s: settings.output_period_s,
        total: samples(settings),
    };
    let mut t = settings.start_s;
    let mut x = *x0;
    let mut u = model.saturate(&controller(t, &x));
    trace.push(t, x, u);
    let mut h_adaptive = match settings.method {
        Method::DormandPrince { max_step_s, .. } => max_step_s.min(settings.control_period_s),
        Method::Rk4 { step_s } => step_s,
    };
    // Rounding of the time grid: a remainder below this is not a step.
    let eps_t = 1e-12 * (1.0 + settings.end_s.abs());
    while settings.end_s - t > eps_t {
        let hold_end = (t + settings.control_period_s).min(settings.end_s);
        if t > settings.start_s {
            u = model.saturate(&controller(t, &x));
        }
        let held = u;
        let f =
            |s: f64, y: &SVector<f64, N>| model.derivative(y, &held, &wind(s, &model.position(y)));
        let mut f0 = f(t, &x);
        stats.evaluations += 1;
        while hold_end - t > eps_t {
            let remaining = hold_end - t;
            let (h, x1, f1) = match settings.method {
                Method::Rk4 { step_s } => {
                    let h = step_s.min(remaining);
                    let x1 = rk4_step_from(&f, t, &x, &f0, h);
                    let f1 = f(t + h, &x1);
                    stats.evaluations += 4;
                    (h, x1, f1)
                }
                Method::DormandPrince {
                    tolerance,
                    max_step_s,
                } => loop {
                    let h = h_adaptive.min(remaining).min(max_step_s);
                    let s = dp5_step(&f, t, &x, &f0, h, tolerance);
                    stats.evaluations += 6;
                    h_adaptive = h * next_step_factor(s.error);
                    if s.error <= 1.0 {
                        break (h, s.x, s.f_end);
                    }
                    stats.rejected_steps += 1;
                    if h_adaptive < 1e-10 * (1.0 + t.abs()) {
                        return Err(SimError::StepTooSmall {
                            t_s: t,
                            step_s: h_adaptive,
                        });
                    }
                },
            };
            if !x1.iter().all(|v| v.is_finite()) {
                return Err(SimError::NonFinite { t_s: t + h });
            }
            // Keep the state admissible (e.g. actuator ranges); when that moves it, the end
            // derivative is taken at the projected state.
            let projected = model.project(&x1);
            let (x1, f1) = if projected == x1 {
                (x1, f1)
            } else {
                stats.evaluations += 1;
                (projected, f(t + h, &projected))
            };
            out.record(trace, t, h, &x, &f0, &x1, &f1, &u);
            stats.steps += 1;
            t += h;
            x = x1;
            f0 = f1;
        }
        t = hold_end;
    }
    Ok(stats)
}

#[cfg(test)]
mod tests;
