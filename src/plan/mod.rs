//! Planning: minimum-time reference trajectories between configurations (thesis 3.3).
//!
//! - [`trajectory`]: what every planner returns (time-stamped state and control samples of the
//!   kinematic model, thesis 4.24) and the problem it is asked to solve ([`LegProblem`]), with
//!   the independent checker of limits, boundary configurations and clearance;
//! - [`geometric`]: the fast sub-optimal generator (thesis Algorithm 3.1, Appendices A-C);
//! - [`collocation`]: the free-final-time optimal control problem by direct collocation, solved
//!   by sequential quadratic programming with clarabel.

pub mod collocation;
pub mod trajectory;

pub use trajectory::{LegProblem, Sample, Trajectory, Violation};
