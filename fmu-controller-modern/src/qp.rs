//! Constrained thrust allocation as a quadratic program (Johansen & Fossen
//! 2013, "Control allocation — a survey", Automatica 49(5):1087–1103; for
//! fixed-axis units the problem is convex and small).
//!
//! The Pelican's seven units act along fixed axes: main propeller i gives
//! (1, 0, −y_i)·u_i, tunnel i (0, 1, x_i)·u_i (plant signs). In per-unit
//! variables v_i = u_i / T_i (T_i the unit's effective forward thrust) and
//! scaled residuals σ_k = s_k / F_k the problem
//!
//! ```text
//! minimise   Σ v_i² + Σ q_k σ_k² + ρ Σ (v_i − v_prev,i)²
//! subject to Σ_i (B_ki T_i / F_k) v_i + σ_k = τ_k / F_k,     lb ≤ v ≤ ub
//! ```
//!
//! becomes, with σ eliminated, a box-constrained QP in v:
//! H = I + ρI + B_sᵀ Q B_s, g = −B_sᵀ Q τ_s − ρ v_prev, minimise ½vᵀHv + gᵀv
//! (up to a factor 2). The bounds hold the thrust limits (−reverse_ratio
//! … 1), the rate limits (|v − v_prev| ≤ Δ) and an unavailable unit's 0.
//! Heading priority is the weight q_n ≫ q_x, q_y: beyond capacity the
//! solver gives up position before heading, and it uses every unit that
//! can help, the main propellers' differential thrust included.
//!
//! [`solve_box`] is a primal active-set method (Nocedal & Wright 2006,
//! Numerical Optimization, 2nd ed., algorithm 16.3) with a dense Cholesky
//! factor of the free block: exact at its optimum, deterministic, no heap.

/// Problem size: the units.
pub const N: usize = crate::data::UNITS;

/// The result of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxSolution {
    /// The minimiser.
    pub x: [f64; N],
    /// Iterations taken.
    pub iterations: u32,
    /// An optimum was reached (false: the iteration limit, x feasible).
    pub converged: bool,
}

/// Cholesky solve of the free block `free` of `h` for right-hand side `r`;
/// false when the block is not positive definite.
fn chol_solve(h: &[[f64; N]; N], free: &[usize], r: &mut [f64; N]) -> bool {
    let n = free.len();
    let mut l = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..=i {
            let mut s = h[free[i]][free[j]];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s <= 0.0 {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut z = [0.0; N];
    for i in 0..n {
        let mut s = r[i];
        for k in 0..i {
            s -= l[i][k] * z[k];
        }
        z[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = z[i];
        for k in i + 1..n {
            s -= l[k][i] * r[k];
        }
        r[i] = s / l[i][i];
    }
    true
}

/// The bound to release at a stationary point of the working set `at`
/// (gradient `gr`): the one whose multiplier has the wrong sign, the
/// largest such; none at the optimum. At a lower bound the multiplier is
/// gr_i (≥ 0 at the optimum), at an upper bound −gr_i.
fn release(at: &[i8; N], gr: &[f64; N], lb: &[f64; N], ub: &[f64; N]) -> Option<usize> {
    let mut worst = None;
    let mut worst_val = -1e-12 * gr.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    for i in 0..N {
        if at[i] == 0 || lb[i] == ub[i] {
            continue;
        }
        let mult = if at[i] < 0 { gr[i] } else { -gr[i] };
        if mult < worst_val {
            worst_val = mult;
            worst = Some(i);
        }
    }
    worst
}

/// Minimise ½xᵀHx + gᵀx subject to lb ≤ x ≤ ub (H symmetric positive
/// definite, lb ≤ ub), from the feasible point `start` clamped into the
/// box. An index with lb = ub is fixed there.
pub fn solve_box(
    h: &[[f64; N]; N],
    g: &[f64; N],
    lb: &[f64; N],
    ub: &[f64; N],
    start: &[f64; N],
) -> BoxSolution {
    // Working set: 0 free, −1 at its lower bound, +1 at its upper bound.
    let mut at = [0i8; N];
    let mut x = [0.0; N];
    for i in 0..N {
        x[i] = start[i].clamp(lb[i], ub[i]);
        if lb[i] == ub[i] || x[i] == lb[i] {
            at[i] = -1;
        } else if x[i] == ub[i] {
            at[i] = 1;
        }
    }
    let grad = |x: &[f64; N]| -> [f64; N] {
        std::array::from_fn(|i| g[i] + (0..N).map(|j| h[i][j] * x[j]).sum::<f64>())
    };
    let mut iterations = 0;
    let limit = 10 * N as u32 + 10;
    while iterations < limit {
        iterations += 1;
        let gr = grad(&x);
        let mut free = [0usize; N];
        let mut nf = 0;
        for i in 0..N {
            if at[i] == 0 {
                free[nf] = i;
                nf += 1;
            }
        }
        let free = &free[..nf];
        // Newton step on the free block: H_FF p = −gr_F.
        let mut p = [0.0; N];
        for (k, &i) in free.iter().enumerate() {
            p[k] = -gr[i];
        }
        if nf > 0 && !chol_solve(h, free, &mut p) {
            break;
        }
        let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let step_norm = p[..nf].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if step_norm <= 1e-14 * scale {
            // Stationary on the working set.
            match release(&at, &gr, lb, ub) {
                None => {
                    return BoxSolution {
                        x,
                        iterations,
                        converged: true,
                    }
                }
                Some(i) => at[i] = 0,
            }
            continue;
        }
        // Longest step along p within the box.
        let mut alpha = 1.0;
        let mut block = None;
        for (k, &i) in free.iter().enumerate() {
            let pi = p[k];
            let a = if pi < 0.0 {
                (lb[i] - x[i]) / pi
            } else if pi > 0.0 {
                (ub[i] - x[i]) / pi
            } else {
                f64::INFINITY
            };
            if a < alpha {
                alpha = a;
                block = Some((i, pi < 0.0));
            }
        }
        for (k, &i) in free.iter().enumerate() {
            x[i] += alpha * p[k];
        }
        if let Some((i, low)) = block {
            if low {
                x[i] = lb[i];
                at[i] = -1;
            } else {
                x[i] = ub[i];
                at[i] = 1;
            }
        } else {
            // A full step is the minimiser on this working set: the next
            // pass finds p = 0 and checks the multipliers; take that now.
            match release(&at, &grad(&x), lb, ub) {
                None => {
                    return BoxSolution {
                        x,
                        iterations,
                        converged: true,
                    }
                }
                Some(i) => at[i] = 0,
            }
        }
    }
    BoxSolution {
        x,
        iterations,
        converged: false,
    }
}

/// One allocation problem in per-unit form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
    /// Scaled effectiveness B_s (3 × N): B_ki T_i / F_k.
    pub b: [[f64; N]; 3],
    /// Scaled demand τ_k / F_k.
    pub tau: [f64; 3],
    /// Residual weights q.
    pub q: [f64; 3],
    /// Smoothing weight ρ.
    pub rho: f64,
    /// Previous solution, per unit (clamped into the thrust box).
    pub prev: [f64; N],
    /// Lower bounds.
    pub lb: [f64; N],
    /// Upper bounds.
    pub ub: [f64; N],
}

impl Problem {
    /// H and g of the eliminated problem.
    pub fn hessian_gradient(&self) -> ([[f64; N]; N], [f64; N]) {
        let mut h = [[0.0; N]; N];
        let mut g = [0.0; N];
        for i in 0..N {
            for j in 0..N {
                let mut s = 0.0;
                for k in 0..3 {
                    s += self.b[k][i] * self.q[k] * self.b[k][j];
                }
                h[i][j] = s;
            }
            h[i][i] += 1.0 + self.rho;
            let mut s = 0.0;
            for k in 0..3 {
                s += self.b[k][i] * self.q[k] * self.tau[k];
            }
            g[i] = -s - self.rho * self.prev[i];
        }
        (h, g)
    }

    /// Solve with the active-set method, warm-started at the previous
    /// solution.
    pub fn solve(&self) -> BoxSolution {
        let (h, g) = self.hessian_gradient();
        solve_box(&h, &g, &self.lb, &self.ub, &self.prev)
    }

    /// The objective at v (for tests and the oracle comparison).
    pub fn cost(&self, v: &[f64; N]) -> f64 {
        let mut c = 0.0;
        for i in 0..N {
            c += v[i] * v[i] + self.rho * (v[i] - self.prev[i]).powi(2);
        }
        for k in 0..3 {
            let r = self.tau[k] - (0..N).map(|i| self.b[k][i] * v[i]).sum::<f64>();
            c += self.q[k] * r * r;
        }
        c
    }
}
