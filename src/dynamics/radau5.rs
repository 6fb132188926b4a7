//! RADAU5: the 3-stage Radau IIA collocation method of order 5 with step-size control, as in
//! Hairer and Wanner's Fortran code RADAU5 (version of 1996, small correction 2002), written
//! for 2-state systems with fixed-size arrays.
//!
//! One step from (t, y) with step h solves the stage system for Z = (z1, z2, z3),
//! z_i = Y_i − y,
//!
//! ```text
//!   Z = h (A ⊗ I) F(Z),   F(Z)_i = f(t + c_i h, y + z_i),   c = ((4 − √6)/10, (4 + √6)/10, 1),
//! ```
//!
//! and sets y₁ = y + z3 (stiffly accurate). The simplified Newton iteration uses the Jacobian J
//! at (t, y) and the eigen-decomposition T⁻¹A⁻¹T = diag(γ, α ± iβ) of A⁻¹: in W = (T⁻¹ ⊗ I) Z
//! it splits into one real system (γ/h − J)ΔW₁ = … and one complex system
//! ((α + iβ)/h − J)(ΔW₂ + iΔW₃) = …, which for 2 states are 2×2 real and complex solves by
//! explicit inverses. The Jacobian is recomputed only when the last Newton iteration
//! contracted slowly (θ > 0.001) and the matrices are kept when the new step size is within
//! [1, 1.2]·h (Hairer's QUOT1, QUOT2). Newton stops when η‖ΔW‖ ≤ κ·tol with η = θ/(1 − θ)
//! and gives up (the step is halved) after 7 iterations or when θ ≥ 0.99, or shortens the step
//! when the predicted final residual is too large.
//!
//! The error estimate (Hairer–Wanner IV.8, eq. 8.20 and the filter 8.19) is
//! err = ‖(γ₀ h)⁻¹ (I − γ₀ h J)⁻¹ [γ₀ h f(t, y) + e₁z₁ + e₂z₂ + e₃z₃]‖ with γ₀ = 1/γ; when it
//! fails at the first step or after a rejection, it is evaluated once more with f at
//! y + err (the second filter of the code). The next step comes from the standard formula
//! h_new = h·fac·err^{-1/4} (fac = min(0.9, 0.9·(2·7 + 1)/(newt + 2·7))), bounded by
//! 0.2 ≤ h_new/h ≤ 8, together with Gustafsson's predictive controller
//! h_new = h·(h_acc/h)·(err²/err_acc)^{-1/4}/0.9, the smaller of both.
//!
//! Tolerances are transformed as the Fortran code does: rtol' = 0.1·rtol^{2/3},
//! atol' = rtol'·atol/rtol, because the error estimate is of order 3.
//!
//! Dense output is the collocation polynomial of the last step (order 3 uniformly), which also
//! gives the Newton starting values of the next step.
//!
//! # References
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996,
//! section IV.8; the Fortran code RADAU5 distributed with the book.

use super::ode::{
    DenseStep, IntegrationError, Integrator, IntegratorSettings, OdeModel, SolverStats, State,
    StepObserver, check_tolerances, initial_step, is_finite, step_underflow,
};

const SQ6: f64 = 2.449_489_742_783_178;
const C1: f64 = (4.0 - SQ6) / 10.0;
const C2: f64 = (4.0 + SQ6) / 10.0;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
const DD1: f64 = -(13.0 + 7.0 * SQ6) / 3.0;
const DD2: f64 = (-13.0 + 7.0 * SQ6) / 3.0;
const DD3: f64 = -1.0 / 3.0;

// T and T⁻¹ of the real/complex decomposition of A⁻¹, as printed (20 digits) in the Fortran
// code; f64 rounds them.
#[allow(clippy::excessive_precision)]
mod transform {
    pub const T11: f64 = 9.123_239_487_089_294_279_2e-2;
    pub const T12: f64 = -0.141_255_295_020_954_208_43;
    pub const T13: f64 = -3.002_919_410_514_742_449_2e-2;
    pub const T21: f64 = 0.241_717_932_707_107_018_96;
    pub const T22: f64 = 0.204_129_352_293_799_931_99;
    pub const T23: f64 = 0.382_942_112_757_261_937_79;
    pub const T31: f64 = 0.966_048_182_615_092_936_19;
    pub const TI11: f64 = 4.325_579_890_063_155_351;
    pub const TI12: f64 = 0.339_199_251_815_809_869_54;
    pub const TI13: f64 = 0.541_770_539_935_874_871_19;
    pub const TI21: f64 = -4.178_718_591_551_904_727_3;
    pub const TI22: f64 = -0.327_682_820_761_062_387_08;
    pub const TI23: f64 = 0.476_623_554_500_550_451_96;
    pub const TI31: f64 = -0.502_872_634_945_786_875_95;
    pub const TI32: f64 = 2.571_926_949_855_605_429_2;
    pub const TI33: f64 = -0.596_039_204_828_224_924_97;
}
use transform::*;

/// Unit roundoff assumed by the Fortran code.
const UROUND: f64 = 1e-16;
/// Maximum Newton iterations per step (NIT).
const NIT: u32 = 7;
/// Recompute J after a step whose Newton contraction θ exceeded this (THET).
const THET: f64 = 0.001;
/// Safety factor of the step-size formula (SAFE).
const SAFE: f64 = 0.9;
/// Keep h (and the decompositions) when QUOT1 ≤ h_new/h ≤ QUOT2.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Bounds of 1/(h_new/h): 0.2 ≤ h_new/h ≤ 8 (FACL = 1/0.2, FACR = 1/8).
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// Consecutive Newton failures (divergence or too slow contraction) before giving up. Each
/// shortens the step (halving or the predicted factor), so 30 of them mean a factor of at least
/// 1e3–1e9 without convergence: the iteration, not the step size, is the problem.
const MAX_NEWTON_FAILURES: u32 = 30;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn mul(self, o: Self) -> Self {
        Self {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
    fn sub(self, o: Self) -> Self {
        Self {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
    fn add(self, o: Self) -> Self {
        Self {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
    fn recip(self) -> Self {
        let d = self.re * self.re + self.im * self.im;
        Self {
            re: self.re / d,
            im: -self.im / d,
        }
    }
    fn real(re: f64) -> Self {
        Self { re, im: 0.0 }
    }
}

/// Collocation polynomial of one accepted step.
pub struct RadauDense {
    t_old: f64,
    t_new: f64,
    h: f64,
    /// y(t_new) and the three divided-difference coefficients (CONT of the Fortran code).
    c: [State; 4],
}

impl DenseStep for RadauDense {
    fn t_old(&self) -> f64 {
        self.t_old
    }
    fn t_new(&self) -> f64 {
        self.t_new
    }
    fn eval(&self, t: f64) -> State {
        let s = (t - self.t_new) / self.h;
        let c = &self.c;
        let e = |i: usize| c[0][i] + s * (c[1][i] + (s - C2M1) * (c[2][i] + (s - C1M1) * c[3][i]));
        [e(0), e(1)]
    }
}

/// How one step attempt ended.
enum Attempt {
    /// Converged Newton iteration and error estimate `err` with `newt` iterations; `z` the
    /// stage increments.
    Converged { z: [State; 3], err: f64, newt: u32 },
    /// Contraction too slow: shorten the step by this factor and retry.
    Slow(f64),
    /// Divergence, 7 iterations without convergence or non-finite stage derivatives: halve.
    Failed { non_finite: bool },
}

/// The RADAU5 integrator for 2-state systems; see the module doc.
pub struct Radau5 {
    rtol: f64,
    atol: f64,
    fnewt: f64,
    max_steps: u64,
    t: f64,
    y: State,
    /// f(t, y), valid when `f0_valid`.
    f0: State,
    f0_valid: bool,
    /// Step size of the next attempt; 0 before the first (then chosen by HINIT).
    h: f64,
    /// Last accepted step (HOLD), for the Newton starting values.
    hold: f64,
    /// Gustafsson controller memory: last accepted step and error.
    hacc: f64,
    erracc: f64,
    jac: [[f64; 2]; 2],
    need_jac: bool,
    /// The Jacobian was evaluated at the current (t, y) (CALJAC).
    caljac: bool,
    /// Inverses of γ/h − J and (α + iβ)/h − J, for step size `lu_h` (NaN: none).
    e1: [[f64; 2]; 2],
    e2: [[Complex; 2]; 2],
    lu_h: f64,
    /// Collocation polynomial of the last accepted step (CONT(N+1..4N)).
    cont: [State; 3],
    first: bool,
    reject: bool,
    faccon: f64,
    theta: f64,
    dynold: f64,
    thqold: f64,
    accepted_since_restart: u64,
    attempts: u64,
    stats: SolverStats,
    u1: f64,
    alph: f64,
    beta: f64,
}

impl Radau5 {
    fn scal(&self) -> State {
        [
            self.atol + self.rtol * self.y[0].abs(),
            self.atol + self.rtol * self.y[1].abs(),
        ]
    }

    /// Inverts γ/h − J and (α + iβ)/h − J for the current h; false if singular.
    fn decompose(&mut self) -> bool {
        let h = self.h;
        let j = self.jac;
        let fac1 = self.u1 / h;
        let m = [[fac1 - j[0][0], -j[0][1]], [-j[1][0], fac1 - j[1][1]]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det == 0.0 || !det.is_finite() {
            return false;
        }
        self.e1 = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        let a = Complex {
            re: self.alph / h,
            im: self.beta / h,
        };
        let c = [
            [a.sub(Complex::real(j[0][0])), Complex::real(-j[0][1])],
            [Complex::real(-j[1][0]), a.sub(Complex::real(j[1][1]))],
        ];
        let det = c[0][0].mul(c[1][1]).sub(c[0][1].mul(c[1][0]));
        if det.re.abs() + det.im.abs() == 0.0 || !(det.re.is_finite() && det.im.is_finite()) {
            return false;
        }
        let inv = det.recip();
        self.e2 = [
            [c[1][1].mul(inv), Complex::real(0.0).sub(c[0][1]).mul(inv)],
            [Complex::real(0.0).sub(c[1][0]).mul(inv), c[0][0].mul(inv)],
        ];
        self.lu_h = h;
        self.stats.lu_decompositions += 1;
        true
    }

    fn solve_real(&self, r: State) -> State {
        let e = &self.e1;
        [
            e[0][0] * r[0] + e[0][1] * r[1],
            e[1][0] * r[0] + e[1][1] * r[1],
        ]
    }

    /// One attempt of the step (t, h): Newton iteration and error estimate. `start` holds the
    /// coefficients at t; the coefficients at t + h are returned for reuse.
    fn attempt<M: OdeModel>(&mut self, model: &M, start: &M::Frozen) -> (Attempt, M::Frozen) {
        let h = self.h;
        let t = self.t;
        let y = self.y;
        let mut z = [[0.0; 2]; 3];
        let mut w = [[0.0; 2]; 3];
        if !self.first {
            let c3q = h / self.hold;
            let cq = [C1 * c3q, C2 * c3q, c3q];
            for i in 0..2 {
                let (ak1, ak2, ak3) = (self.cont[0][i], self.cont[1][i], self.cont[2][i]);
                for k in 0..3 {
                    z[k][i] = cq[k] * (ak1 + (cq[k] - C2M1) * (ak2 + (cq[k] - C1M1) * ak3));
                }
                w[0][i] = TI11 * z[0][i] + TI12 * z[1][i] + TI13 * z[2][i];
                w[1][i] = TI21 * z[0][i] + TI22 * z[1][i] + TI23 * z[2][i];
                w[2][i] = TI31 * z[0][i] + TI32 * z[1][i] + TI33 * z[2][i];
            }
        }
        let frozen = [
            model.freeze(t + C1 * h),
            model.freeze(t + C2 * h),
            model.freeze(t + h),
        ];
        (
            self.newton_and_error(model, start, &frozen, y, z, w),
            frozen[2],
        )
    }

    /// The simplified Newton iteration from the starting values (z, w) and the error estimate.
    fn newton_and_error<M: OdeModel>(
        &mut self,
        model: &M,
        start: &M::Frozen,
        frozen: &[M::Frozen; 3],
        y: State,
        mut z: [State; 3],
        mut w: [State; 3],
    ) -> Attempt {
        let h = self.h;
        let scal = self.scal();
        let fac1 = self.u1 / h;
        let alphn = self.alph / h;
        let betan = self.beta / h;
        let mut newt = 0u32;
        self.faccon = self.faccon.max(UROUND).powf(0.8);
        self.theta = THET;
        loop {
            if newt >= NIT {
                return Attempt::Failed { non_finite: false };
            }
            let mut f = [[0.0; 2]; 3];
            for k in 0..3 {
                f[k] = model.rhs(&frozen[k], [y[0] + z[k][0], y[1] + z[k][1]]);
            }
            self.stats.rhs_evaluations += 3;
            if !(is_finite(f[0]) && is_finite(f[1]) && is_finite(f[2])) {
                return Attempt::Failed { non_finite: true };
            }
            // Right-hand sides of the transformed systems.
            let mut r1 = [0.0; 2];
            let mut r23 = [Complex::real(0.0); 2];
            for i in 0..2 {
                let a1 = TI11 * f[0][i] + TI12 * f[1][i] + TI13 * f[2][i];
                let a2 = TI21 * f[0][i] + TI22 * f[1][i] + TI23 * f[2][i];
                let a3 = TI31 * f[0][i] + TI32 * f[1][i] + TI33 * f[2][i];
                r1[i] = a1 - fac1 * w[0][i];
                r23[i] = Complex {
                    re: a2 - alphn * w[1][i] + betan * w[2][i],
                    im: a3 - alphn * w[2][i] - betan * w[1][i],
                };
            }
            let d1 = self.solve_real(r1);
            let e = &self.e2;
            let d23 = [
                e[0][0].mul(r23[0]).add(e[0][1].mul(r23[1])),
                e[1][0].mul(r23[0]).add(e[1][1].mul(r23[1])),
            ];
            newt += 1;
            self.stats.newton_iterations += 1;
            let mut dyno = 0.0;
            for i in 0..2 {
                dyno += (d1[i] / scal[i]).powi(2)
                    + (d23[i].re / scal[i]).powi(2)
                    + (d23[i].im / scal[i]).powi(2);
            }
            let dyno = (dyno / 6.0).sqrt();
            if !dyno.is_finite() {
                return Attempt::Failed { non_finite: true };
            }
            if newt > 1 && newt < NIT {
                let thq = dyno / self.dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * self.thqold).sqrt()
                };
                self.thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let dyth =
                        self.faccon * dyno * self.theta.powi((NIT - 1 - newt) as i32) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hhfac = 0.8 * qnewt.powf(-1.0 / (4.0 + (NIT - 1 - newt) as f64));
                        return Attempt::Slow(hhfac);
                    }
                } else {
                    return Attempt::Failed { non_finite: false };
                }
            }
            self.dynold = dyno.max(UROUND);
            for i in 0..2 {
                w[0][i] += d1[i];
                w[1][i] += d23[i].re;
                w[2][i] += d23[i].im;
                z[0][i] = T11 * w[0][i] + T12 * w[1][i] + T13 * w[2][i];
                z[1][i] = T21 * w[0][i] + T22 * w[1][i] + T23 * w[2][i];
                z[2][i] = T31 * w[0][i] + w[1][i];
            }
            if self.faccon * dyno <= self.fnewt {
                break;
            }
        }
        // Error estimate (ESTRAD).
        let hee = [DD1 / h, DD2 / h, DD3 / h];
        let f2 = [
            hee[0] * z[0][0] + hee[1] * z[1][0] + hee[2] * z[2][0],
            hee[0] * z[0][1] + hee[1] * z[1][1] + hee[2] * z[2][1],
        ];
        let norm = |v: State| {
            (((v[0] / scal[0]).powi(2) + (v[1] / scal[1]).powi(2)) / 2.0)
                .sqrt()
                .max(1e-10)
        };
        let mut est = self.solve_real([f2[0] + self.f0[0], f2[1] + self.f0[1]]);
        let mut err = norm(est);
        if err >= 1.0 && (self.first || self.reject) {
            let yy = [y[0] + est[0], y[1] + est[1]];
            let f1 = model.rhs(start, yy);
            self.stats.rhs_evaluations += 1;
            est = self.solve_real([f1[0] + f2[0], f1[1] + f2[1]]);
            err = norm(est);
        }
        Attempt::Converged { z, err, newt }
    }
}

impl Integrator for Radau5 {
    fn new(settings: &IntegratorSettings, t0: f64, y0: State) -> Result<Self, IntegrationError> {
        check_tolerances(settings)?;
        let rtol = 0.1 * settings.rtol.powf(2.0 / 3.0);
        let atol = rtol * settings.atol / settings.rtol;
        let fnewt = (10.0 * UROUND / rtol).max(0.03f64.min(rtol.sqrt()));
        let p1 = 81f64.cbrt();
        let p2 = 9f64.cbrt();
        let u1 = 30.0 / (6.0 + p1 - p2);
        let alph = (12.0 - p1 + p2) / 60.0;
        let beta = (p1 + p2) * 3f64.sqrt() / 60.0;
        let cno = alph * alph + beta * beta;
        Ok(Self {
            rtol,
            atol,
            fnewt,
            max_steps: settings.max_steps,
            t: t0,
            y: y0,
            f0: [0.0; 2],
            f0_valid: false,
            h: 0.0,
            hold: 0.0,
            hacc: 0.0,
            erracc: 0.01,
            jac: [[0.0; 2]; 2],
            need_jac: true,
            caljac: false,
            e1: [[0.0; 2]; 2],
            e2: [[Complex::real(0.0); 2]; 2],
            lu_h: f64::NAN,
            cont: [[0.0; 2]; 3],
            first: true,
            reject: false,
            faccon: 1.0,
            theta: THET,
            dynold: 0.0,
            thqold: 0.0,
            accepted_since_restart: 0,
            attempts: 0,
            stats: SolverStats::default(),
            u1,
            alph: alph / cno,
            beta: beta / cno,
        })
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn state(&self) -> State {
        self.y
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    fn restart(&mut self, t: f64, y: State) {
        self.t = t;
        self.y = y;
        self.f0_valid = false;
        self.need_jac = true;
        self.caljac = false;
        self.lu_h = f64::NAN;
        self.first = true;
        self.reject = false;
        self.faccon = 1.0;
        self.theta = THET;
        self.erracc = 0.01;
        self.accepted_since_restart = 0;
    }

    fn advance_to<M: OdeModel, O: StepObserver>(
        &mut self,
        model: &M,
        t_end: f64,
        observer: &mut O,
    ) -> Result<(), IntegrationError> {
        if t_end <= self.t || t_end.is_nan() {
            return Ok(());
        }
        // Coefficients at the current time: for f(t, y), the Jacobian and the error estimate.
        let mut start = model.freeze(self.t);
        if !self.f0_valid {
            self.f0 = model.rhs(&start, self.y);
            self.stats.rhs_evaluations += 1;
            if !is_finite(self.f0) {
                return Err(IntegrationError::NonFinite {
                    t: self.t,
                    what: "derivative",
                });
            }
            self.f0_valid = true;
        }
        if self.h <= 0.0 {
            let settings = IntegratorSettings {
                rtol: self.rtol,
                atol: self.atol,
                max_steps: self.max_steps,
            };
            let (h, evals) =
                initial_step(model, self.t, self.y, self.f0, &settings, 5, t_end - self.t);
            self.h = h.min(model.step_limit(self.t, &start, self.y));
            self.stats.rhs_evaluations += evals;
        }
        // The step proposed before it was cut to land on t_end; resumed with after landing.
        let mut h_free = self.h;
        let mut last = false;
        if self.t + self.h * 1.0001 >= t_end {
            self.h = t_end - self.t;
            last = true;
        }
        let mut cut_rejected = false;
        let mut newton_failures = 0u32;
        let mut non_finite = 0u32;
        let mut singular = 0u32;
        loop {
            if self.need_jac {
                self.jac = model.jacobian(&start, self.y);
                self.stats.jacobian_evaluations += 1;
                self.need_jac = false;
                self.caljac = true;
                self.lu_h = f64::NAN;
            }
            if self.lu_h != self.h && !self.decompose() {
                singular += 1;
                if singular >= 5 {
                    return Err(IntegrationError::SingularMatrix {
                        t: self.t,
                        h: self.h,
                    });
                }
                self.h *= 0.5;
                self.reject = true;
                last = false;
                cut_rejected = true;
                self.need_jac = !self.caljac;
                continue;
            }
            self.attempts += 1;
            if self.attempts > self.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t: self.t,
                    max_steps: self.max_steps,
                });
            }
            if step_underflow(self.t, self.h) {
                return Err(IntegrationError::StepSizeUnderflow {
                    t: self.t,
                    h: self.h,
                });
            }
            let h = self.h;
            let (outcome, end) = self.attempt(model, &start);
            let (z, err, newt) = match outcome {
                Attempt::Converged { z, err, newt } => (z, err, newt),
                outcome => {
                    let factor = match outcome {
                        Attempt::Slow(f) => f,
                        Attempt::Failed { non_finite: nf } => {
                            if nf {
                                non_finite += 1;
                                if non_finite >= 10 {
                                    return Err(IntegrationError::NonFinite {
                                        t: self.t,
                                        what: "stage derivative",
                                    });
                                }
                            }
                            0.5
                        }
                        Attempt::Converged { .. } => unreachable!(),
                    };
                    newton_failures += 1;
                    if newton_failures >= MAX_NEWTON_FAILURES {
                        return Err(IntegrationError::NewtonDivergence {
                            t: self.t,
                            h,
                            failures: newton_failures,
                        });
                    }
                    self.stats.rejected += 1;
                    self.h = h * factor;
                    self.reject = true;
                    last = false;
                    cut_rejected = true;
                    self.need_jac = !self.caljac;
                    continue;
                }
            };
            let fac = SAFE.min(SAFE * (1 + 2 * NIT) as f64 / (newt + 2 * NIT) as f64);
            let mut quot = FACR.max(FACL.min(err.sqrt().sqrt() / fac));
            let mut hnew = h / quot;
            if err < 1.0 {
                self.first = false;
                self.accepted_since_restart += 1;
                if self.accepted_since_restart > 1 {
                    let facgus = (self.hacc / h) * (err * err / self.erracc).sqrt().sqrt() / SAFE;
                    quot = quot.max(FACR.max(FACL.min(facgus)));
                    hnew = h / quot;
                }
                self.hacc = h;
                self.erracc = err.max(0.01);
                let t_old = self.t;
                self.t = if last { t_end } else { self.t + h };
                self.hold = h;
                let mut ynew = self.y;
                for i in 0..2 {
                    ynew[i] += z[2][i];
                    let c1 = (z[1][i] - z[2][i]) / C2M1;
                    let ak = (z[0][i] - z[1][i]) / C1MC2;
                    let acont3 = (ak - z[0][i] / C1) / C2;
                    let c2 = (ak - c1) / C1M1;
                    self.cont[0][i] = c1;
                    self.cont[1][i] = c2;
                    self.cont[2][i] = c2 - acont3;
                }
                if !is_finite(ynew) {
                    return Err(IntegrationError::NonFinite {
                        t: self.t,
                        what: "state",
                    });
                }
                self.y = ynew;
                self.stats.steps += 1;
                observer.accepted(&RadauDense {
                    t_old,
                    t_new: self.t,
                    h,
                    c: [ynew, self.cont[0], self.cont[1], self.cont[2]],
                });
                self.caljac = false;
                start = if last { model.freeze(self.t) } else { end };
                self.f0 = model.rhs(&start, self.y);
                self.stats.rhs_evaluations += 1;
                if !is_finite(self.f0) {
                    return Err(IntegrationError::NonFinite {
                        t: self.t,
                        what: "derivative",
                    });
                }
                newton_failures = 0;
                non_finite = 0;
                singular = 0;
                if self.reject {
                    hnew = hnew.min(h);
                }
                let limit = model.step_limit(self.t, &start, self.y);
                hnew = hnew.min(limit);
                self.reject = false;
                if last {
                    // A step shortened only to land on t_end says nothing about accuracy: resume
                    // with the step proposed before the cut unless the cut step was rejected.
                    self.h = if cut_rejected { hnew } else { hnew.max(h_free) }.min(limit);
                    self.need_jac = self.theta > THET;
                    return Ok(());
                }
                // The 1.0001 (as at the first step) keeps the remainder after a step at least
                // 1e-4·h_new: with the exact test of the Fortran code, a step that stops a
                // rounding error short of t_end leaves a step of 1e-16, an underflow.
                if self.t + hnew * 1.0001 >= t_end {
                    h_free = hnew;
                    self.h = t_end - self.t;
                    last = true;
                    cut_rejected = false;
                } else {
                    let qt = hnew / h;
                    if self.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
                        continue;
                    }
                    self.h = hnew;
                }
                self.need_jac = self.theta > THET;
            } else {
                self.reject = true;
                last = false;
                cut_rejected = true;
                self.h = if self.first { h * 0.1 } else { hnew };
                self.stats.rejected += 1;
                self.need_jac = !self.caljac;
            }
        }
    }
}
