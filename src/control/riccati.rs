//! The continuous algebraic Riccati equation (CARE) of the thesis's controllers (thesis 4.26):
//!
//! ```text
//! A'P + PA - P B R^-1 B' P + Q = 0
//! ```
//!
//! solved for its stabilising solution P (the one for which `A - BK`, `K = R^-1 B'P`, is
//! Hurwitz), which defines the control Lyapunov function `L(X) = 1/2 X'PX` (thesis 4.25) of the
//! kinematic vehicle (6 states, thesis 4.29) and of the airship (9 states, thesis 4.55-4.60).
//!
//! Symbols, mapped once to the code: `A` (n x n) is `a`, `B` (n x m) is `b`, `Q` (n x n,
//! symmetric positive semi-definite) is `q`, `R` (m x m, symmetric positive definite) is `r`;
//! `G = B R^-1 B'` is `g`; the sign iterates `Z_k` of the Hamiltonian H are `z` (stored
//! transposed), `W = sign(H)` is `w`; the gain `K = R^-1 B'P` is `k`, the closed loop
//! `F = A - BK` is `closed`, the CARE residual `Res(P) = A'P + PA - PGP + Q` is `res`; the
//! balancing scale `D = diag(d)` is `d`.
//!
//! Method:
//!
//! 0. Symplectic balancing: the state scaling `x = D x~` (powers of 2) that evens out the
//!    rows and columns of H (Parlett & Reinsch 1969, restricted to symplectic diagonal
//!    similarities as in Benner 1997); the CARE of `(D^-1 A D, D^-1 B, D Q D, R)` has the
//!    solution `D P D`. The airship's thrust (N) next to its angles (rad) needs it.
//! 1. The matrix sign function of the Hamiltonian `H = [[A, -G], [-Q, -A']]` by Newton's
//!    iteration `Z_{k+1} = (mu_k Z_k + (mu_k Z_k)^-1) / 2` with Byers's determinant scaling
//!    `mu_k = |det Z_k|^(-1/2n)` (Roberts 1980 for the sign function and its use on the
//!    Riccati equation; Byers 1987 for the scaling), finished near convergence by the
//!    inversion-free Newton-Schulz step `Z_{k+1} = Z_k (3I - Z_k^2) / 2` (Higham 2008). The
//!    stable invariant subspace of H is the range of `[I; P]` (`H [I; P] = [I; P] (A - GP)` is
//!    the CARE), and `W = sign(H)` is `-I` there, so `(W + I) [I; P] = 0`: P is the
//!    least-squares solution (QR) of `[W12; W22 + I] P = -[W11 + I; W21]`.
//! 2. Up to two Newton-Kleinman steps (Kleinman 1968): with `K = R^-1 B'P` and `F = A - BK`,
//!    the next iterate solves the Lyapunov equation `F'P+ + P+F + Q + K'RK = 0`. Subtracting
//!    the same expression at P gives the equivalent correction form `F'X + XF = -Res(P)`,
//!    `P+ = P + X`, which is what is solved: the correction is small, so its rounding errors
//!    are too. Each Lyapunov equation is solved by Bartels & Stewart (1972) on the real Schur
//!    form `F = U T U'` (Francis's double-shift QR, written here). A step is taken only while
//!    the relative residual is above the rounding floor (4 eps) and it decreases: when the sign
//!    function already lands on the floor (the balanced thesis problems), no step is taken.
//! 3. P is symmetrised after every step. `A - BK` must be Hurwitz with a margin (see
//!    [`CareOptions::stability_margin`]): checked on the Schur form before a Newton step, and
//!    at the end by a Lyapunov certificate (two Cholesky factorisations), or the eigenvalues
//!    where the certificate does not apply.
//!
//! Cost (9 states, 3 inputs, `cargo bench --bench riccati`): the 18 x 18 sign iteration
//! dominates (6 to 8 iterations, each a Gauss-Jordan inversion or two products); a 9 x 9 solve
//! takes ~50 us on the project machine (2 shared cores; 47 to 54 us from run to run).

use nalgebra::{Cholesky, DMatrix, Dyn};

/// Tuning of [`solve_care_with`]. The defaults suit every problem of the thesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Cap on the sign iterations; [`RiccatiError::SignNotConverged`] past it.
    pub max_sign_iterations: usize,
    /// The sign iteration stops when the relative 1-norm change `||Z_{k+1} - Z_k|| / ||Z_{k+1}||`
    /// falls below this. The change estimates the error of `Z_k`, and the iteration converges
    /// quadratically, so `Z_{k+1}` is accurate to about half its square: 1e-7 gives ~1e-14,
    /// the rounding floor of a well-conditioned H (the Newton steps take it from there).
    pub sign_tolerance: f64,
    /// Newton-Kleinman refinement steps, at most. Refinement stops earlier once the relative
    /// residual reaches the rounding floor or stops decreasing.
    pub max_newton_steps: usize,
    /// `A - BK` counts as Hurwitz when its spectral abscissa is below `-stability_margin
    /// ||A - BK||_F`. Default `sqrt(eps)` = 1.5e-8: an eigenvalue at 0 of an uncontrollable
    /// or unobservable mode in a 2 x 2 Jordan block (a heading that drives the positions) is
    /// moved O(sqrt(eps) ||F||) by rounding, and could otherwise pass for a slow stable mode.
    /// (A mode that is uncontrollable yet weighted in Q also makes P, K and so ||F|| blow up,
    /// which this test then catches.) Checked before each Newton step and on the result.
    pub stability_margin: f64,
}

impl Default for CareOptions {
    fn default() -> Self {
        CareOptions {
            max_sign_iterations: 100,
            sign_tolerance: 1e-7,
            max_newton_steps: 2,
            stability_margin: f64::EPSILON.sqrt(),
        }
    }
}

/// The stabilising solution of the CARE and its quality. `A - BK` is checked Hurwitz with
/// spectral abscissa below `-stability_margin ||A - BK||_F` ([`CareOptions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// P, n x n, symmetric (exactly: it is symmetrised).
    pub p: DMatrix<f64>,
    /// The optimal gain `K = R^-1 B'P`, m x n (control `u = -K x`).
    pub k: DMatrix<f64>,
    /// `||A'P + PA - PGP + Q||_F` (Frobenius norm of the CARE residual), `G = B R^-1 B'`.
    pub residual_norm: f64,
    /// The residual relative to the size of the terms that cancel in it:
    /// `||Res||_F / (||Q||_F + ||A'P||_F + ||PA||_F + ||PGP||_F)` (0 when every term is 0).
    /// A backward-stable solver reaches a small multiple of the machine epsilon.
    pub relative_residual: f64,
    /// Iterations of the sign function (scaled Newton, then Newton-Schulz).
    pub sign_iterations: usize,
    /// Newton-Kleinman refinement steps taken.
    pub newton_steps: usize,
}

/// Why no stabilising solution was computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    #[error("the CARE needs at least one state and one input (n = {states}, m = {inputs})")]
    Empty { states: usize, inputs: usize },
    #[error(
        "{matrix} is {rows}x{cols}, expected {expected_rows}x{expected_cols} (n = states, \
         m = inputs, from A and B)"
    )]
    DimensionMismatch {
        matrix: &'static str,
        rows: usize,
        cols: usize,
        expected_rows: usize,
        expected_cols: usize,
    },
    #[error("{matrix} has a non-finite entry {value} at ({row}, {col})")]
    NonFinite {
        matrix: &'static str,
        row: usize,
        col: usize,
        value: f64,
    },
    #[error(
        "R must be symmetric positive definite: relative asymmetry {asymmetry:.1e}, smallest \
         eigenvalue of its symmetric part {min_eigenvalue:.3e}"
    )]
    RNotPositiveDefinite { asymmetry: f64, min_eigenvalue: f64 },
    #[error(
        "Q must be symmetric positive semi-definite: relative asymmetry {asymmetry:.1e}, \
         smallest eigenvalue of its symmetric part {min_eigenvalue:.3e}"
    )]
    QNotPositiveSemidefinite { asymmetry: f64, min_eigenvalue: f64 },
    #[error(
        "the Hamiltonian has an eigenvalue on the imaginary axis (sign iterate singular or not \
         finite at iteration {iteration}): (A, B) is not stabilisable or (A, Q) is not \
         detectable"
    )]
    ImaginaryAxisEigenvalue { iteration: usize },
    #[error(
        "the sign iteration did not converge in {iterations} iterations (relative change \
         {change:.1e}): the Hamiltonian has eigenvalues on or near the imaginary axis, (A, B) \
         is not stabilisable or (A, Q) is not detectable"
    )]
    SignNotConverged { iterations: usize, change: f64 },
    #[error(
        "the stable invariant subspace of the Hamiltonian is not the graph of a matrix: no \
         stabilising solution ((A, B) not stabilisable or (A, Q) not detectable)"
    )]
    NoStabilisingSolution,
    #[error(
        "A - BK is not Hurwitz (spectral abscissa {abscissa:.3e}): (A, B) is not stabilisable \
         or (A, Q) is not detectable"
    )]
    NotStabilising { abscissa: f64 },
    #[error("the Schur decomposition of A - BK did not converge")]
    SchurFailed,
}

/// Relative asymmetry `||M - M'||_F / ||M||_F` above which Q or R is rejected: far above the
/// rounding of any symmetric construction (C'C, D Q D), far below a real asymmetry.
const SYMMETRY_TOL: f64 = 1e-10;

/// Q is accepted as positive semi-definite when `Q + delta I` (delta = this times `||Q||_F`)
/// has a Cholesky factor: eigenvalues down to `-delta` are rounding, not indefiniteness.
const PSD_TOL: f64 = 1e-12;

/// Refinement stops once the relative residual is below this: a few roundings of the terms that
/// cancel (each entry of the residual sums ~4n products), so a further step cannot gain.
const REFINED: f64 = 4.0 * f64::EPSILON;

/// The scaling of the sign iteration is turned off once the relative change is below this
/// (Higham, Functions of Matrices, 2008, ch. 5): near convergence the scale factor is
/// ~1 and only adds rounding.
const UNSCALED_BELOW: f64 = 1e-2;

/// Solves the CARE `A'P + PA - P B R^-1 B'P + Q = 0` (thesis 4.26) for its stabilising
/// solution with the default [`CareOptions`].
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, RiccatiError> {
    solve_care_with(a, b, q, r, &CareOptions::default())
}

/// [`solve_care`] with explicit options.
pub fn solve_care_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<CareSolution, RiccatiError> {
    let n = check_dimensions(a, b, q, r)?;
    for (name, mat) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        check_finite(name, mat)?;
    }
    let q = symmetric_part(q, "Q")?;
    let r = symmetric_part(r, "R")?;
    check_psd(&q)?;
    let r_chol = match Cholesky::new(r.clone()) {
        Some(c) => c,
        None => {
            return Err(RiccatiError::RNotPositiveDefinite {
                asymmetry: 0.0,
                min_eigenvalue: min_eigenvalue(&r),
            })
        }
    };
    // G = B R^-1 B' = (L^-1 B')' (L^-1 B') with R = L L': symmetric positive semi-definite by
    // construction.
    let mut l_inv_bt = b.transpose();
    if !r_chol.l_dirty().solve_lower_triangular_mut(&mut l_inv_bt) {
        return Err(RiccatiError::RNotPositiveDefinite {
            asymmetry: 0.0,
            min_eigenvalue: min_eigenvalue(&r),
        });
    }
    let g = l_inv_bt.tr_mul(&l_inv_bt);

    // 1. Sign function of the symplectically balanced Hamiltonian (Roberts 1980, Byers 1987).
    let d = symplectic_balance(a, &g, &q);
    let a_bal = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    let g_bal = DMatrix::from_fn(n, n, |i, j| g[(i, j)] / (d[i] * d[j]));
    let q_bal = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);
    let (w, sign_iterations) = hamiltonian_sign(&a_bal, &g_bal, &q_bal, options)?;
    let p_bal = graph_solution(&w, n)?;
    let mut p = DMatrix::from_fn(n, n, |i, j| p_bal[(i, j)] / (d[i] * d[j]));

    // 2. Newton-Kleinman refinement (Kleinman 1968) in correction form.
    let mut eval = Evaluation::new(a, b, &q, &r_chol, &p);
    let mut newton_steps = 0;
    while newton_steps < options.max_newton_steps && eval.relative > REFINED {
        let closed = a - b * &eval.k;
        let (u, t) = real_schur(&closed).ok_or(RiccatiError::SchurFailed)?;
        // Kleinman's step needs a stabilising P: check it on the Schur form at hand.
        let abscissa = spectral_abscissa(&t);
        if !is_below(abscissa, -options.stability_margin * closed.norm()) {
            return Err(RiccatiError::NotStabilising { abscissa });
        }
        // F'X + XF = -Res(P): X = U Y U' with T'Y + YT = -U' Res U.
        let rhs = -(u.tr_mul(&eval.res) * &u);
        let Some(y) = quasi_triangular_lyapunov(&t, &rhs) else {
            break;
        };
        let mut p_next = &p + &u * y * u.transpose();
        symmetrise(&mut p_next);
        let next = Evaluation::new(a, b, &q, &r_chol, &p_next);
        if !is_below(next.norm, eval.norm) {
            // No gain (already at the rounding floor): keep P.
            break;
        }
        p = p_next;
        eval = next;
        newton_steps += 1;
    }

    // 3. The final closed loop: Lyapunov certificate, else its eigenvalues.
    let closed = a - b * &eval.k;
    let delta = options.stability_margin * closed.norm();
    if !hurwitz_certificate(&p, &q, &eval, delta) {
        let (_, t) = real_schur(&closed).ok_or(RiccatiError::SchurFailed)?;
        let abscissa = spectral_abscissa(&t);
        if !is_below(abscissa, -delta) {
            return Err(RiccatiError::NotStabilising { abscissa });
        }
    }
    Ok(CareSolution {
        p,
        k: eval.k,
        residual_norm: eval.norm,
        relative_residual: eval.relative,
        sign_iterations,
        newton_steps,
    })
}

/// `x < bound`, false for NaN: the checks below read "fail unless clearly below".
fn is_below(x: f64, bound: f64) -> bool {
    x < bound
}

/// A cheap proof that `F = A - BK` has spectral abscissa below `-delta` (Lyapunov's theorem):
/// at any symmetric P, `F'P + PF = Res - Q - PGP =: -M`, so `(F + delta I)'P + P(F + delta I)
/// = -(M - 2 delta P)`; if P and `M - 2 delta P` are positive definite (Cholesky), `F + delta
/// I` is Hurwitz. It holds whenever Q is positive definite and the residual small (the thesis's
/// case); when it does not (Q singular), the caller falls back to the eigenvalues.
fn hurwitz_certificate(p: &DMatrix<f64>, q: &DMatrix<f64>, eval: &Evaluation, delta: f64) -> bool {
    if Cholesky::new(p.clone()).is_none() {
        return false;
    }
    let mut m = q + &eval.pgp - &eval.res - p * (2.0 * delta);
    symmetrise(&mut m);
    Cholesky::new(m).is_some()
}

/// The gain and the CARE residual at one P.
struct Evaluation {
    k: DMatrix<f64>,
    pgp: DMatrix<f64>,
    res: DMatrix<f64>,
    norm: f64,
    relative: f64,
}

impl Evaluation {
    /// `K = R^-1 B'P`, `Res = A'P + PA - PGP + Q` with `PGP = (B'P)' K` and `A'P = (PA)'`
    /// (P symmetric), and the norms of [`CareSolution`].
    fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r_chol: &Cholesky<f64, Dyn>,
        p: &DMatrix<f64>,
    ) -> Self {
        let btp = b.tr_mul(p);
        let k = r_chol.solve(&btp);
        let pa = p * a;
        let pgp = btp.tr_mul(&k);
        let mut res = &pa + pa.transpose() - &pgp + q;
        symmetrise(&mut res);
        let norm = res.norm();
        let pa_norm = pa.norm();
        let scale = q.norm() + 2.0 * pa_norm + pgp.norm();
        let relative = if scale > 0.0 { norm / scale } else { 0.0 };
        Evaluation {
            k,
            pgp,
            res,
            norm,
            relative,
        }
    }
}

fn check_dimensions(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<usize, RiccatiError> {
    let n = a.nrows();
    let m = b.ncols();
    let expect = |matrix: &'static str, mat: &DMatrix<f64>, rows: usize, cols: usize| {
        if mat.nrows() == rows && mat.ncols() == cols {
            Ok(())
        } else {
            Err(RiccatiError::DimensionMismatch {
                matrix,
                rows: mat.nrows(),
                cols: mat.ncols(),
                expected_rows: rows,
                expected_cols: cols,
            })
        }
    };
    expect("A", a, n, n)?;
    expect("B", b, n, m)?;
    expect("Q", q, n, n)?;
    expect("R", r, m, m)?;
    if n == 0 || m == 0 {
        return Err(RiccatiError::Empty {
            states: n,
            inputs: m,
        });
    }
    Ok(n)
}

fn check_finite(matrix: &'static str, mat: &DMatrix<f64>) -> Result<(), RiccatiError> {
    for col in 0..mat.ncols() {
        for row in 0..mat.nrows() {
            let value = mat[(row, col)];
            if !value.is_finite() {
                return Err(RiccatiError::NonFinite {
                    matrix,
                    row,
                    col,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// `(M + M') / 2`, after checking that M is symmetric to [`SYMMETRY_TOL`].
fn symmetric_part(mat: &DMatrix<f64>, name: &'static str) -> Result<DMatrix<f64>, RiccatiError> {
    let sym = (mat + mat.transpose()) * 0.5;
    let norm = mat.norm();
    let asymmetry = if norm > 0.0 {
        (mat - mat.transpose()).norm() / norm
    } else {
        0.0
    };
    if asymmetry > SYMMETRY_TOL {
        let min_eigenvalue = min_eigenvalue(&sym);
        return Err(if name == "R" {
            RiccatiError::RNotPositiveDefinite {
                asymmetry,
                min_eigenvalue,
            }
        } else {
            RiccatiError::QNotPositiveSemidefinite {
                asymmetry,
                min_eigenvalue,
            }
        });
    }
    Ok(sym)
}

/// Q positive semi-definite to [`PSD_TOL`]: `Q + delta I` has a Cholesky factor.
fn check_psd(q: &DMatrix<f64>) -> Result<(), RiccatiError> {
    let n = q.nrows();
    let delta = PSD_TOL * q.norm() + f64::MIN_POSITIVE;
    let shifted = q + DMatrix::<f64>::identity(n, n) * delta;
    if Cholesky::new(shifted).is_some() {
        Ok(())
    } else {
        Err(RiccatiError::QNotPositiveSemidefinite {
            asymmetry: 0.0,
            min_eigenvalue: min_eigenvalue(q),
        })
    }
}

/// The smallest eigenvalue of a symmetric matrix (for error reports only).
fn min_eigenvalue(sym: &DMatrix<f64>) -> f64 {
    sym.symmetric_eigenvalues().min()
}

/// `M <- (M + M') / 2`.
fn symmetrise(mat: &mut DMatrix<f64>) {
    let n = mat.nrows();
    for j in 0..n {
        for i in (j + 1)..n {
            let v = 0.5 * (mat[(i, j)] + mat[(j, i)]);
            mat[(i, j)] = v;
            mat[(j, i)] = v;
        }
    }
}

/// `sign(H)` of the Hamiltonian `H = [[A, -G], [-Q, -A']]` (thesis 4.26 in Hamiltonian form)
/// by the determinant-scaled Newton iteration (Roberts 1980; Byers 1987), with the iteration
/// count. The iterates are kept transposed, `M = Z'` in nalgebra's column-major storage: the
/// same buffer read row-major is Z, the Gauss-Jordan kernel's layout, and the Newton-Schulz
/// polynomial commutes with the transposition.
fn hamiltonian_sign(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<(DMatrix<f64>, usize), RiccatiError> {
    let n = a.nrows();
    let dim = 2 * n;
    // M = H' = [[A', -Q], [-G, -A]] (G and Q symmetric).
    let mut z = DMatrix::<f64>::zeros(dim, dim);
    for i in 0..n {
        for j in 0..n {
            z[(i, j)] = a[(j, i)];
            z[(i, n + j)] = -q[(i, j)];
            z[(n + i, j)] = -g[(i, j)];
            z[(n + i, n + j)] = -a[(i, j)];
        }
    }
    let mut inv = z.clone();
    let mut next = z.clone();
    let mut square = z.clone();
    let mut scratch = GaussJordan::new(dim);
    let mut scaling = true;
    let mut change = f64::INFINITY;
    let mut previous_change = f64::INFINITY;
    for iteration in 1..=options.max_sign_iterations {
        // Near convergence, the inversion-free Newton-Schulz step
        // `Z+ = Z (3I - Z^2) / 2` (quadratically convergent where ||I - Z^2|| < 1; Higham,
        // Functions of Matrices, 2008, ch. 5) replaces the inversion: two products, which
        // the matrix-multiplication kernel (SIMD, chosen at run time) runs faster than one
        // Gauss-Jordan inversion.
        let mut done = false;
        if change < NEWTON_SCHULZ_TRY {
            square.gemm(1.0, &z, &z, 0.0);
            if distance_to_identity(&square) < NEWTON_SCHULZ_BELOW {
                next.copy_from(&z);
                next.gemm(-0.5, &z, &square, 1.5);
                done = true;
            }
        }
        if !done {
            inv.copy_from(&z);
            let log_det = scratch
                .invert(inv.as_mut_slice())
                .ok_or(RiccatiError::ImaginaryAxisEigenvalue { iteration })?;
            // Byers's determinant scaling: mu = |det Z|^(-1/2n), so that |det(mu Z)| = 1.
            let mu = if scaling {
                (-log_det / dim as f64).exp()
            } else {
                1.0
            };
            let (half_mu, half_inv_mu) = (0.5 * mu, 0.5 / mu);
            let (old, zi) = (z.as_slice(), inv.as_slice());
            for ((x, &old), &zi) in next.as_mut_slice().iter_mut().zip(old).zip(zi) {
                *x = half_mu * old + half_inv_mu * zi;
            }
        }
        if next.as_slice().iter().any(|x| !x.is_finite()) {
            return Err(RiccatiError::ImaginaryAxisEigenvalue { iteration });
        }
        change = relative_change(z.as_slice(), next.as_slice(), dim);
        std::mem::swap(&mut z, &mut next);
        if change < UNSCALED_BELOW {
            scaling = false;
        }
        // Converged; or stagnating near convergence (the rounding floor of an ill-conditioned
        // H lies above the tolerance: the Newton refinement takes it from there).
        if change <= options.sign_tolerance || (change < 1e-4 && change >= previous_change) {
            return Ok((z.transpose(), iteration));
        }
        previous_change = change;
    }
    Err(RiccatiError::SignNotConverged {
        iterations: options.max_sign_iterations,
        change,
    })
}

/// The state scaling `x = D x~` (D = diag(d), powers of 2, so exact) that balances the
/// Hamiltonian: it acts on H as the symplectic similarity `diag(D, D^-1)` (the CARE of
/// `(D^-1 A D, D^-1 B, D Q D, R)` has the solution `D P D`), which divides row i and
/// multiplies column i by d_i and does the converse for row and column n + i. Each sweep sets
/// `d_i^2` to the ratio of the off-diagonal norms that it divides and multiplies, so that they
/// come out equal (Parlett & Reinsch 1969 balancing, restricted to symplectic scalings as in
/// Benner 1997). Badly scaled states (the airship's thrust in N next to angles in rad) make P
/// span eight orders of magnitude, and the sign iteration slow and inaccurate, without it.
fn symplectic_balance(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    // Column-major: entry (i, j) at i + j n.
    let (a, g, q) = (a.as_slice(), g.as_slice(), q.as_slice());
    let mut d = vec![1.0_f64; n];
    let mut inv_d = vec![1.0_f64; n];
    for _sweep in 0..8 {
        let mut changed = false;
        for i in 0..n {
            // Entries that d_i divides (row i of [A, -G]; column n+i of [-G; -A'], the same
            // entries) and multiplies (column i of [A; -Q]; row n+i of [-Q, -A'], the same).
            let (mut divided, mut multiplied) = (0.0_f64, 0.0_f64);
            for j in 0..n {
                if j != i {
                    divided += a[i + j * n].abs() * d[j];
                    multiplied += a[j + i * n].abs() * inv_d[j];
                }
                divided += g[i + j * n].abs() * inv_d[j];
                multiplied += q[i + j * n].abs() * d[j];
            }
            // At the current d_i: the first sum is divided by it, the second multiplied.
            let ratio = (divided * inv_d[i]) / (multiplied * d[i]);
            if !(ratio > 0.0 && ratio.is_finite()) {
                continue;
            }
            // Scaling d_i by f = 2^e divides the first sum by ~f and multiplies the second by
            // ~f: equal at f^2 = ratio, so e = log2(ratio) / 2, from the binary exponent.
            let e = (((ratio.to_bits() >> 52) & 0x7ff) as i64 - 1023) / 2;
            // d stays within 2^(+-400), so that D Q D and D^-1 G D^-1 cannot overflow.
            let scaled = d[i] * f64::from_bits(((1023 + e) as u64) << 52);
            if e != 0 && (SMALL_SCALE..=BIG_SCALE).contains(&scaled) {
                d[i] = scaled;
                inv_d[i] *= f64::from_bits(((1023 - e) as u64) << 52);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// Bounds of the balancing scale factors: 2^-400 and 2^400.
const SMALL_SCALE: f64 = f64::from_bits((1023 - 400) << 52);
const BIG_SCALE: f64 = f64::from_bits((1023 + 400) << 52);

/// The Newton-Schulz step is taken once `||I - Z^2||_1` is below this: it converges for any
/// value below 1, quadratically; 0.5 keeps its first step's error well inside that.
const NEWTON_SCHULZ_BELOW: f64 = 0.5;

/// `||I - Z^2||` is tried (one product) once the relative change is below this.
const NEWTON_SCHULZ_TRY: f64 = 0.1;

/// `||S - I||_1` (largest column sum) of a column-major `dim x dim` S.
fn distance_to_identity(s: &DMatrix<f64>) -> f64 {
    let dim = s.nrows();
    s.as_slice()
        .chunks_exact(dim)
        .enumerate()
        .map(|(j, col)| {
            col.iter().map(|x| x.abs()).sum::<f64>() - col[j].abs() + (col[j] - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// `||new - old|| / ||new||` in the largest-sum-of-a-chunk norm, chunks of `dim` (the 1-norm
/// of a column-major matrix).
fn relative_change(old: &[f64], new: &[f64], dim: usize) -> f64 {
    let (mut diff, mut size) = (0.0_f64, 0.0_f64);
    for (o, c) in old.chunks_exact(dim).zip(new.chunks_exact(dim)) {
        let (d, s) = o.iter().zip(c).fold((0.0, 0.0), |(d, s), (&x, &y)| {
            (d + (y - x).abs(), s + y.abs())
        });
        diff = diff.max(d);
        size = size.max(s);
    }
    diff / size
}

/// P from `W = sign(H)`: the least-squares solution of `[W12; W22 + I] P = -[W11 + I; W21]`
/// (Roberts 1980; the over-determined form is Byers 1987's), by Householder QR (Golub & Van
/// Loan, algorithm 5.2.1) on the contiguous columns of the column-major storage, symmetrised.
fn graph_solution(w: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, RiccatiError> {
    let rows = 2 * n;
    // Column j of the left side is column n + j of W, of the right side minus column j.
    let mut lhs = w.as_slice()[n * rows..].to_vec();
    let mut rhs: Vec<f64> = w.as_slice()[..n * rows].iter().map(|x| -x).collect();
    for i in 0..n {
        lhs[i * rows + n + i] += 1.0;
        rhs[i * rows + i] -= 1.0;
    }
    let mut v = vec![0.0; rows];
    for k in 0..n {
        let col = &lhs[k * rows..(k + 1) * rows];
        let norm = col[k..].iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 0.0 {
            return Err(RiccatiError::NoStabilisingSolution);
        }
        let alpha = if col[k] >= 0.0 { -norm } else { norm };
        let v = &mut v[k..];
        v.copy_from_slice(&col[k..]);
        v[0] -= alpha;
        let beta = 2.0 / v.iter().map(|x| x * x).sum::<f64>();
        let reflect = |c: &mut [f64]| {
            let s = beta * c[k..].iter().zip(v.iter()).map(|(x, y)| x * y).sum::<f64>();
            for (x, &y) in c[k..].iter_mut().zip(v.iter()) {
                *x -= s * y;
            }
        };
        for c in lhs[(k + 1) * rows..].chunks_exact_mut(rows) {
            reflect(c);
        }
        for c in rhs.chunks_exact_mut(rows) {
            reflect(c);
        }
        let col = &mut lhs[k * rows..(k + 1) * rows];
        col[k] = alpha;
    }
    // Back substitution R P = (Q' rhs)[0..n], column by column.
    let mut p = DMatrix::<f64>::zeros(n, n);
    for (j, c) in rhs.chunks_exact(rows).enumerate() {
        for i in (0..n).rev() {
            let mut x = c[i];
            for l in (i + 1)..n {
                x -= lhs[l * rows + i] * p[(l, j)];
            }
            p[(i, j)] = x / lhs[i * rows + i];
        }
    }
    if p.as_slice().iter().any(|x| !x.is_finite()) {
        return Err(RiccatiError::NoStabilisingSolution);
    }
    symmetrise(&mut p);
    Ok(p)
}

/// In-place Gauss-Jordan inversion with partial pivoting of a row-major square matrix.
struct GaussJordan {
    n: usize,
    pivot_row: Vec<f64>,
    swaps: Vec<usize>,
}

impl GaussJordan {
    fn new(n: usize) -> Self {
        GaussJordan {
            n,
            pivot_row: vec![0.0; n],
            swaps: vec![0; n],
        }
    }

    /// Replaces `m` (row-major, `n x n`) by its inverse and returns `ln |det m|`; `None` when
    /// a pivot is exactly zero or not finite (singular to working precision). The sizes of the
    /// thesis's Hamiltonians (2n = 12 and 18) get their own copy of the kernel, where the trip
    /// counts are constants (measured ~15 % faster at 18).
    fn invert(&mut self, m: &mut [f64]) -> Option<f64> {
        let (pivot_row, swaps) = (&mut self.pivot_row[..], &mut self.swaps[..]);
        match self.n {
            12 => gauss_jordan(m, 12, pivot_row, swaps),
            18 => gauss_jordan(m, 18, pivot_row, swaps),
            24 => gauss_jordan(m, 24, pivot_row, swaps),
            n => gauss_jordan(m, n, pivot_row, swaps),
        }
    }
}

/// `y <- y + alpha x`, in pairs (the pairs become SSE2 vector operations; a plain loop over a
/// constant length 18 gets fully unrolled into scalar code instead).
#[inline(always)]
fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    let mut ys = y.chunks_exact_mut(2);
    let mut xs = x.chunks_exact(2);
    for (yp, xp) in (&mut ys).zip(&mut xs) {
        let (y0, y1) = (yp[0] + alpha * xp[0], yp[1] + alpha * xp[1]);
        yp[0] = y0;
        yp[1] = y1;
    }
    for (yi, &xi) in ys.into_remainder().iter_mut().zip(xs.remainder()) {
        *yi += alpha * xi;
    }
}

/// 2^500 and its inverse: the running determinant is rescaled by them to stay in range.
const BIG: f64 = f64::from_bits((1023 + 500) << 52);
const SMALL: f64 = f64::from_bits((1023 - 500) << 52);

/// Gauss-Jordan inversion in place with partial pivoting (row interchanges, undone at the end
/// as column interchanges in reverse order); returns `ln |det m|`.
#[inline(always)]
fn gauss_jordan(
    m: &mut [f64],
    n: usize,
    pivot_row: &mut [f64],
    swaps: &mut [usize],
) -> Option<f64> {
    let m = &mut m[..n * n];
    let pivot_row = &mut pivot_row[..n];
    let swaps = &mut swaps[..n];
    // |det| = det_mantissa * 2^(500 det_exponent).
    let (mut det_mantissa, mut det_exponent) = (1.0_f64, 0_i32);
    for k in 0..n {
        let mut p = k;
        let mut best = m[k * n + k].abs();
        for i in (k + 1)..n {
            let v = m[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        swaps[k] = p;
        if p != k {
            let (upper, lower) = m.split_at_mut(p * n);
            upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
        }
        det_mantissa *= best;
        if det_mantissa > BIG {
            det_mantissa *= SMALL;
            det_exponent += 1;
        } else if det_mantissa < SMALL {
            det_mantissa *= BIG;
            det_exponent -= 1;
        }
        let inv_pivot = 1.0 / m[k * n + k];
        m[k * n + k] = 1.0;
        for (x, pv) in m[k * n..(k + 1) * n].iter_mut().zip(pivot_row.iter_mut()) {
            *x *= inv_pivot;
            *pv = *x;
        }
        for (i, row) in m.chunks_exact_mut(n).enumerate() {
            let f = row[k];
            if i == k || f == 0.0 {
                continue;
            }
            row[k] = 0.0;
            axpy(row, -f, pivot_row);
        }
    }
    for k in (0..n).rev() {
        let p = swaps[k];
        if p != k {
            for row in m.chunks_exact_mut(n) {
                row.swap(k, p);
            }
        }
    }
    Some(det_mantissa.ln() + f64::from(det_exponent) * 500.0 * std::f64::consts::LN_2)
}

/// A Householder reflector `I - beta v v'` that maps `x` to a multiple of the first unit vector
/// (`v` overwrites `x`); returns beta, `None` when `x` is zero.
fn reflector(x: &mut [f64]) -> Option<f64> {
    let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm.is_nan() || norm <= 0.0 {
        return None;
    }
    x[0] -= if x[0] >= 0.0 { -norm } else { norm };
    let vv: f64 = x.iter().map(|c| c * c).sum();
    if vv > 0.0 {
        Some(2.0 / vv)
    } else {
        None
    }
}

/// `M <- (I - beta v v') M` on rows `r0 .. r0 + v.len()`, columns `c0 .. n`, for a row-major
/// `n x n` M; `dots` is scratch of length n.
fn reflect_rows(
    m: &mut [f64],
    n: usize,
    v: &[f64],
    beta: f64,
    r0: usize,
    c0: usize,
    dots: &mut [f64],
) {
    let dots = &mut dots[c0..n];
    dots.iter_mut().for_each(|d| *d = 0.0);
    for (i, &vi) in v.iter().enumerate() {
        let row = &m[(r0 + i) * n + c0..(r0 + i + 1) * n];
        for (d, &x) in dots.iter_mut().zip(row) {
            *d += vi * x;
        }
    }
    for (i, &vi) in v.iter().enumerate() {
        let row = &mut m[(r0 + i) * n + c0..(r0 + i + 1) * n];
        let f = beta * vi;
        for (x, &d) in row.iter_mut().zip(dots.iter()) {
            *x -= f * d;
        }
    }
}

/// `M <- M (I - beta v v')` on columns `c0 .. c0 + v.len()`, rows `0 .. rows`, for a
/// row-major `n x n` M.
fn reflect_cols(m: &mut [f64], n: usize, v: &[f64], beta: f64, c0: usize, rows: usize) {
    for row in m.chunks_exact_mut(n).take(rows) {
        let part = &mut row[c0..c0 + v.len()];
        let s = beta * part.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        for (x, &vj) in part.iter_mut().zip(v) {
            *x -= s * vj;
        }
    }
}

/// The real Schur form `F = U T U'` (U orthogonal, T quasi-upper-triangular with 1 x 1 and
/// 2 x 2 diagonal blocks; a 2 x 2 block may have real eigenvalues, which the users here
/// handle): Householder reduction to Hessenberg form, then Francis's implicit double-shift QR
/// iteration with deflation and exceptional shifts (Golub & Van Loan, Matrix Computations,
/// 4th ed., algorithms 7.4.2 and 7.5.2). Written here, row-major, for the small closed loops
/// of the Newton steps: as fast as nalgebra's `Schur` on 9 x 9, with a bounded step count and
/// exactly the zero pattern (zeroed subdiagonals) that the block solver below reads.
/// `None` if it has not converged after 30 n double steps.
fn real_schur(f: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let n = f.nrows();
    let mut t: Vec<f64> = f.transpose().as_slice().to_vec();
    let mut u = vec![0.0; n * n];
    for i in 0..n {
        u[i * n + i] = 1.0;
    }
    let mut v = vec![0.0; n];
    let mut dots = vec![0.0; n];
    // Hessenberg reduction: a reflector on rows k+1..n zeroes column k below the subdiagonal.
    for k in 0..n.saturating_sub(2) {
        let v = &mut v[..n - k - 1];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = t[(k + 1 + i) * n + k];
        }
        if let Some(beta) = reflector(v) {
            reflect_rows(&mut t, n, v, beta, k + 1, k, &mut dots);
            reflect_cols(&mut t, n, v, beta, k + 1, n);
            reflect_cols(&mut u, n, v, beta, k + 1, n);
            for i in (k + 2)..n {
                t[i * n + k] = 0.0;
            }
        }
    }
    let at = |t: &[f64], i: usize, j: usize| t[i * n + j];
    let scale = t.iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
    let mut hi = n.saturating_sub(1);
    let (mut its, mut total) = (0, 0);
    while hi > 0 {
        // Deflate: the largest l <= hi with a negligible subdiagonal entry (l, l-1).
        let mut l = hi;
        while l > 0 {
            let diag = at(&t, l - 1, l - 1).abs() + at(&t, l, l).abs();
            let diag = if diag > 0.0 { diag } else { scale };
            if at(&t, l, l - 1).abs() <= f64::EPSILON * diag {
                t[l * n + l - 1] = 0.0;
                break;
            }
            l -= 1;
        }
        if l + 1 >= hi {
            // A converged 1 x 1 (l = hi) or 2 x 2 (l = hi - 1) block.
            hi = l.saturating_sub(1);
            its = 0;
            continue;
        }
        its += 1;
        total += 1;
        if total > 30 * n {
            return None;
        }
        // Shifts: the eigenvalues of the trailing 2 x 2 block, by their sum s and product p;
        // exceptional shifts after 10 and 20 stagnating steps.
        let (s, p) = if its % 10 == 0 {
            let e = at(&t, hi, hi - 1).abs() + at(&t, hi - 1, hi - 2).abs();
            (1.5 * e, e * e)
        } else {
            let (a, b) = (at(&t, hi - 1, hi - 1), at(&t, hi - 1, hi));
            let (c, d) = (at(&t, hi, hi - 1), at(&t, hi, hi));
            (a + d, a * d - b * c)
        };
        // First column of (T - s1 I)(T - s2 I) = T^2 - s T + p I, rows l..l+3.
        let (h00, h01, h10) = (at(&t, l, l), at(&t, l, l + 1), at(&t, l + 1, l));
        let (h11, h21) = (at(&t, l + 1, l + 1), at(&t, l + 2, l + 1));
        let mut x = [
            h00 * h00 + h01 * h10 - s * h00 + p,
            h10 * (h00 + h11 - s),
            h10 * h21,
        ];
        // Chase the bulge down with 3-reflectors, the last one a 2-reflector.
        for k in l..(hi - 1) {
            if let Some(beta) = reflector(&mut x) {
                let c0 = if k > l { k - 1 } else { l };
                reflect_rows(&mut t, n, &x, beta, k, c0, &mut dots);
                reflect_cols(&mut t, n, &x, beta, k, (k + 4).min(hi + 1));
                reflect_cols(&mut u, n, &x, beta, k, n);
                if k > l {
                    t[(k + 1) * n + k - 1] = 0.0;
                    t[(k + 2) * n + k - 1] = 0.0;
                }
            }
            x[0] = at(&t, k + 1, k);
            x[1] = at(&t, k + 2, k);
            if k + 3 <= hi {
                x[2] = at(&t, k + 3, k);
            }
        }
        let mut x2 = [x[0], x[1]];
        if let Some(beta) = reflector(&mut x2) {
            reflect_rows(&mut t, n, &x2, beta, hi - 1, hi - 2, &mut dots);
            reflect_cols(&mut t, n, &x2, beta, hi - 1, hi + 1);
            reflect_cols(&mut u, n, &x2, beta, hi - 1, n);
            t[hi * n + hi - 2] = 0.0;
        }
    }
    Some((
        DMatrix::from_row_slice(n, n, &u),
        DMatrix::from_row_slice(n, n, &t),
    ))
}

/// The diagonal blocks (start, size 1 or 2) of a real quasi-triangular Schur form.
fn schur_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// `max Re(lambda)` over the eigenvalues of a real quasi-triangular Schur form: the diagonal
/// entries and, for a 2 x 2 block `[[a, b], [c, d]]`, `(a + d)/2 + sqrt(max(0, disc))` with
/// `disc = ((a - d)/2)^2 + bc`.
fn spectral_abscissa(t: &DMatrix<f64>) -> f64 {
    let mut abscissa = f64::NEG_INFINITY;
    for (s, size) in schur_blocks(t) {
        let re = if size == 1 {
            t[(s, s)]
        } else {
            let (a, b, c, d) = (t[(s, s)], t[(s, s + 1)], t[(s + 1, s)], t[(s + 1, s + 1)]);
            let half_diff = 0.5 * (a - d);
            let disc = half_diff * half_diff + b * c;
            0.5 * (a + d) + disc.max(0.0).sqrt()
        };
        abscissa = abscissa.max(re);
    }
    abscissa
}

/// Bartels & Stewart (1972) on a quasi-upper-triangular T: the symmetric Y with
/// `T'Y + YT = C` for a symmetric C. Blocks are taken in order (row block k, column block
/// l >= k); with `T_ik` the blocks of T,
/// `T_kk' Y_kl + Y_kl T_ll = C_kl - sum_{i<k} T_ik' Y_il - sum_{j<l} Y_kj T_jl`, whose right
/// side only holds blocks already solved (`Y_lk = Y_kl'`). Each block equation is a Kronecker
/// system of size <= 4. `None` when one is singular (`lambda_i + lambda_j = 0`).
fn quasi_triangular_lyapunov(t: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = t.nrows();
    let blocks = schur_blocks(t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for (bk, &(ks, kp)) in blocks.iter().enumerate() {
        for &(ls, lq) in &blocks[bk..] {
            // Right side, entry by entry.
            let mut rhs = [[0.0; 2]; 2];
            for (ai, row) in rhs.iter_mut().enumerate().take(kp) {
                let r = ks + ai;
                for (bi, out) in row.iter_mut().enumerate().take(lq) {
                    let col = ls + bi;
                    let mut v = c[(r, col)];
                    for s in 0..ks {
                        v -= t[(s, r)] * y[(s, col)];
                    }
                    for s in 0..ls {
                        v -= y[(r, s)] * t[(s, col)];
                    }
                    *out = v;
                }
            }
            // (I_q (x) T_kk' + T_ll' (x) I_p) vec(Y_kl) = vec(rhs), vec column-major.
            let size = kp * lq;
            let mut mat = [[0.0; 4]; 4];
            let mut vec = [0.0; 4];
            for bi in 0..lq {
                for ai in 0..kp {
                    let row = ai + kp * bi;
                    vec[row] = rhs[ai][bi];
                    for ri in 0..kp {
                        mat[row][ri + kp * bi] += t[(ks + ri, ks + ai)];
                    }
                    for ci in 0..lq {
                        mat[row][ai + kp * ci] += t[(ls + ci, ls + bi)];
                    }
                }
            }
            let sol = solve_small(&mut mat, &mut vec, size)?;
            for bi in 0..lq {
                for ai in 0..kp {
                    let v = sol[ai + kp * bi];
                    y[(ks + ai, ls + bi)] = v;
                    y[(ls + bi, ks + ai)] = v;
                }
            }
        }
    }
    Some(y)
}

/// Gaussian elimination with partial pivoting on the leading `size x size` part of a 4 x 4
/// system; `None` when singular.
fn solve_small(mat: &mut [[f64; 4]; 4], vec: &mut [f64; 4], size: usize) -> Option<[f64; 4]> {
    let scale = mat
        .iter()
        .take(size)
        .flat_map(|row| row.iter().take(size))
        .fold(0.0_f64, |acc, v| acc.max(v.abs()));
    for k in 0..size {
        let p = (k..size).max_by(|&i, &j| mat[i][k].abs().total_cmp(&mat[j][k].abs()))?;
        let pivot = mat[p][k].abs();
        if pivot.is_nan() || pivot <= f64::EPSILON * scale {
            return None;
        }
        mat.swap(k, p);
        vec.swap(k, p);
        for i in (k + 1)..size {
            let (upper, lower) = mat.split_at_mut(i);
            let (pivot_row, row) = (&upper[k], &mut lower[0]);
            let f = row[k] / pivot_row[k];
            for (x, &y) in row[k..size].iter_mut().zip(&pivot_row[k..size]) {
                *x -= f * y;
            }
            vec[i] -= f * vec[k];
        }
    }
    let mut x = [0.0; 4];
    for i in (0..size).rev() {
        let mut v = vec[i];
        for j in (i + 1)..size {
            v -= mat[i][j] * x[j];
        }
        x[i] = v / mat[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airship::{AeroParams, Airship, Buoyancy};
    use crate::model::{Linearize, WindSample};
    use nalgebra::{DVector, Vector3};

    fn diag(entries: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_column_slice(entries))
    }

    /// `R = 1e4 diag(1 / u_max^2)` (thesis 4.32 / 4.62).
    fn thesis_r(u_max: &[f64]) -> DMatrix<f64> {
        let entries: Vec<f64> = u_max.iter().map(|u| 1e4 / (u * u)).collect();
        diag(&entries)
    }

    /// Re-checks a solution independently of the solver's own bookkeeping: the residual from
    /// scratch, P symmetric positive definite (Cholesky), `A - BK` Hurwitz (nalgebra's
    /// eigenvalues, not the solver's Schur form), `K = R^-1 B'P`. Returns the relative residual.
    fn verify(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        s: &CareSolution,
    ) -> f64 {
        let p = &s.p;
        let r_inv = r.clone().try_inverse().expect("R invertible");
        let pgp = p * b * &r_inv * b.transpose() * p;
        let res = a.transpose() * p + p * a - &pgp + q;
        let scale = q.norm() + (a.transpose() * p).norm() + (p * a).norm() + pgp.norm();
        let relative = res.norm() / scale;
        // The solver's figure and this one differ only by rounding of the same terms.
        assert!(
            (relative - s.relative_residual).abs() <= 1e-13,
            "{relative} vs {}",
            s.relative_residual
        );
        assert!((p - p.transpose()).amax() <= 0.0, "P exactly symmetric");
        assert!(Cholesky::new(p.clone()).is_some(), "P positive definite");
        // K from its definition; 1e-12 relative is many roundings of the m x n product.
        let k = &r_inv * b.transpose() * p;
        assert!((&k - &s.k).norm() <= 1e-12 * k.norm().max(f64::MIN_POSITIVE));
        let closed = a - b * &s.k;
        let abscissa = closed
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(abscissa < 0.0, "A - BK not Hurwitz: {abscissa}");
        relative
    }

    /// Relative residual every solve must reach: a backward-stable solution leaves ~n eps;
    /// 1e-10 leaves room for the conditioning of the harder random systems.
    const RESIDUAL_TOL: f64 = 1e-10;

    #[test]
    fn scalar_care_matches_the_closed_form() {
        // a p + p a - p^2 b^2 / r + q = 0: p = (a r + sqrt(a^2 r^2 + b^2 q r)) / b^2, written
        // for a < 0 as q r / (sqrt(...) - a r) (the same number, without cancellation).
        for &(a, b, q, r) in &[
            (1.0_f64, 1.0_f64, 1.0_f64, 1.0_f64),
            (-1.0, 1.0, 1.0, 1.0),
            (0.0, 2.0, 3.0, 0.5),
            (5.0, 0.1, 1e-3, 10.0),
            (-3.0, 7.0, 100.0, 1e-2),
            (2.5, 1e3, 1e4, 1e6),
        ] {
            let root = (a * a * r * r + b * b * q * r).sqrt();
            let exact = if a >= 0.0 {
                (a * r + root) / (b * b)
            } else {
                q * r / (root - a * r)
            };
            let s = solve_care(&diag(&[a]), &diag(&[b]), &diag(&[q]), &diag(&[r])).unwrap();
            // The scalar CARE is well conditioned (dp/da, dp/dq relative are O(1) here):
            // 1e-13 relative is a few hundred ulps.
            assert!(
                (s.p[(0, 0)] - exact).abs() <= 1e-13 * exact,
                "({a}, {b}, {q}, {r}): {} vs {exact}",
                s.p[(0, 0)]
            );
            assert!((s.k[(0, 0)] - b * exact / r).abs() <= 1e-13 * b * exact / r);
            verify(&diag(&[a]), &diag(&[b]), &diag(&[q]), &diag(&[r]), &s);
        }
    }

    #[test]
    fn double_integrator_matches_the_closed_form() {
        // x'' = u, Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (q, r) = (DMatrix::identity(2, 2), diag(&[1.0]));
        let s = solve_care(&a, &b, &q, &r).unwrap();
        let s3 = 3f64.sqrt();
        let exact = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
        // Entries O(1), condition O(1): 1e-14 absolute is a few tens of ulps.
        assert!((&s.p - exact).amax() <= 1e-14, "{}", s.p);
        assert!((s.k[(0, 0)] - 1.0).abs() <= 1e-14 && (s.k[(0, 1)] - s3).abs() <= 1e-14);
        assert!(verify(&a, &b, &q, &r, &s) <= 1e-15);
        assert!(s.newton_steps <= 2 && s.sign_iterations >= 1);
    }

    /// The kinematic model's linearisation (thesis 4.29) at (gamma, chi, V) in degrees and m/s:
    /// A has only the block d(x', y', z')/d(gamma, chi, V) in rows 0..3, columns 3..6;
    /// B = [0; I3].
    fn kinematic(gamma_deg: f64, chi_deg: f64, v: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let (sg, cg) = gamma_deg.to_radians().sin_cos();
        let (sc, cc) = chi_deg.to_radians().sin_cos();
        let block = [
            [-v * cc * sg, -v * sc * cg, cc * cg],
            [-v * sc * sg, v * cc * cg, sc * cg],
            [v * cg, 0.0, sg],
        ];
        let mut a = DMatrix::zeros(6, 6);
        let mut b = DMatrix::zeros(6, 3);
        for i in 0..3 {
            for j in 0..3 {
                a[(i, 3 + j)] = block[i][j];
            }
            b[(3 + i, i)] = 1.0;
        }
        (a, b)
    }

    /// Thesis Table 4.1 rate limits (gamma', chi' in rad/s, V' in m/s^2).
    fn table_4_1_rates() -> [f64; 3] {
        [10f64.to_radians(), 20f64.to_radians(), 1.25]
    }

    /// The thesis prints its P matrices as integers ending in 0: MATLAB-style output with a
    /// common factor 1e5 and four decimals, so every entry is rounded to the tens (212 -> 210,
    /// 690752 -> 690750, 864.8 -> 860). Half a unit of that last printed digit is 5; the 1e-6
    /// only absorbs the rounding of our own solve (P's entries are accurate to ~1e-10).
    const PRINTED_HALF_UNIT: f64 = 5.0 + 1e-6;

    /// Solves the kinematic CARE with the thesis weights (Q = diag(100, 100, q33, 10, 10, 10),
    /// R of 4.32 with Table 4.1) and compares it with a printed matrix; `flipped` lists the
    /// (row, col) entries whose printed sign is a typo (compared as `-printed`). Also checks
    /// that each flipped entry does *not* match as printed, so the list stays exact.
    fn check_printed(
        (gamma, chi, v): (f64, f64, f64),
        q33: f64,
        printed: &[f64; 36],
        flipped: &[(usize, usize)],
    ) {
        let (a, b) = kinematic(gamma, chi, v);
        let q = diag(&[100.0, 100.0, q33, 10.0, 10.0, 10.0]);
        let r = thesis_r(&table_4_1_rates());
        let s = solve_care(&a, &b, &q, &r).unwrap();
        assert!(verify(&a, &b, &q, &r, &s) < 1e-14);
        for i in 0..6 {
            for j in 0..6 {
                let want = printed[6 * i + j];
                let got = s.p[(i, j)];
                if flipped.contains(&(i, j)) {
                    assert!(
                        (got + want).abs() <= PRINTED_HALF_UNIT
                            && (got - want).abs() > PRINTED_HALF_UNIT,
                        "OP ({gamma}, {chi}, {v}) P[{i}][{j}] = {got:.2}: printed {want} \
                         expected to be a sign typo"
                    );
                } else {
                    assert!(
                        (got - want).abs() <= PRINTED_HALF_UNIT,
                        "OP ({gamma}, {chi}, {v}) P[{i}][{j}] = {got:.2}, printed {want}"
                    );
                }
            }
        }
    }

    // Thesis (4.35), P1 at OP1 of Table 4.3 (gamma 10 deg, chi 90 deg, V 13 m/s). Every entry
    // matches; computed: P11 211.56, P15 -2864.79, P22 399.07, P23 37.23, P24 -619.40,
    // P26 795.31, P33 9442.88, P34 56959.99, P36 864.85, P44 690752.16, P46 7074.47,
    // P55 77594.50, P66 3322.03, the others 0 to rounding.
    #[rustfmt::skip]
    const P1: [f64; 36] = [
        210.0, 0.0, 0.0, 0.0, -2860.0, 0.0,
        0.0, 400.0, 40.0, -620.0, 0.0, 800.0,
        0.0, 40.0, 9440.0, 56960.0, 0.0, 860.0,
        0.0, -620.0, 56960.0, 690750.0, 0.0, 7070.0,
        -2860.0, 0.0, 0.0, 0.0, 77590.0, 0.0,
        0.0, 800.0, 860.0, 7070.0, 0.0, 3320.0,
    ];

    // Thesis (4.36), P2 at OP2 (chi 180 deg). The magnitudes all match; five printed signs do
    // not (the computed P2 is P1 with the horizontal axes rotated by 90 deg, x -> -y, as the
    // geometry requires, and P3, P4 confirm the pattern):
    // - P13 = +40 (computed -37.23) while P31 = -40 is right;
    // - P41 = -620 (computed +619.40) while P14 = +620 is right;
    // - P25 = +2860 (computed -2864.79) while P52 = -2860 is right;
    // - P16 = P61 = +800 (computed -795.31): both printed with the wrong sign, the one typo
    //   that the asymmetry of the printed matrix does not reveal (the along-track coordinate
    //   at chi = 180 deg is -x, so its coupling with V changes sign from P1's P26 = +795).
    #[rustfmt::skip]
    const P2: [f64; 36] = [
        400.0, 0.0, 40.0, 620.0, 0.0, 800.0,
        0.0, 210.0, 0.0, 0.0, 2860.0, 0.0,
        -40.0, 0.0, 9440.0, 56960.0, 0.0, 860.0,
        -620.0, 0.0, 56960.0, 690750.0, 0.0, 7070.0,
        0.0, -2860.0, 0.0, 0.0, 77590.0, 0.0,
        800.0, 0.0, 860.0, 7070.0, 0.0, 3320.0,
    ];
    const P2_SIGN_TYPOS: [(usize, usize); 5] = [(0, 2), (3, 0), (1, 4), (0, 5), (5, 0)];

    // Thesis (4.37), P3 at OP3 (chi 270 deg): every entry matches.
    #[rustfmt::skip]
    const P3: [f64; 36] = [
        210.0, 0.0, 0.0, 0.0, 2860.0, 0.0,
        0.0, 400.0, -40.0, 620.0, 0.0, -800.0,
        0.0, -40.0, 9440.0, 56960.0, 0.0, 860.0,
        0.0, 620.0, 56960.0, 690750.0, 0.0, 7070.0,
        2860.0, 0.0, 0.0, 0.0, 77590.0, 0.0,
        0.0, -800.0, 860.0, 7070.0, 0.0, 3320.0,
    ];

    // Thesis (4.38), P4 at OP4 (chi 360 deg): every entry matches.
    #[rustfmt::skip]
    const P4: [f64; 36] = [
        400.0, 0.0, 40.0, -620.0, 0.0, 800.0,
        0.0, 210.0, 0.0, 0.0, 2860.0, 0.0,
        40.0, 0.0, 9440.0, 56960.0, 0.0, 860.0,
        -620.0, 0.0, 56960.0, 690750.0, 0.0, 7070.0,
        0.0, 2860.0, 0.0, 0.0, 77590.0, 0.0,
        800.0, 0.0, 860.0, 7070.0, 0.0, 3320.0,
    ];

    // Thesis (4.34), the line-form scenario at the desired point of Table 4.2 (gamma 15 deg,
    // chi 60 deg, V 13 m/s), reproduced with Q33 = 1e3 (the printed 4.31 says 1e4). Every entry
    // matches; computed: 259.21 78.96 21.50 -555.82 -2480.98 392.40 / 350.38 37.24 -962.70
    // 1432.39 679.66 / 1696.36 17774.23 0 490.83 / 384847.32 0 4166.71 / 76847.14 0 / 3324.86.
    #[rustfmt::skip]
    const P_LINE: [f64; 36] = [
        260.0, 80.0, 20.0, -560.0, -2480.0, 390.0,
        80.0, 350.0, 40.0, -960.0, 1430.0, 680.0,
        20.0, 40.0, 1700.0, 17770.0, 0.0, 490.0,
        -560.0, -960.0, 17770.0, 384850.0, 0.0, 4170.0,
        -2480.0, 1430.0, 0.0, 0.0, 76850.0, 0.0,
        390.0, 680.0, 490.0, 4170.0, 0.0, 3320.0,
    ];

    #[test]
    fn thesis_p1_of_4_35_reproduces() {
        check_printed((10.0, 90.0, 13.0), 1e4, &P1, &[]);
    }

    #[test]
    fn thesis_gain_schedule_4_36_to_4_38_reproduces() {
        check_printed((10.0, 180.0, 13.0), 1e4, &P2, &P2_SIGN_TYPOS);
        check_printed((10.0, 270.0, 13.0), 1e4, &P3, &[]);
        check_printed((10.0, 360.0, 13.0), 1e4, &P4, &[]);
    }

    #[test]
    fn thesis_line_form_4_34_reproduces_with_q33_1e3() {
        check_printed((15.0, 60.0, 13.0), 1e3, &P_LINE, &[]);
        // With the printed Q33 = 1e4 it does not: P33 is 9510.9, not 1700.
        let (a, b) = kinematic(15.0, 60.0, 13.0);
        let q = diag(&[100.0, 100.0, 1e4, 10.0, 10.0, 10.0]);
        let s = solve_care(&a, &b, &q, &thesis_r(&table_4_1_rates())).unwrap();
        assert!((s.p[(2, 2)] - 9510.9).abs() < 0.1, "{}", s.p[(2, 2)]);
    }

    use crate::testing::Rng;

    /// A matrix of entries uniform in [-1, 1).
    fn random_matrix(rng: &mut Rng, rows: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |_, _| rng.uniform())
    }

    fn abscissa(a: &DMatrix<f64>) -> f64 {
        a.complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn random_stabilisable_systems() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut worst = 0.0_f64;
        for case in 0..100 {
            let n = 2 + case % 11;
            let m = 1 + rng.below(n);
            // A: entries of magnitude ~10^(-1..1), then shifted so that its rightmost
            // eigenvalue is at +0.5 scale (unstable) whatever the draw.
            let scale = 10f64.powf(rng.uniform());
            let mut a = random_matrix(&mut rng, n, n) * scale;
            let shift = 0.5 * scale - abscissa(&a);
            for i in 0..n {
                a[(i, i)] += shift;
            }
            assert!(abscissa(&a) > 0.0);
            // B of full column rank (a random draw is, almost surely; checked).
            let b = random_matrix(&mut rng, n, m);
            let sv = b.singular_values();
            assert!(sv.min() > 1e-6 * sv.max(), "case {case}: B rank deficient");
            // Q = C'C + eps I (detectable), R = D'D + 0.1 I (SPD).
            let rows = 1 + rng.below(n);
            let c = random_matrix(&mut rng, rows, n);
            let q = c.tr_mul(&c) + DMatrix::identity(n, n) * 1e-3;
            let d = random_matrix(&mut rng, m, m);
            let r = d.tr_mul(&d) + DMatrix::identity(m, m) * 0.1;
            let s = solve_care(&a, &b, &q, &r)
                .unwrap_or_else(|e| panic!("case {case} (n {n}, m {m}): {e}"));
            let rel = verify(&a, &b, &q, &r, &s);
            assert!(rel < RESIDUAL_TOL, "case {case}: relative residual {rel:e}");
            worst = worst.max(rel);
        }
        println!("random systems: worst relative residual {worst:e}");
    }

    #[test]
    fn real_schur_is_a_schur_form() {
        // Random matrices of sizes 1..=14, some with repeated or clustered eigenvalues
        // (a block-diagonal copy of a 2 x 2 rotation, an integrator chain).
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        // (matrix, tolerance on its spectral abscissa relative to ||F||): eigenvalues of a
        // random matrix are computed to ~1e-14 ||F|| by either method; the integrator chain's
        // 7-fold defective 0 is perturbed by ~eps^(1/7) ||F|| ~ 6e-3 ||F|| by both.
        let mut cases: Vec<(DMatrix<f64>, f64)> = (0..200)
            .map(|i| {
                let n = 1 + i % 14;
                (
                    random_matrix(&mut rng, n, n) * 10f64.powf(2.0 * rng.uniform()),
                    1e-10,
                )
            })
            .collect();
        let rot = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let rotations = DMatrix::from_fn(6, 6, |i, j| {
            if i / 2 == j / 2 {
                rot[(i % 2, j % 2)]
            } else {
                0.0
            }
        });
        cases.push((rotations, 1e-10));
        let chain = DMatrix::from_fn(7, 7, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        cases.push((chain, 2e-2));
        cases.push((kinematic(10.0, 90.0, 13.0).0, 1e-4));
        for (f, abscissa_tol) in &cases {
            let n = f.nrows();
            let (u, t) = real_schur(f).expect("converges");
            // Backward stable: U T U' = F and U'U = I to a few hundred roundings.
            let tol = 1e-13 * (n as f64) * f.norm().max(f64::MIN_POSITIVE);
            assert!((&u * &t * u.transpose() - f).norm() <= tol, "{f}");
            assert!((u.tr_mul(&u) - DMatrix::identity(n, n)).norm() <= 1e-13 * n as f64);
            // Quasi-triangular: nothing below the subdiagonal, no two adjacent subdiagonal
            // entries.
            for i in 0..n {
                for j in 0..n {
                    if i > j + 1 {
                        assert!(t[(i, j)] == 0.0);
                    }
                }
                if i + 2 < n {
                    assert!(t[(i + 1, i)] == 0.0 || t[(i + 2, i + 1)] == 0.0, "{t}");
                }
            }
            // The same spectral abscissa as nalgebra's eigenvalues.
            let diff = (spectral_abscissa(&t) - abscissa(f)).abs();
            assert!(diff <= abscissa_tol * f.norm(), "{diff:e} for {f}");
        }
    }

    #[test]
    fn newton_kleinman_refines_a_rough_sign_solution() {
        // Stopping the sign iteration at a relative change of 1e-3 leaves P accurate to only
        // ~1e-6: the Newton-Kleinman steps (Bartels-Stewart on the Schur form) must bring it to
        // the rounding floor and to the same P as the default solve.
        let rough = CareOptions {
            sign_tolerance: 1e-3,
            ..CareOptions::default()
        };
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        let mut problems = vec![{
            let (a, b) = kinematic(10.0, 90.0, 13.0);
            let q = diag(&[100.0, 100.0, 1e4, 10.0, 10.0, 10.0]);
            [a, b, q, thesis_r(&table_4_1_rates())]
        }];
        for n in [3, 7, 12] {
            let a = random_matrix(&mut rng, n, n);
            let b = random_matrix(&mut rng, n, 2);
            let c = random_matrix(&mut rng, n, n);
            problems.push([a, b, c.tr_mul(&c), DMatrix::identity(2, 2)]);
        }
        for [a, b, q, r] in &problems {
            let s = solve_care_with(a, b, q, r, &rough).unwrap();
            let reference = solve_care(a, b, q, r).unwrap();
            assert!(s.newton_steps >= 1, "no refinement step taken");
            let rel = verify(a, b, q, r, &s);
            // Two quadratic steps from 1e-6 reach the floor of a few eps.
            assert!(rel < 1e-14, "relative residual {rel:e}");
            // Both solutions are the unique stabilising P, to its conditioning times eps.
            assert!((&s.p - &reference.p).norm() <= 1e-10 * reference.p.norm());
        }
    }

    use crate::model::airship::table_4_6;

    /// The 9-state airship linearised at the thesis operating point (gamma 5 deg, chi 45 deg,
    /// V 10 m/s, trimmed in calm air), with Q (4.61) and R (4.62) (u_max: thrust rate 50 N/s,
    /// bank rate 5 deg/s, attack rate 2 deg/s).
    fn airship_problem(model: &Airship) -> [DMatrix<f64>; 4] {
        let calm = WindSample::calm();
        let x = model
            .trim_state(
                &Vector3::zeros(),
                5f64.to_radians(),
                45f64.to_radians(),
                10.0,
                &calm,
            )
            .unwrap();
        let (a, b) = model.jacobians(&x, &nalgebra::SVector::<f64, 3>::zeros(), &calm);
        let a = DMatrix::from_column_slice(9, 9, a.as_slice());
        let b = DMatrix::from_column_slice(9, 3, b.as_slice());
        let q = diag(&[1e3, 1e3, 1e4, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0]);
        let r = thesis_r(&[50.0, 5f64.to_radians(), 2f64.to_radians()]);
        [a, b, q, r]
    }

    #[test]
    fn default_airship_at_the_thesis_point_is_not_stabilisable() {
        // The project's default airship (sea-level density, neutral buoyancy B = m g) trims
        // wings level with zero normal force N = T sin(alpha) + L (the nose-down attitude
        // cancels the CL0 lift). Then every entry of the chi' row of A is zero: the bank angle
        // tilts no force (d chi'/d sigma = N cos(sigma) / ((m + m22) V cos gamma) = 0), so the
        // heading, which drives x and y, is uncontrollable at eigenvalue 0 (PBH rank test:
        // [A, B] has rank 8). No stabilising P exists and the solver must say so.
        let [a, b, q, r] = airship_problem(&Airship::new(&table_4_6()));
        let heading_row = a.row(crate::model::airship::CHI).amax();
        // The row is zero up to the rounding of N (~1e-12 N over (m + m22) V ~ 3e4 kg m/s).
        assert!(heading_row < 1e-12, "chi' row {heading_row:e}");
        let mut ab = DMatrix::zeros(9, 12);
        ab.view_mut((0, 0), (9, 9)).copy_from(&a);
        ab.view_mut((0, 9), (9, 3)).copy_from(&b);
        let sv = ab.singular_values();
        assert!(sv.min() < 1e-12 * sv.max(), "[A, B] singular values {sv}");
        let e = solve_care(&a, &b, &q, &r).unwrap_err();
        assert!(not_stabilisable(&e), "{e:?}");
    }

    #[test]
    fn airship_with_a_normal_force_at_trim_is_stabilised() {
        // The same airship and weights where the trim needs a normal force (the thesis does not
        // give its density): Archimedes' buoyancy at 0.7 and 0.8 kg/m^3 (ISA ~5.5 and ~4.2 km),
        // where the ship is heavier than the air it displaces, so N = (m g - B) cos gamma > 0
        // and the bank turns it.
        for rho in [0.7, 0.8] {
            let aero = AeroParams {
                air_density_kg_m3: rho,
                buoyancy: Buoyancy::Archimedes,
                ..AeroParams::default()
            };
            let model = Airship::with_aero(&table_4_6(), aero);
            let [a, b, q, r] = airship_problem(&model);
            let s = solve_care(&a, &b, &q, &r).unwrap();
            let rel = verify(&a, &b, &q, &r, &s);
            assert!(rel < RESIDUAL_TOL, "rho {rho}: relative residual {rel:e}");
            println!(
                "airship rho {rho}: relative residual {rel:e}, abscissa {:.4e}, sign \
                 iterations {}, Newton steps {}, diag P {:.4e}",
                abscissa(&(&a - &b * &s.k)),
                s.sign_iterations,
                s.newton_steps,
                s.p.diagonal().transpose()
            );
        }
    }

    #[test]
    fn airship_heavy_for_its_cruise_is_stabilised() {
        // The airship the controller uses (docs/control.md, airship): sea-level density,
        // statically heavy by its zero-incidence lift at the 10 m/s cruise, so the trim needs
        // N ~ 3.2 kN and bank turns it.
        let ir = table_4_6();
        let model = Airship::with_aero(&ir, AeroParams::heavy_for_cruise(&ir, 10.0));
        let [a, b, q, r] = airship_problem(&model);
        let s = solve_care(&a, &b, &q, &r).unwrap();
        let rel = verify(&a, &b, &q, &r, &s);
        assert!(rel < RESIDUAL_TOL, "relative residual {rel:e}");
        assert!(abscissa(&(&a - &b * &s.k)) < 0.0);
        println!("heavy airship: diag P {:.4e}", s.p.diagonal().transpose());
    }

    fn not_stabilisable(e: &RiccatiError) -> bool {
        matches!(
            e,
            RiccatiError::ImaginaryAxisEigenvalue { .. }
                | RiccatiError::SignNotConverged { .. }
                | RiccatiError::NoStabilisingSolution
                | RiccatiError::NotStabilising { .. }
        )
    }

    #[test]
    fn errors_name_the_problem() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = diag(&[1.0]);
        // Dimensions.
        let e = solve_care(&a, &DMatrix::zeros(3, 1), &q, &r).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::DimensionMismatch {
                matrix: "B",
                rows: 3,
                ..
            }
        ));
        let e = solve_care(&a, &b, &q, &DMatrix::identity(2, 2)).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::DimensionMismatch { matrix: "R", .. }
        ));
        let e = solve_care(&DMatrix::zeros(2, 3), &b, &q, &r).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::DimensionMismatch { matrix: "A", .. }
        ));
        let e = solve_care(&a, &DMatrix::zeros(2, 0), &q, &DMatrix::zeros(0, 0)).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::Empty {
                states: 2,
                inputs: 0
            }
        ));
        // Non-finite entries.
        let mut bad = q.clone();
        bad[(1, 0)] = f64::NAN;
        let e = solve_care(&a, &b, &bad, &r).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::NonFinite {
                matrix: "Q",
                row: 1,
                col: 0,
                ..
            }
        ));
        let mut bad = a.clone();
        bad[(0, 1)] = f64::INFINITY;
        assert!(matches!(
            solve_care(&bad, &b, &q, &r).unwrap_err(),
            RiccatiError::NonFinite { matrix: "A", .. }
        ));
        // R: indefinite, singular, asymmetric.
        for bad_r in [diag(&[-1.0]), diag(&[0.0])] {
            assert!(matches!(
                solve_care(&a, &b, &q, &bad_r).unwrap_err(),
                RiccatiError::RNotPositiveDefinite { .. }
            ));
        }
        let b2 = DMatrix::identity(2, 2);
        let asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
        assert!(matches!(
            solve_care(&a, &b2, &q, &asym).unwrap_err(),
            RiccatiError::RNotPositiveDefinite { asymmetry, .. } if asymmetry > 0.1
        ));
        // Q: indefinite, asymmetric; the zero matrix is semi-definite and accepted.
        let e = solve_care(&a, &b, &diag(&[1.0, -1e-3]), &r).unwrap_err();
        assert!(matches!(
            e,
            RiccatiError::QNotPositiveSemidefinite { min_eigenvalue, .. }
                if (min_eigenvalue + 1e-3).abs() < 1e-12
        ));
        assert!(matches!(
            solve_care(&a, &b, &asym, &r).unwrap_err(),
            RiccatiError::QNotPositiveSemidefinite { .. }
        ));
        let stable = diag(&[-1.0, -2.0]);
        let s = solve_care(&stable, &b, &DMatrix::zeros(2, 2), &r).unwrap();
        assert!(s.p.amax() <= 1e-15, "Q = 0, A stable: P = 0, got {}", s.p);
        // Not stabilisable: an uncontrollable unstable mode (x1' = x1, no input on x1).
        let unstable = diag(&[1.0, -1.0]);
        let e = solve_care(&unstable, &b, &q, &r).unwrap_err();
        assert!(not_stabilisable(&e), "{e:?}");
        // Not detectable: the double integrator with Q = 0 (both modes at 0 unobserved) puts
        // Hamiltonian eigenvalues at 0.
        let e = solve_care(&a, &b, &DMatrix::zeros(2, 2), &r).unwrap_err();
        assert!(not_stabilisable(&e), "{e:?}");
        // An undamped, unactuated oscillator: Hamiltonian eigenvalues +-i exactly.
        let osc = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let e = solve_care(&osc, &DMatrix::zeros(2, 1), &q, &r).unwrap_err();
        assert!(not_stabilisable(&e), "{e:?}");
        // The messages say what to look at.
        assert!(e.to_string().contains("stabilisable"));
    }
}
