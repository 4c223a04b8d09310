//! Planning: minimum-time reference trajectories between configurations (thesis 3.3).
//!
//! - [`compile`]: the stage's entry point, [`compile()`]: a mission into its [`Plan`];
//! - [`tours`]: inspection missions' tours (matrix, routing, refinement; thesis 3.3.4);
//! - [`track`]: the reference of a `track` mission as a function of time (thesis 4.4.1);
//! - [`trajectory`]: what every planner returns (time-stamped state and control samples of the
//!   kinematic model, thesis 4.24) and the problem it is asked to solve ([`LegProblem`]), with
//!   the independent checker of limits, boundary configurations and clearance;
//! - [`matrix`]: the travel-time matrix of an inspection mission (thesis 3.3.4);
//! - [`hover`]: a hovering vehicle's yaws on the spot and its stops at its points;
//! - [`suggest`]: the changes a planning diagnostic suggests, found by trying them;
//! - [`geometric`]: the fast sub-optimal generator (thesis Algorithm 3.1, Appendices A-C);
//! - [`collocation`]: the free-final-time optimal control problem by direct collocation, solved
//!   by sequential quadratic programming with clarabel.

pub mod collocation;
pub mod compile;
pub mod geometric;
pub mod hover;
pub mod loiter;
pub mod matrix;
pub mod suggest;
pub mod tours;
pub mod track;
pub mod trajectory;

pub use compile::{compile, compile_with_progress, Plan, PlanError, Progress, Stage};
pub use trajectory::{LegProblem, Sample, Trajectory, Violation, TRACKING_MARGIN_M};
