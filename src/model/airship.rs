//! The airship (lighter-than-air vehicle): the augmented 9-state translational model of thesis
//! 4.39-4.48, its analytic linearisation (thesis 4.55-4.60 structure) and its trim.
//!
//! Frames and signs: position in the local east-north-up frame (x east, y north, z up);
//! gamma is the air-relative path angle, positive climbing; chi the air-relative heading from
//! +x toward +y; V the airspeed; the wind W (air velocity, same frame) adds to the air-relative
//! velocity. The air-relative flight-path frame is the orthonormal triad
//!
//! ```text
//! e_V     = ( cos chi cos gamma,  sin chi cos gamma, sin gamma)   along the air-relative velocity
//! e_gamma = (-cos chi sin gamma, -sin chi sin gamma, cos gamma)   = d e_V / d gamma ("up" normal)
//! e_chi   = (-sin chi,            cos chi,           0        )   = d e_V / d chi / cos gamma (left)
//! ```
//!
//! Symbols, mapped once to the code: state `X = [x, y, z, gamma, chi, V, T, sigma, alpha]`
//! (indices [`GAMMA`] .. [`ATTACK`]), virtual controls `U = [T', sigma', alpha']`; `m` is
//! `mass_kg`, `m11, m22, m33` are `added_mass_kg` = (kx, ky, kz) rho volume (thesis Table 4.6),
//! `B = rho g volume` is `buoyancy_n`, `B - m g` is `excess_buoyancy_n`, `S = volume^(2/3)` is
//! `reference_area_m2`, `CL0`, `CD0` the mission's `lift_coefficient` and `drag_coefficient`,
//! `CL_alpha`, `K` the [`AeroParams`]. Thrust T acts along the body axis, alpha above the
//! air-relative velocity; lift L acts along `cos(sigma) e_gamma + sin(sigma) e_chi` (positive
//! bank tilts it toward +chi, so it turns the airship toward increasing chi), drag D along
//! `-e_V`. With `N = T sin(alpha) + L` the normal force:
//!
//! ```text
//! x' = V cos chi cos gamma + Wx,  y' = V sin chi cos gamma + Wy,  z' = V sin gamma + Wz  (4.46)
//! gamma' = [N cos sigma + (B - m g) cos gamma - m W'.e_gamma] / ((m + m33) V)            (4.47)
//! chi'   = [N sin sigma                       - m W'.e_chi  ] / ((m + m22) V cos gamma)  (4.47)
//! V'     = [T cos alpha - D + (B - m g) sin gamma - m W'.e_V ] / (m + m11)                (4.47)
//! T' = u1, sigma' = u2, alpha' = u3                                                       (4.44)
//! L = 1/2 rho V^2 S (CL0 + CL_alpha alpha),  D = 1/2 rho V^2 S (CD0 + K CL^2)
//! ```
//!
//! The wind-rate terms `-m W'.e` are the rows of Bw (4.48). The thesis text prints the
//! `(B - m g)` terms of (4.47) and the W'z column of (4.48) with the opposite sign (a vertical
//! axis pointing down in the force equations while (4.46) has z up); here every row is derived
//! with z up, so that a light airship rises (see `docs/models.md`, airship section).
//!
//! Actuator limits: [`Dynamics::saturate`] clamps the rates `U`; the actuator *states*
//! (T, sigma, alpha) are not clamped by the model (that would make `derivative` discontinuous):
//! the simulator must apply [`Airship::clamp_actuators`] after every integration step.
//! The model is singular at V = 0 and gamma = +-90 deg; the checked limits keep V > 0 and
//! |gamma| < 90 deg.

pub mod envelope;

use super::{Dynamics, Linearize, WindSample, G0, RHO_SEA_LEVEL};
use crate::ir::{self, Interval};
use nalgebra::{SMatrix, SVector, Vector3};
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// The baseline airship of thesis Tables 4.5 / 4.6 (as in `missions/airship.mission`): 2181.7 m^3,
/// 1750 kg, added-mass coefficients (0.082, 0.860, 0.860), CL0 0.3118, CD0 0.37, thrust
/// 0 .. 10000 N at +-50 N/s, bank +-15 deg at +-5 deg/s, attack +-15 deg at +-2 deg/s.
pub fn table_4_6() -> ir::Airship {
    let deg = PI / 180.0;
    let interval = |min: f64, max: f64| Interval { min, max };
    ir::Airship {
        volume_m3: 2181.7,
        mass_kg: 1750.0,
        added_mass_coefficients: Vector3::new(0.082, 0.860, 0.860),
        lift_coefficient: 0.3118,
        drag_coefficient: 0.37,
        thrust_n: interval(0.0, 10000.0),
        thrust_rate_n_per_s: interval(-50.0, 50.0),
        bank_rad: interval(-15.0 * deg, 15.0 * deg),
        bank_rate_radps: interval(-5.0 * deg, 5.0 * deg),
        attack_rad: interval(-15.0 * deg, 15.0 * deg),
        attack_rate_radps: interval(-2.0 * deg, 2.0 * deg),
    }
}

/// The augmented state `[x, y, z, gamma, chi, V, T, sigma, alpha]` (thesis 4.40).
pub type State = SVector<f64, 9>;
/// The virtual control `[T', sigma', alpha']` (thesis 4.41).
pub type Control = SVector<f64, 3>;

/// Index of the path angle gamma (rad) in [`State`].
pub const GAMMA: usize = 3;
/// Index of the heading chi (rad).
pub const CHI: usize = 4;
/// Index of the airspeed V (m/s).
pub const SPEED: usize = 5;
/// Index of the thrust T (N).
pub const THRUST: usize = 6;
/// Index of the bank angle sigma (rad).
pub const BANK: usize = 7;
/// Index of the angle of attack alpha (rad).
pub const ATTACK: usize = 8;

/// Fineness ratio (length / diameter) of the Table 4.6 hull: its added-mass coefficients
/// kx = 0.082, ky = kz = 0.860 are Lamb's coefficients of a 4:1 prolate spheroid.
pub const TABLE_4_6_FINENESS: f64 = 4.0;

/// Jones's slender-body lift-curve slope `CL_alpha = pi b^2 / (2 S)` (R. T. Jones, NACA Report
/// 835, 1946), with the span b the maximum diameter d of a prolate-spheroid hull of fineness
/// `l/d` and the reference area `S = volume^(2/3)`: volume = (pi/6) (l/d) d^3 gives
/// `d^2 / S = (6 / (pi l/d))^(2/3)`. Independent of the size; 0.960 /rad for the 4:1 hull.
/// Fins are neglected (Table 4.6 gives none): a conservative, hull-only value.
pub fn slender_body_lift_slope(fineness: f64) -> f64 {
    0.5 * PI * (6.0 / (PI * fineness)).powf(2.0 / 3.0)
}

/// How the buoyancy B is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Buoyancy {
    /// `B = m g`: the ballonets are trimmed to static equilibrium, the usual operating
    /// assumption of airship flight dynamics (e.g. Khoury & Gillett, *Airship Technology*,
    /// ch. 3). The default: the thesis gives no air density, and its Table 4.6 airship (1750 kg,
    /// 2181.7 m^3) displaces 2673 kg of sea-level air, so it has no steady trim at its own
    /// operating point with Archimedes' buoyancy at sea level (needs ~9 kN of down-force).
    Neutral,
    /// `B = rho g volume` (Archimedes, with the density below).
    Archimedes,
    /// `B = m g - heaviness_n`: ballonets trimmed so that the airship is statically heavy by
    /// `heaviness_n`, carried in cruise by aerodynamic lift (airships usually fly slightly
    /// heavy, Khoury & Gillett ch. 3). [`AeroParams::heavy_for_cruise`] sets it to the hull's
    /// zero-incidence lift at a cruise speed, so that the airship trims near alpha = 0 there;
    /// unlike [`Buoyancy::Neutral`], the trim then needs a normal force, which bank turns into
    /// a turn rate: the heading is controllable (see `docs/control.md`, airship).
    Heavy { heaviness_n: f64 },
}

/// Aerodynamic and atmospheric constants the mission does not give (the thesis's chapter 2,
/// where they were, is missing from the text).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroParams {
    /// Air density rho, kg/m^3 (added masses and dynamic pressure; buoyancy with
    /// [`Buoyancy::Archimedes`]).
    pub air_density_kg_m3: f64,
    /// How the buoyancy is set.
    pub buoyancy: Buoyancy,
    /// Lift-curve slope CL_alpha, 1/rad: `CL = CL0 + CL_alpha alpha`.
    pub lift_slope_per_rad: f64,
    /// Induced-drag factor K of the parabolic polar `CD = CD0 + K CL^2`.
    pub induced_drag_factor: f64,
}

impl Default for AeroParams {
    /// Sea-level ISA density; the slender-body slope of the 4:1 hull; Munk's minimum induced
    /// drag for the same span, `D_i = L^2 / (pi q b^2)`, i.e. `K = S / (pi b^2) = 1 / (2 CL_alpha)`.
    fn default() -> Self {
        let slope = slender_body_lift_slope(TABLE_4_6_FINENESS);
        AeroParams {
            air_density_kg_m3: RHO_SEA_LEVEL,
            buoyancy: Buoyancy::Neutral,
            lift_slope_per_rad: slope,
            induced_drag_factor: 0.5 / slope,
        }
    }
}

impl AeroParams {
    /// The default constants with [`Buoyancy::Heavy`] by the zero-incidence lift
    /// `1/2 rho V^2 S CL0` of `airship` at `cruise_speed_mps` (S = volume^(2/3)).
    pub fn heavy_for_cruise(airship: &ir::Airship, cruise_speed_mps: f64) -> Self {
        let base = AeroParams::default();
        let area = airship.volume_m3.powf(2.0 / 3.0);
        let lift = 0.5
            * base.air_density_kg_m3
            * cruise_speed_mps
            * cruise_speed_mps
            * area
            * airship.lift_coefficient;
        AeroParams {
            buoyancy: Buoyancy::Heavy { heaviness_n: lift },
            ..base
        }
    }
}

/// Limits of the actuator states and of their rates (thesis Table 4.5, from the mission).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits {
    pub thrust_n: Interval,
    pub thrust_rate_n_per_s: Interval,
    pub bank_rad: Interval,
    pub bank_rate_radps: Interval,
    pub attack_rad: Interval,
    pub attack_rate_radps: Interval,
}

impl ActuatorLimits {
    /// The actuator ranges and rate limits of a checked mission's airship.
    pub fn of(ir: &ir::Airship) -> Self {
        ActuatorLimits {
            thrust_n: ir.thrust_n,
            thrust_rate_n_per_s: ir.thrust_rate_n_per_s,
            bank_rad: ir.bank_rad,
            bank_rate_radps: ir.bank_rate_radps,
            attack_rad: ir.attack_rad,
            attack_rate_radps: ir.attack_rate_radps,
        }
    }

    /// `u_max` of the virtual controls (T', sigma', alpha'): the largest magnitude of each
    /// actuator rate limit (thesis 4.62).
    pub fn rate_magnitudes(&self) -> [f64; 3] {
        let m = |i: ir::Interval| i.min.abs().max(i.max.abs());
        [
            m(self.thrust_rate_n_per_s),
            m(self.bank_rate_radps),
            m(self.attack_rate_radps),
        ]
    }
}

/// The airship model. Build it with [`Airship::new`] (sea-level density, default aerodynamics)
/// or [`Airship::with_aero`]; the constants of the equations are precomputed there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airship {
    mass_kg: f64,
    volume_m3: f64,
    /// CL0, CD0 (mission `lift_coefficient`, `drag_coefficient`).
    cl0: f64,
    cd0: f64,
    aero: AeroParams,
    limits: ActuatorLimits,
    // Precomputed in the constructor.
    added_mass_kg: Vector3<f64>,
    reference_area_m2: f64,
    buoyancy_n: f64,
    weight_n: f64,
    excess_buoyancy_n: f64,
    /// 1/(m+m11), 1/(m+m22), 1/(m+m33).
    inv_m11: f64,
    inv_m22: f64,
    inv_m33: f64,
    /// rho S / 2: dynamic pressure times area is `half_rho_s * V^2`.
    half_rho_s: f64,
}

/// Why no steady flight exists at the requested condition.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error(
        "no trim at V = {speed_mps} m/s, path angle {path_angle_rad} rad: the model needs a finite \
         airspeed V > 0 and |path angle| < 90 deg"
    )]
    InvalidCondition { speed_mps: f64, path_angle_rad: f64 },
    #[error(
        "trim needs a bank angle of {:.2} deg, outside the bank range {:.2} .. {:.2} deg",
        .required_rad.to_degrees(), .min_rad.to_degrees(), .max_rad.to_degrees()
    )]
    BankOutOfRange {
        required_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
    #[error(
        "no angle of attack in {:.2} .. {:.2} deg trims: the normal force T sin(alpha) + L must be \
         {required_n:.0} N (buoyancy minus weight is {excess_buoyancy_n:.0} N), the attack range \
         gives {min_n:.0} .. {max_n:.0} N",
        .attack_min_rad.to_degrees(), .attack_max_rad.to_degrees()
    )]
    AttackOutOfRange {
        required_n: f64,
        min_n: f64,
        max_n: f64,
        excess_buoyancy_n: f64,
        attack_min_rad: f64,
        attack_max_rad: f64,
    },
    #[error(
        "trim needs a thrust of {required_n:.0} N (at angle of attack {:.2} deg), outside the \
         thrust range {min_n:.0} .. {max_n:.0} N",
        .attack_rad.to_degrees()
    )]
    ThrustOutOfRange {
        required_n: f64,
        attack_rad: f64,
        min_n: f64,
        max_n: f64,
    },
}

/// The trim search keeps |alpha| below 85 deg, where tan(alpha) is finite; any sensible attack
/// range is far inside.
const MAX_TRIM_ATTACK_RAD: f64 = 85.0 * PI / 180.0;

impl Airship {
    /// The airship of a checked mission, at sea-level density with the default aerodynamics and
    /// neutral buoyancy ([`Buoyancy::Neutral`]).
    pub fn new(ir: &ir::Airship) -> Self {
        Self::with_aero(ir, AeroParams::default())
    }

    /// The airship of a checked mission with the given density and aerodynamic constants.
    pub fn with_aero(ir: &ir::Airship, aero: AeroParams) -> Self {
        let limits = ActuatorLimits::of(ir);
        let rho = aero.air_density_kg_m3;
        let m = ir.mass_kg;
        let vol = ir.volume_m3;
        // Thesis Table 4.6: m_ii = k_i rho volume.
        let added = ir.added_mass_coefficients * (rho * vol);
        let area = vol.powf(2.0 / 3.0);
        let buoyancy = match aero.buoyancy {
            Buoyancy::Neutral => m * G0,
            // Archimedes: B = rho g volume.
            Buoyancy::Archimedes => rho * G0 * vol,
            Buoyancy::Heavy { heaviness_n } => m * G0 - heaviness_n,
        };
        let weight = m * G0;
        Airship {
            mass_kg: m,
            volume_m3: vol,
            cl0: ir.lift_coefficient,
            cd0: ir.drag_coefficient,
            aero,
            limits,
            added_mass_kg: added,
            reference_area_m2: area,
            buoyancy_n: buoyancy,
            weight_n: weight,
            excess_buoyancy_n: buoyancy - weight,
            inv_m11: 1.0 / (m + added.x),
            inv_m22: 1.0 / (m + added.y),
            inv_m33: 1.0 / (m + added.z),
            half_rho_s: 0.5 * rho * area,
        }
    }

    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    pub fn volume_m3(&self) -> f64 {
        self.volume_m3
    }
    pub fn aero(&self) -> &AeroParams {
        &self.aero
    }
    pub fn limits(&self) -> &ActuatorLimits {
        &self.limits
    }
    /// m11, m22, m33 (kg).
    pub fn added_mass_kg(&self) -> Vector3<f64> {
        self.added_mass_kg
    }
    /// S = volume^(2/3) (m^2).
    pub fn reference_area_m2(&self) -> f64 {
        self.reference_area_m2
    }
    /// B = rho g volume (N, upward).
    pub fn buoyancy_n(&self) -> f64 {
        self.buoyancy_n
    }
    /// m g (N, downward).
    pub fn weight_n(&self) -> f64 {
        self.weight_n
    }
    /// B - m g (N): positive for an airship lighter than the air it displaces.
    pub fn excess_buoyancy_n(&self) -> f64 {
        self.excess_buoyancy_n
    }

    /// Lift and drag (N) at airspeed `v` and angle of attack `alpha`:
    /// `L = q S (CL0 + CL_alpha alpha)`, `D = q S (CD0 + K CL^2)`, `q = rho V^2 / 2`.
    pub fn lift_drag(&self, v: f64, alpha: f64) -> (f64, f64) {
        let qs = self.half_rho_s * v * v;
        let cl = self.cl0 + self.aero.lift_slope_per_rad * alpha;
        (
            qs * cl,
            qs * (self.cd0 + self.aero.induced_drag_factor * cl * cl),
        )
    }

    /// The state with the actuator states T, sigma, alpha clamped to their ranges (the rest
    /// unchanged). The simulator applies it after every integration step.
    pub fn clamp_actuators(&self, x: &State) -> State {
        let l = &self.limits;
        let mut y = *x;
        y[THRUST] = x[THRUST].clamp(l.thrust_n.min, l.thrust_n.max);
        y[BANK] = x[BANK].clamp(l.bank_rad.min, l.bank_rad.max);
        y[ATTACK] = x[ATTACK].clamp(l.attack_rad.min, l.attack_rad.max);
        y
    }

    /// The wind input matrix Bw (thesis 4.48): `(gamma', chi', V')` gain `Bw * W'` from the wind
    /// rate W' (east-north-up). Rows: `-m e_gamma / ((m+m33) V)`, `-m e_chi / ((m+m22) V cos
    /// gamma)`, `-m e_V / (m+m11)`.
    pub fn wind_input(&self, x: &State) -> SMatrix<f64, 3, 3> {
        let (sg, cg) = sin_cos(x[GAMMA]);
        let (sc, cc) = sin_cos(x[CHI]);
        let m = self.mass_kg;
        let kg = m * self.inv_m33 / x[SPEED];
        let kc = m * self.inv_m22 / (x[SPEED] * cg);
        let kv = m * self.inv_m11;
        SMatrix::<f64, 3, 3>::new(
            kg * sg * cc,
            kg * sg * sc,
            -kg * cg,
            kc * sc,
            -kc * cc,
            0.0,
            -kv * cg * cc,
            -kv * cg * sc,
            -kv * sg,
        )
    }

    /// Steady flight at path angle `gamma`, heading `chi` and airspeed `v` in `wind`: the
    /// actuator states `(T, sigma, alpha)` that make `gamma' = chi' = V' = 0` (thesis 4.47 with
    /// the wind rate of `wind`; the wind velocity does not enter). With a constant wind the
    /// solution is straight flight, sigma = 0.
    ///
    /// Method: the three equations ask for a normal force vector `N (cos sigma, sin sigma)`
    /// and a tangential force `T cos alpha - D`; sigma and N follow in closed form (the branch
    /// |sigma| <= 90 deg), then `r(alpha) = (F_V + D) tan alpha + L - N = 0` with
    /// `T = (F_V + D) / cos alpha` is solved by Newton's method safeguarded by bisection on the
    /// attack range (r is increasing wherever T >= 0, so the root there is unique). Errors when
    /// sigma, alpha or T falls outside its range.
    pub fn trim(
        &self,
        gamma: f64,
        chi: f64,
        v: f64,
        wind: &WindSample,
    ) -> Result<(f64, f64, f64), TrimError> {
        self.trim_rates(gamma, chi, v, &Vector3::zeros(), wind)
    }

    /// Like [`Airship::trim`], for a manoeuvre at constant rates `(gamma', chi', V')` (e.g. a
    /// steady turn at `chi'`): the actuator states that give those rates, the same equations
    /// with `(m+m33) V gamma'`, `(m+m22) V cos(gamma) chi'` and `(m+m11) V'` on the left.
    pub fn trim_rates(
        &self,
        gamma: f64,
        chi: f64,
        v: f64,
        rates: &Vector3<f64>,
        wind: &WindSample,
    ) -> Result<(f64, f64, f64), TrimError> {
        if !(v.is_finite()
            && v > 0.0
            && gamma.is_finite()
            && gamma.abs() < 0.5 * PI
            && chi.is_finite())
        {
            return Err(TrimError::InvalidCondition {
                speed_mps: v,
                path_angle_rad: gamma,
            });
        }
        let (sg, cg) = sin_cos(gamma);
        let (sc, cc) = sin_cos(chi);
        let (w_v, w_g, w_c, _) = wind_rate_projections(&wind.rate_mps2, sg, cg, sc, cc);
        let m = self.mass_kg;
        let db = self.excess_buoyancy_n;
        // Forces the aerodynamics and thrust must supply (thesis 4.47 with zero left side).
        let f_g = rates.x * v / self.inv_m33 + m * w_g - db * cg; // N cos sigma
        let f_c = rates.y * v * cg / self.inv_m22 + m * w_c; // N sin sigma
        let f_v = rates.z / self.inv_m11 + m * w_v - db * sg; // T cos alpha - D
        let h = f_g.hypot(f_c);
        let (n, sigma) = if h > 0.0 {
            let s = if f_g < 0.0 { -1.0 } else { 1.0 };
            (s * h, (s * f_c).atan2(s * f_g))
        } else {
            (0.0, 0.0)
        };
        let l = &self.limits;
        if !l.bank_rad.contains(sigma) {
            return Err(TrimError::BankOutOfRange {
                required_rad: sigma,
                min_rad: l.bank_rad.min,
                max_rad: l.bank_rad.max,
            });
        }
        let qs = self.half_rho_s * v * v;
        let (cla, k) = (self.aero.lift_slope_per_rad, self.aero.induced_drag_factor);
        // r(alpha), r'(alpha), T(alpha).
        let eval = |a: f64| {
            let (sa, ca) = sin_cos(a);
            let cl = self.cl0 + cla * a;
            let lift = qs * cl;
            let tc = f_v + qs * (self.cd0 + k * cl * cl); // T cos alpha
            let r = tc * sa / ca + lift - n;
            let dr = qs * 2.0 * k * cl * cla * sa / ca + tc / (ca * ca) + qs * cla;
            (r, dr, tc / ca)
        };
        let mut lo = l.attack_rad.min.max(-MAX_TRIM_ATTACK_RAD);
        let mut hi = l.attack_rad.max.min(MAX_TRIM_ATTACK_RAD);
        let (r_lo, _, _) = eval(lo);
        let (r_hi, _, _) = eval(hi);
        if !(r_lo <= 0.0 && r_hi >= 0.0) {
            return Err(TrimError::AttackOutOfRange {
                required_n: n,
                min_n: n + r_lo,
                max_n: n + r_hi,
                excess_buoyancy_n: db,
                attack_min_rad: lo,
                attack_max_rad: hi,
            });
        }
        // Residual tolerance: 1e-13 of the forces at play, ~100 roundings of the largest term.
        let tol = 1e-13 * (qs + self.weight_n + self.buoyancy_n + h + f_v.abs());
        // Start from the secant (regula falsi) point of the bracket.
        let span = r_hi - r_lo;
        let mut a = if span > 0.0 {
            lo - r_lo * (hi - lo) / span
        } else {
            0.5 * (lo + hi)
        };
        let mut thrust = eval(a).2;
        for _ in 0..100 {
            let (r, dr, t) = eval(a);
            thrust = t;
            if r.abs() <= tol {
                break;
            }
            if r < 0.0 {
                lo = a;
            } else {
                hi = a;
            }
            let newton = a - r / dr;
            a = if newton.is_finite() && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 4.0 * f64::EPSILON * (1.0 + a.abs()) {
                thrust = eval(a).2;
                break;
            }
        }
        if !l.thrust_n.contains(thrust) {
            return Err(TrimError::ThrustOutOfRange {
                required_n: thrust,
                attack_rad: a,
                min_n: l.thrust_n.min,
                max_n: l.thrust_n.max,
            });
        }
        Ok((thrust, sigma, a))
    }

    /// The full trimmed state at `position`: `[position, gamma, chi, v, T, sigma, alpha]`.
    pub fn trim_state(
        &self,
        position: &Vector3<f64>,
        gamma: f64,
        chi: f64,
        v: f64,
        wind: &WindSample,
    ) -> Result<State, TrimError> {
        let (t, sigma, alpha) = self.trim(gamma, chi, v, wind)?;
        Ok(State::from([
            position.x, position.y, position.z, gamma, chi, v, t, sigma, alpha,
        ]))
    }
}

// sin and cos of one angle from one range reduction: the four angles of the state are the
// model's main cost (libm's sin and cos each redo the reduction, and the integrator's stages
// wait on them; this is ~25 % faster per `derivative` on the project machine). Derived here,
// not copied: for |x| <= pi/4 no reduction; otherwise Cody-Waite `r = x - k pi/2` with pi/2
// split as HI (26 significant bits, so k HI is exact for |k| < 2^27) + MID (the rest of the
// f64 pi/2, <= 27 bits, exact products too) + LO (pi/2 minus its f64 value, = cos(f64 pi/2)).
// Then the Taylor series of sin to r^15 and cos to r^16 on |r| <= pi/4, whose truncation
// errors (pi/4)^17/17! and (pi/4)^18/18! are below 1e-16 of the result, evaluated by Estrin's
// scheme (a short dependency chain). Accuracy ~1 ulp (tested against std); |x| >= 1e6 and
// non-finite x use std.
const PIO2_HI: f64 = f64::from_bits(FRAC_PI_2.to_bits() & !((1u64 << 27) - 1));
const PIO2_MID: f64 = FRAC_PI_2 - PIO2_HI;
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer (|t| < 2^51).
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// (-1)^(n+1) / (2n+3)!, n = 0..7: sin r = r + r z sum S[n] z^n, z = r^2.
const SIN_TAYLOR: [f64; 7] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
/// (-1)^(n+1) / (2n+2)!, n = 0..8: cos r = 1 + z sum C[n] z^n.
const COS_TAYLOR: [f64; 8] = [
    -0.5,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

#[inline]
fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    let (r, quadrant) = if ax <= FRAC_PI_4 {
        (x, 0)
    } else if ax < 1.0e6 {
        let k = (x * FRAC_2_PI + ROUNDER) - ROUNDER;
        // k mod 4 (two's complement keeps it in 0..=3 for negative k).
        (
            ((x - k * PIO2_HI) - k * PIO2_MID) - k * PIO2_LO,
            (k as i64) & 3,
        )
    } else {
        return x.sin_cos();
    };
    let (s, c) = (&SIN_TAYLOR, &COS_TAYLOR);
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (s[0] + s[1] * z) + (s[2] + s[3] * z) * z2 + ((s[4] + s[5] * z) + s[6] * z2) * z4;
    let pc = (c[0] + c[1] * z)
        + (c[2] + c[3] * z) * z2
        + ((c[4] + c[5] * z) + (c[6] + c[7] * z) * z2) * z4;
    let (sin, cos) = (r + r * z * ps, 1.0 + z * pc);
    match quadrant {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// The wind rate W' projected on the flight-path triad: `(W'.e_V, W'.e_gamma, W'.e_chi, W'.h)`
/// with `h = (cos chi, sin chi, 0)` the horizontal heading (`h = cos gamma e_V - sin gamma
/// e_gamma`, and `d e_chi / d chi = -h`).
#[inline]
fn wind_rate_projections(
    wr: &Vector3<f64>,
    sg: f64,
    cg: f64,
    sc: f64,
    cc: f64,
) -> (f64, f64, f64, f64) {
    let w_h = cc * wr.x + sc * wr.y;
    (
        cg * w_h + sg * wr.z,
        cg * wr.z - sg * w_h,
        cc * wr.y - sc * wr.x,
        w_h,
    )
}

impl Dynamics<9, 3> for Airship {
    /// Thesis (4.39): `X' = f0(X) + f1 U + f2 W` with the re-derived signs of the module doc.
    fn derivative(&self, x: &State, u: &Control, wind: &WindSample) -> State {
        let (sg, cg) = sin_cos(x[GAMMA]);
        let (sc, cc) = sin_cos(x[CHI]);
        let (ss, cs) = sin_cos(x[BANK]);
        let (sa, ca) = sin_cos(x[ATTACK]);
        let v = x[SPEED];
        let t = x[THRUST];
        let (lift, drag) = self.lift_drag(v, x[ATTACK]);
        let n = t * sa + lift;
        let (w_v, w_g, w_c, _) = wind_rate_projections(&wind.rate_mps2, sg, cg, sc, cc);
        let m = self.mass_kg;
        let db = self.excess_buoyancy_n;
        let inv_v = 1.0 / v;
        let w = &wind.velocity_mps;
        State::from([
            // Thesis (4.46) plus the wind W1 (4.45).
            v * cc * cg + w.x,
            v * sc * cg + w.y,
            v * sg + w.z,
            // Thesis (4.47) + Bw W' (4.48), re-derived (module doc).
            self.inv_m33 * (n * cs + db * cg - m * w_g) * inv_v,
            self.inv_m22 * (n * ss - m * w_c) * inv_v / cg,
            self.inv_m11 * (t * ca - drag + db * sg - m * w_v),
            // Thesis (4.44): the actuator states integrate the virtual controls.
            u[0],
            u[1],
            u[2],
        ])
    }

    fn position(&self, x: &State) -> Vector3<f64> {
        Vector3::new(x[0], x[1], x[2])
    }

    /// Clamps `[T', sigma', alpha']` to the rate limits of Table 4.5.
    fn saturate(&self, u: &Control) -> Control {
        let l = &self.limits;
        let c = |i: Interval, x: f64| x.clamp(i.min, i.max);
        Control::new(
            c(l.thrust_rate_n_per_s, u[0]),
            c(l.bank_rate_radps, u[1]),
            c(l.attack_rate_radps, u[2]),
        )
    }

    /// The actuator states T, sigma, alpha clamped to their ranges ([`Airship::clamp_actuators`]).
    fn project(&self, x: &State) -> State {
        self.clamp_actuators(x)
    }
}

impl Linearize<9, 3> for Airship {
    /// Thesis (4.56)-(4.60): `A = [0 Aa 0; 0 Ab Ac; 0 0 0]`, `B = [0; 0; I]`, differentiated
    /// from the re-derived (4.47); Ab also carries the partials of the wind-rate terms Bw W'
    /// (zero in calm or steady wind, which is the thesis's case).
    fn jacobians(
        &self,
        x: &State,
        _u: &Control,
        wind: &WindSample,
    ) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>) {
        let (sg, cg) = sin_cos(x[GAMMA]);
        let (sc, cc) = sin_cos(x[CHI]);
        let (ss, cs) = sin_cos(x[BANK]);
        let (sa, ca) = sin_cos(x[ATTACK]);
        let v = x[SPEED];
        let t = x[THRUST];
        let qs = self.half_rho_s * v * v;
        let cla = self.aero.lift_slope_per_rad;
        let k = self.aero.induced_drag_factor;
        let cl = self.cl0 + cla * x[ATTACK];
        let lift = qs * cl;
        let drag = qs * (self.cd0 + k * cl * cl);
        // L_V = 2 L / V, D_V = 2 D / V, L_alpha = q S CL_alpha, D_alpha = q S 2 K CL CL_alpha.
        let lift_v = 2.0 * lift / v;
        let drag_v = 2.0 * drag / v;
        let lift_a = qs * cla;
        let drag_a = qs * 2.0 * k * cl * cla;
        let n = t * sa + lift;
        let n_a = t * ca + lift_a;
        let (w_v, w_g, w_c, w_h) = wind_rate_projections(&wind.rate_mps2, sg, cg, sc, cc);
        let m = self.mass_kg;
        let db = self.excess_buoyancy_n;
        let iv = 1.0 / v;
        let icg = 1.0 / cg;
        let (a11, a22, a33) = (self.inv_m11, self.inv_m22, self.inv_m33);
        let gamma_dot = a33 * (n * cs + db * cg - m * w_g) * iv;
        let chi_dot = a22 * (n * ss - m * w_c) * iv * icg;

        let mut a = SMatrix::<f64, 9, 9>::zeros();
        // Aa (4.58): d(x', y', z') / d(gamma, chi, V).
        a[(0, GAMMA)] = -v * cc * sg;
        a[(0, CHI)] = -v * sc * cg;
        a[(0, SPEED)] = cc * cg;
        a[(1, GAMMA)] = -v * sc * sg;
        a[(1, CHI)] = v * cc * cg;
        a[(1, SPEED)] = sc * cg;
        a[(2, GAMMA)] = v * cg;
        a[(2, SPEED)] = sg;
        // Ab (4.59) and Ac (4.60), gamma' row; d e_gamma/d gamma = -e_V, d e_gamma/d chi = -sin gamma e_chi.
        a[(3, GAMMA)] = a33 * (m * w_v - db * sg) * iv;
        a[(3, CHI)] = a33 * m * sg * w_c * iv;
        a[(3, SPEED)] = a33 * lift_v * cs * iv - gamma_dot * iv;
        a[(3, THRUST)] = a33 * sa * cs * iv;
        a[(3, BANK)] = -a33 * n * ss * iv;
        a[(3, ATTACK)] = a33 * n_a * cs * iv;
        // chi' row; e_chi does not depend on gamma, d e_chi/d chi = -h.
        a[(4, GAMMA)] = chi_dot * sg * icg;
        a[(4, CHI)] = a22 * m * w_h * iv * icg;
        a[(4, SPEED)] = a22 * lift_v * ss * iv * icg - chi_dot * iv;
        a[(4, THRUST)] = a22 * sa * ss * iv * icg;
        a[(4, BANK)] = a22 * n * cs * iv * icg;
        a[(4, ATTACK)] = a22 * n_a * ss * iv * icg;
        // V' row; d e_V/d gamma = e_gamma, d e_V/d chi = cos gamma e_chi.
        a[(5, GAMMA)] = a11 * (db * cg - m * w_g);
        a[(5, CHI)] = -a11 * m * cg * w_c;
        a[(5, SPEED)] = -a11 * drag_v;
        a[(5, THRUST)] = a11 * ca;
        a[(5, ATTACK)] = -a11 * (t * sa + drag_a);

        // B (4.57).
        let mut b = SMatrix::<f64, 9, 3>::zeros();
        b[(THRUST, 0)] = 1.0;
        b[(BANK, 1)] = 1.0;
        b[(ATTACK, 2)] = 1.0;
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::numeric_jacobians;

    fn interval(min: f64, max: f64) -> Interval {
        Interval { min, max }
    }

    /// The airship of thesis Tables 4.5 / 4.6 (as in `missions/airship.mission`).
    use super::table_4_6;

    /// The Table 4.6 airship in air of the density at which it is neutrally buoyant
    /// (rho = m / volume = 0.802 kg/m^3, the ISA density near 4.2 km).
    fn archimedes(ir: &ir::Airship) -> Airship {
        let aero = AeroParams {
            buoyancy: Buoyancy::Archimedes,
            ..AeroParams::default()
        };
        Airship::with_aero(ir, aero)
    }

    fn neutral() -> Airship {
        let ir = table_4_6();
        let aero = AeroParams {
            air_density_kg_m3: ir.mass_kg / ir.volume_m3,
            ..AeroParams::default()
        };
        Airship::with_aero(&ir, aero)
    }

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    fn state(gamma: f64, chi: f64, v: f64, t: f64, sigma: f64, alpha: f64) -> State {
        State::from([10.0, -20.0, 100.0, gamma, chi, v, t, sigma, alpha])
    }

    /// Relative closeness with an absolute floor: `|a - b| <= rel max(|a|, |b|) + abs`.
    fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()) + abs
    }

    #[test]
    fn sin_cos_matches_std_to_an_ulp() {
        // The reduction constant LO is pi/2 minus its f64 value, which is cos(f64 pi/2).
        assert!(close(PIO2_LO, FRAC_PI_2.cos(), 1e-15, 0.0));
        // Each of ours and std's is within ~1 ulp of the truth: 2 eps of the magnitude (or of
        // 1 near zeros of sin and cos, where both carry the absolute error of the reduction).
        let mut x = -2000.0;
        while x < 2000.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                close(s, s0, 2.0 * f64::EPSILON, 2.0 * f64::EPSILON),
                "sin({x}): {s} vs {s0}"
            );
            assert!(
                close(c, c0, 2.0 * f64::EPSILON, 2.0 * f64::EPSILON),
                "cos({x}): {c} vs {c0}"
            );
            x += 0.000_731;
        }
        // The edges of the reduction: |x| = pi/4 (no reduction / reduction) and the quadrants.
        for x in [
            FRAC_PI_4,
            -FRAC_PI_4,
            FRAC_PI_4 * (1.0 + f64::EPSILON),
            FRAC_PI_2,
            PI,
            -1.5 * PI,
            999_999.0,
        ] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(
                close(s, s0, 2.0 * f64::EPSILON, 2.0 * f64::EPSILON)
                    && close(c, c0, 2.0 * f64::EPSILON, 2.0 * f64::EPSILON),
                "{x}"
            );
        }
        // Small arguments keep their relative accuracy; huge and non-finite ones go to std.
        for x in [1e-300, -1e-20, 1e-8, 0.0] {
            assert!(
                close(sin_cos(x).0, x.sin(), f64::EPSILON, 0.0)
                    && close(sin_cos(x).1, 1.0, f64::EPSILON, 0.0)
            );
        }
        assert!(close(sin_cos(3e7).0, 3e7f64.sin(), 0.0, 0.0));
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn constructor_precomputes_the_table_4_6_constants() {
        let a = Airship::new(&table_4_6());
        let rho_vol = RHO_SEA_LEVEL * 2181.7;
        // Products of a few exactly known factors: within a few roundings.
        let tol = 1e-12;
        assert!(close(a.added_mass_kg().x, 0.082 * rho_vol, tol, 0.0));
        assert!(close(a.added_mass_kg().y, 0.860 * rho_vol, tol, 0.0));
        assert!(close(a.added_mass_kg().z, 0.860 * rho_vol, tol, 0.0));
        assert!(close(
            a.reference_area_m2(),
            2181.7f64.cbrt().powi(2),
            tol,
            0.0
        ));
        // By default the ballonets hold it neutral; with Archimedes' buoyancy at sea level the
        // Table 4.6 airship is about 9 kN lighter than the air it displaces.
        assert!(close(a.buoyancy_n(), a.weight_n(), tol, 0.0));
        let physical = archimedes(&table_4_6());
        assert!(close(physical.buoyancy_n(), rho_vol * G0, tol, 0.0));
        assert!(close(a.weight_n(), 1750.0 * G0, tol, 0.0));
        assert!(close(physical.excess_buoyancy_n(), 9047.4, 1e-5, 0.0));
        // Slender-body slope of a 4:1 hull and Munk's induced-drag factor for the same span.
        assert!(close(a.aero().lift_slope_per_rad, 0.95958, 1e-5, 0.0));
        assert!(close(a.aero().induced_drag_factor, 0.52106, 1e-4, 0.0));
    }

    #[test]
    fn calm_kinematics_is_airspeed_along_the_flight_direction() {
        let a = Airship::new(&table_4_6());
        let x = state(deg(5.0), deg(45.0), 10.0, 3000.0, 0.1, -0.05);
        let f = a.derivative(&x, &Control::zeros(), &WindSample::calm());
        let (g, c) = (deg(5.0), deg(45.0));
        let e = Vector3::new(c.cos() * g.cos(), c.sin() * g.cos(), g.sin());
        // One product of rounded sines and cosines: a few ulps of V.
        for i in 0..3 {
            assert!(
                close(f[i], 10.0 * e[i], 1e-14, 1e-14),
                "axis {i}: {} vs {}",
                f[i],
                10.0 * e[i]
            );
        }
        assert!(close(f.fixed_rows::<3>(0).norm(), 10.0, 1e-14, 0.0));
    }

    #[test]
    fn wind_velocity_adds_exactly_to_the_position_rate_only() {
        let a = Airship::new(&table_4_6());
        let x = state(deg(-3.0), deg(200.0), 8.0, 1500.0, -0.2, 0.1);
        let u = Control::new(10.0, 0.01, -0.02);
        let calm = a.derivative(&x, &u, &WindSample::calm());
        let w = Vector3::new(3.0, -1.5, 0.5);
        let windy = a.derivative(&x, &u, &WindSample::steady(w));
        // x' = (V e + W): one extra addition, exact to one rounding of the sum.
        for i in 0..3 {
            assert!(close(windy[i] - calm[i], w[i], 1e-15, 1e-15));
        }
        // A steady wind does not change the air-relative dynamics.
        for i in 3..9 {
            assert!(close(windy[i], calm[i], 0.0, 0.0));
        }
        assert!(
            close(calm[6], 10.0, 0.0, 0.0)
                && close(calm[7], 0.01, 0.0, 0.0)
                && close(calm[8], -0.02, 0.0, 0.0)
        );
    }

    /// Zero thrust and an angle of attack of zero lift: only buoyancy, weight and drag act.
    fn unpowered_level(a: &Airship) -> State {
        let alpha_zero_lift = -a.cl0 / a.aero().lift_slope_per_rad;
        state(0.0, deg(30.0), 5.0, 0.0, 0.0, alpha_zero_lift)
    }

    #[test]
    fn lighter_than_air_rises_and_heavier_sinks() {
        let archimedes = AeroParams {
            buoyancy: Buoyancy::Archimedes,
            ..AeroParams::default()
        };
        let light = Airship::with_aero(&table_4_6(), archimedes);
        let heavy = Airship::with_aero(
            &ir::Airship {
                mass_kg: 3500.0,
                ..table_4_6()
            },
            archimedes,
        );
        assert!(light.excess_buoyancy_n() > 0.0 && heavy.excess_buoyancy_n() < 0.0);
        for a in [light, heavy] {
            let x = unpowered_level(&a);
            assert!(a.lift_drag(x[SPEED], x[ATTACK]).0.abs() < 1e-9);
            let f = a.derivative(&x, &Control::zeros(), &WindSample::calm());
            // Level: gamma' = (B - m g) / ((m + m33) V), its sign that of B - m g.
            let expected = a.excess_buoyancy_n() / ((a.mass_kg() + a.added_mass_kg().z) * x[SPEED]);
            assert!(close(f[GAMMA], expected, 1e-9, 1e-15));
            assert!(f[GAMMA] * a.excess_buoyancy_n() > 0.0);
            // Wings level: no turn; drag alone decelerates.
            assert!(f[CHI].abs() < 1e-15 && f[SPEED] < 0.0);
            // Climbing, B - m g pushes along the path: V'(gamma) - V'(0) = (B - m g) sin gamma / (m + m11).
            let mut climbing = x;
            climbing[GAMMA] = deg(10.0);
            let g = a.derivative(&climbing, &Control::zeros(), &WindSample::calm());
            let dv = a.excess_buoyancy_n() * deg(10.0).sin() / (a.mass_kg() + a.added_mass_kg().x);
            assert!(close(g[SPEED] - f[SPEED], dv, 1e-9, 1e-12));
        }
    }

    #[test]
    fn thrust_accelerates_lift_climbs_and_positive_bank_turns_toward_increasing_heading() {
        let a = neutral();
        let calm = WindSample::calm();
        let u = Control::zeros();
        let base = state(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
        let f0 = a.derivative(&base, &u, &calm);
        let mut thrust = base;
        thrust[THRUST] = 1000.0;
        assert!(a.derivative(&thrust, &u, &calm)[SPEED] > f0[SPEED]);
        // Neutral buoyancy, CL0 > 0 at alpha = 0: the lift makes it climb.
        assert!(f0[GAMMA] > 0.0);
        let mut banked = base;
        banked[BANK] = deg(10.0);
        let f = a.derivative(&banked, &u, &calm);
        assert!(f[CHI] > 0.0 && f[GAMMA] < f0[GAMMA]);
    }

    #[test]
    fn an_increasing_tailwind_slows_the_airspeed_as_bw_says() {
        let a = Airship::new(&table_4_6());
        let x = state(deg(5.0), deg(45.0), 10.0, 3000.0, 0.1, -0.1);
        let u = Control::zeros();
        let calm = a.derivative(&x, &u, &WindSample::calm());
        let e_v = Vector3::new(
            deg(45.0).cos() * deg(5.0).cos(),
            deg(45.0).sin() * deg(5.0).cos(),
            deg(5.0).sin(),
        );
        let rate = 0.5 * e_v;
        let gusty = WindSample {
            velocity_mps: Vector3::zeros(),
            rate_mps2: rate,
        };
        let f = a.derivative(&x, &u, &gusty);
        // The air moves forward faster: the airspeed drops by m |W'| / (m + m11); the path
        // angle and heading rates do not change (W' is along e_V).
        let expected = -a.mass_kg() * 0.5 / (a.mass_kg() + a.added_mass_kg().x);
        assert!(close(f[SPEED] - calm[SPEED], expected, 1e-12, 1e-14));
        assert!(close(f[GAMMA], calm[GAMMA], 0.0, 1e-15) && close(f[CHI], calm[CHI], 0.0, 1e-15));
        // And the whole wind-rate effect is Bw W' (4.48), for any W'.
        let rate = Vector3::new(0.3, -0.7, 0.2);
        let f = a.derivative(
            &x,
            &u,
            &WindSample {
                velocity_mps: Vector3::zeros(),
                rate_mps2: rate,
            },
        );
        let bw = a.wind_input(&x) * rate;
        for i in 0..3 {
            assert!(close(f[GAMMA + i] - calm[GAMMA + i], bw[i], 1e-10, 1e-15));
        }
        // An updraft rate W'z > 0 lowers the air-relative path angle.
        assert!(a.wind_input(&x)[(0, 2)] < 0.0);
    }

    /// States for the Jacobian tests: the thesis operating point (gamma 5 deg, chi 45 deg,
    /// V 10 m/s) with actuator values near its trim, a descending banked turn, a slow climb
    /// with positive attack, each in calm air and with a wind rate.
    fn jacobian_cases() -> Vec<(State, WindSample)> {
        let gust = WindSample {
            velocity_mps: Vector3::new(4.0, -2.0, 1.0),
            rate_mps2: Vector3::new(0.4, 0.25, -0.3),
        };
        let states = [
            state(deg(5.0), deg(45.0), 10.0, 2600.0, 0.0, deg(-13.3)),
            state(deg(5.0), deg(45.0), 10.0, 3000.0, deg(8.0), deg(-10.0)),
            state(deg(-12.0), deg(300.0), 14.0, 500.0, deg(-14.0), deg(3.0)),
            state(deg(30.0), deg(-100.0), 3.0, 9000.0, deg(2.0), deg(12.0)),
        ];
        states
            .iter()
            .flat_map(|x| [(*x, WindSample::calm()), (*x, gust)])
            .collect()
    }

    #[test]
    fn jacobians_match_central_differences() {
        // numeric_jacobians steps h = 6e-6 (1 + |x_j|): its truncation error is ~h^2 f''' / 6,
        // about 1e-11 relative here, and its rounding error ~eps |f| / h, about 4e-11 |f|.
        // 1e-6 relative on every entry leaves four orders of margin; entries that vanish (or
        // nearly, e.g. chi' tan gamma near trim) cannot be compared relatively, so they get an
        // absolute floor of 1e-9 times the largest entry of their row, still ~25 times above
        // the rounding noise.
        for a in [Airship::new(&table_4_6()), neutral()] {
            for (x, w) in jacobian_cases() {
                let u = Control::new(20.0, 0.01, -0.02);
                let (ja, jb) = a.jacobians(&x, &u, &w);
                let (na, nb) = numeric_jacobians(&a, &x, &u, &w);
                for i in 0..9 {
                    let row_max = (0..9).map(|j| ja[(i, j)].abs()).fold(0.0, f64::max);
                    for j in 0..9 {
                        assert!(
                            close(ja[(i, j)], na[(i, j)], 1e-6, 1e-9 * row_max),
                            "df/dx ({i}, {j}) at {x:?}, {w:?}: analytic {} numeric {}",
                            ja[(i, j)],
                            na[(i, j)]
                        );
                    }
                    for j in 0..3 {
                        assert!(
                            close(jb[(i, j)], nb[(i, j)], 1e-6, 1e-12),
                            "df/du ({i}, {j})"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn control_jacobian_is_the_augmentation() {
        let a = Airship::new(&table_4_6());
        let (x, w) = jacobian_cases()[1];
        let (_, b) = a.jacobians(&x, &Control::zeros(), &w);
        let mut expected = SMatrix::<f64, 9, 3>::zeros();
        expected.fixed_view_mut::<3, 3>(6, 0).fill_with_identity();
        assert!((b - expected).norm() < 1e-300);
    }

    /// `gamma', chi', V'` at the trim of `(gamma, chi, v, wind)`.
    fn residual(
        a: &Airship,
        gamma: f64,
        chi: f64,
        v: f64,
        wind: &WindSample,
    ) -> (State, Vector3<f64>) {
        let x = a
            .trim_state(&Vector3::zeros(), gamma, chi, v, wind)
            .expect("a trim exists");
        let f = a.derivative(&x, &Control::zeros(), wind);
        (x, Vector3::new(f[GAMMA], f[CHI], f[SPEED]))
    }

    // The solver stops at a force residual of 1e-13 of the forces at play (~5e4 N, so ~5e-9 N),
    // i.e. gamma', chi' ~ 5e-9 / ((m + m33) V) ~ 1e-13 rad/s and V' ~ 2e-12 m/s^2; the
    // evaluation itself rounds at ~1e-16 of the ~1e4 N terms. 1e-10 is a safe bound.
    const TRIM_TOL: f64 = 1e-10;

    #[test]
    fn trim_at_the_thesis_operating_point_is_steady() {
        let a = neutral();
        let (g, c, v) = (deg(5.0), deg(45.0), 10.0);
        let (x, r) = residual(&a, g, c, v, &WindSample::calm());
        assert!(r.amax() < TRIM_TOL, "residual {r:?}");
        // Straight flight in calm air: wings level; the 0.31 CL0 is cancelled by a nose-down
        // attitude; the thrust balances drag plus the weight component along the climb.
        assert!(x[BANK].abs() < 1e-15);
        assert!(x[ATTACK] < 0.0 && a.limits().attack_rad.contains(x[ATTACK]));
        assert!(x[THRUST] > 0.0 && a.limits().thrust_n.contains(x[THRUST]));
        // The same in a steady wind: the trim depends only on the wind rate.
        let steady = WindSample::steady(Vector3::new(5.0, -3.0, 0.5));
        let (y, r) = residual(&a, g, c, v, &steady);
        assert!(r.amax() < TRIM_TOL && (y - x).amax() < 1e-12);
    }

    #[test]
    fn the_default_airship_trims_at_the_thesis_operating_point() {
        // Sea-level density, neutral buoyancy: the thrust balances the drag at 10 m/s and the
        // attack angle cancels the CL0 lift (docs/models.md, "Thesis operating point").
        let a = Airship::new(&table_4_6());
        let (x, r) = residual(&a, deg(5.0), deg(45.0), 10.0, &WindSample::calm());
        assert!(r.amax() < TRIM_TOL, "residual {r:?}");
        assert!((x[THRUST] - 3961.0).abs() < 0.5, "T = {}", x[THRUST]);
        assert!(
            (x[ATTACK].to_degrees() + 13.33).abs() < 0.01,
            "alpha = {}",
            x[ATTACK].to_degrees()
        );
        assert!(x[BANK].abs() < 1e-15);
    }

    #[test]
    fn a_heavy_airship_trims_near_zero_attack_and_turns_by_bank() {
        // Heavy by its zero-incidence lift at 10 m/s: at the thesis point the trim needs the
        // lift of alpha ~ 0 (slightly below: cos(5 deg) of the heaviness, and T sin(alpha)).
        let ir = table_4_6();
        let a = Airship::with_aero(&ir, AeroParams::heavy_for_cruise(&ir, 10.0));
        let (x, r) = residual(&a, deg(5.0), deg(45.0), 10.0, &WindSample::calm());
        assert!(r.amax() < TRIM_TOL, "residual {r:?}");
        assert!(
            x[ATTACK].abs() < deg(1.0),
            "alpha = {}",
            x[ATTACK].to_degrees()
        );
        // A steady turn: the rates asked for are the rates obtained, with bank toward the turn.
        let rates = Vector3::new(0.0, 0.004, 0.0);
        let (t, sigma, alpha) = a
            .trim_rates(deg(5.0), deg(45.0), 10.0, &rates, &WindSample::calm())
            .expect("a gentle turn trims");
        let x = State::from([0.0, 0.0, 0.0, deg(5.0), deg(45.0), 10.0, t, sigma, alpha]);
        let d = a.derivative(&x, &Control::zeros(), &WindSample::calm());
        let got = Vector3::new(d[GAMMA], d[CHI], d[SPEED]);
        assert!((got - rates).amax() < 1e-12, "{got} vs {rates}");
        assert!(sigma > 0.0);
    }

    #[test]
    fn trims_are_steady_across_conditions() {
        let heavy = archimedes(&ir::Airship {
            mass_kg: 2900.0,
            ..table_4_6()
        });
        let gust = WindSample {
            velocity_mps: Vector3::new(2.0, 1.0, 0.0),
            rate_mps2: Vector3::new(0.05, -0.08, 0.02),
        };
        // Near neutral buoyancy the normal force is small, so a lateral wind rate tilts it
        // far: this one is mostly a growing updraft, with a small cross component.
        let downdraft = WindSample {
            velocity_mps: Vector3::zeros(),
            rate_mps2: Vector3::new(-0.02, 0.02, 0.3),
        };
        let cases = [
            (neutral(), deg(0.0), deg(0.0), 10.0, WindSample::calm()),
            (neutral(), deg(-5.0), deg(225.0), 12.0, WindSample::calm()),
            (neutral(), deg(5.0), deg(45.0), 10.0, downdraft),
            (heavy, deg(0.0), deg(90.0), 12.0, WindSample::calm()),
            (heavy, deg(3.0), deg(-30.0), 14.0, gust),
        ];
        for (a, g, c, v, w) in cases {
            let (x, r) = residual(&a, g, c, v, &w);
            assert!(r.amax() < TRIM_TOL, "residual {r:?} at {x:?}");
            let calm_straight = w.rate_mps2.norm() < 1e-300;
            assert!(
                calm_straight == (x[BANK].abs() < 1e-15),
                "bank {} at {x:?}",
                x[BANK]
            );
        }
    }

    #[test]
    fn trim_reports_what_is_out_of_range() {
        let (g, c, v) = (deg(5.0), deg(45.0), 10.0);
        let calm = WindSample::calm();
        // At sea level the Table 4.6 airship is 9 kN light: no attack within 15 deg holds it.
        let sea = archimedes(&table_4_6());
        match sea.trim(g, c, v, &calm) {
            Err(
                e @ TrimError::AttackOutOfRange {
                    required_n,
                    max_n,
                    min_n,
                    ..
                },
            ) => {
                assert!(required_n < min_n && min_n < max_n, "{e}");
                assert!(
                    e.to_string()
                        .contains("no angle of attack in -15.00 .. 15.00 deg trims"),
                    "{e}"
                );
            }
            other => panic!("expected AttackOutOfRange, got {other:?}"),
        }
        // Too little thrust for the drag at 20 m/s.
        let weak = Airship::with_aero(
            &ir::Airship {
                thrust_n: interval(0.0, 2000.0),
                ..table_4_6()
            },
            *neutral().aero(),
        );
        match weak.trim(0.0, 0.0, 20.0, &calm) {
            Err(e @ TrimError::ThrustOutOfRange { required_n, .. }) => {
                assert!(
                    required_n > 2000.0
                        && e.to_string()
                            .contains("outside the thrust range 0 .. 2000 N"),
                    "{e}"
                );
            }
            other => panic!("expected ThrustOutOfRange, got {other:?}"),
        }
        // A strong lateral wind rate needs a steep bank.
        let side = WindSample {
            velocity_mps: Vector3::zeros(),
            rate_mps2: Vector3::new(-3.0, 3.0, 0.0),
        };
        match neutral().trim(0.0, deg(45.0), 10.0, &side) {
            Err(e @ TrimError::BankOutOfRange { required_rad, .. }) => {
                assert!(
                    required_rad.abs() > deg(15.0)
                        && e.to_string().contains("bank range -15.00 .. 15.00 deg"),
                    "{e}"
                );
            }
            other => panic!("expected BankOutOfRange, got {other:?}"),
        }
        assert!(matches!(
            neutral().trim(0.0, 0.0, 0.0, &calm),
            Err(TrimError::InvalidCondition { .. })
        ));
        assert!(matches!(
            neutral().trim(deg(95.0), 0.0, 5.0, &calm),
            Err(TrimError::InvalidCondition { .. })
        ));
    }

    #[test]
    fn saturate_clamps_the_rates_and_clamp_actuators_the_states() {
        let a = Airship::new(&table_4_6());
        let u = a.saturate(&Control::new(80.0, -1.0, 0.01));
        assert!(
            close(u[0], 50.0, 0.0, 0.0)
                && close(u[1], -deg(5.0), 0.0, 0.0)
                && close(u[2], 0.01, 0.0, 0.0)
        );
        let x = state(0.1, 0.2, 9.0, 12000.0, deg(20.0), deg(-16.0));
        let y = a.clamp_actuators(&x);
        assert!(close(y[THRUST], 10000.0, 0.0, 0.0));
        assert!(close(y[BANK], deg(15.0), 0.0, 0.0) && close(y[ATTACK], -deg(15.0), 0.0, 0.0));
        assert!((0..6).all(|i| close(y[i], x[i], 0.0, 0.0)));
        let inside = state(0.1, 0.2, 9.0, 500.0, 0.1, -0.1);
        assert!((a.clamp_actuators(&inside) - inside).amax() < 1e-300);
    }
}
