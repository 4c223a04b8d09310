//! Controller synthesis (thesis chapter 4): the Riccati solution behind the robust control
//! Lyapunov function `L(X) = 1/2 X'PX` (thesis 4.25-4.26).
//!
//! - [`riccati`]: the continuous algebraic Riccati equation, solved by the matrix sign function
//!   of the Hamiltonian and refined by Newton-Kleinman steps.
//! - [`rclf`]: the pointwise min-norm tracking law of the kinematic vehicle and its gain schedule;
//! - [`airship`]: the airship's law on its augmented 9-state model (thesis 4.49-4.54);
//! - [`autopilot`]: the quadrotor's nested-saturation autopilot, fed by a kinematic reference;
//! - [`synthesis`]: the laws built from a mission (operating points, wind bound, limits).

pub mod airship;
pub mod autopilot;
pub mod rclf;
pub mod riccati;
pub mod synthesis;
