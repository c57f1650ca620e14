//! A small L-BFGS minimizer with a strong-Wolfe line search (Nocedal & Wright, Alg. 7.4,
//! 3.5 and 3.6; the zoom step interpolates with a safeguarded cubic).

/// Options of [`lbfgs`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LbfgsOptions {
    /// Number of stored correction pairs.
    pub memory: usize,
    /// Maximum number of iterations.
    pub max_iterations: usize,
    /// Stop when `‖∇f‖∞ ≤ gradient_tolerance · max(1, ‖∇f(x₀)‖∞)`.
    pub gradient_tolerance: f64,
    /// Stop when `f_prev − f ≤ value_tolerance · max(1, |f|)`.
    pub value_tolerance: f64,
}

impl Default for LbfgsOptions {
    fn default() -> Self {
        Self {
            memory: 10,
            max_iterations: 2000,
            gradient_tolerance: 1e-10,
            value_tolerance: 1e-15,
        }
    }
}

/// Result of [`lbfgs`].
#[derive(Debug, Clone, PartialEq)]
pub struct LbfgsReport {
    /// The minimizer found.
    pub x: Vec<f64>,
    /// Its value.
    pub value: f64,
    /// Iterations performed.
    pub iterations: usize,
    /// Whether a tolerance was met (rather than the iteration budget or a failed line search).
    pub converged: bool,
}

const C1: f64 = 1e-4;
const C2: f64 = 0.9;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn inf_norm(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Minimizes `f` (returning value and gradient) from `x0`.
pub fn lbfgs<F>(f: F, x0: Vec<f64>, options: &LbfgsOptions) -> LbfgsReport
where
    F: Fn(&[f64]) -> (f64, Vec<f64>),
{
    let mut x = x0;
    let (mut fx, mut g) = f(&x);
    let g0 = inf_norm(&g).max(1.0);
    let mut s_hist: Vec<Vec<f64>> = Vec::new();
    let mut y_hist: Vec<Vec<f64>> = Vec::new();
    let mut rho: Vec<f64> = Vec::new();
    for iteration in 0..options.max_iterations {
        if inf_norm(&g) <= options.gradient_tolerance * g0 {
            return report(x, fx, iteration, true);
        }
        let d = direction(&g, &s_hist, &y_hist, &rho);
        let slope = dot(&g, &d);
        let (d, slope) = if slope < 0.0 {
            (d, slope)
        } else {
            s_hist.clear();
            y_hist.clear();
            rho.clear();
            (g.iter().map(|v| -v).collect(), -dot(&g, &g))
        };
        let initial = if s_hist.is_empty() {
            (1.0 / inf_norm(&g)).min(1.0)
        } else {
            1.0
        };
        let Some((alpha, f_new, g_new)) = line_search(&f, &x, fx, slope, &d, initial) else {
            return report(x, fx, iteration, false);
        };
        let s: Vec<f64> = d.iter().map(|v| alpha * v).collect();
        x.iter_mut().zip(&s).for_each(|(xi, si)| *xi += si);
        let y: Vec<f64> = g_new.iter().zip(&g).map(|(a, b)| a - b).collect();
        let sy = dot(&s, &y);
        if sy > 1e-300 {
            if s_hist.len() == options.memory {
                s_hist.remove(0);
                y_hist.remove(0);
                rho.remove(0);
            }
            s_hist.push(s);
            y_hist.push(y);
            rho.push(1.0 / sy);
        }
        let decrease = fx - f_new;
        fx = f_new;
        g = g_new;
        if decrease <= options.value_tolerance * fx.abs().max(1.0) {
            return report(x, fx, iteration + 1, true);
        }
    }
    let converged = inf_norm(&g) <= options.gradient_tolerance * g0;
    report(x, fx, options.max_iterations, converged)
}

fn report(x: Vec<f64>, value: f64, iterations: usize, converged: bool) -> LbfgsReport {
    LbfgsReport {
        x,
        value,
        iterations,
        converged,
    }
}

/// The two-loop recursion: `−H g`.
fn direction(g: &[f64], s: &[Vec<f64>], y: &[Vec<f64>], rho: &[f64]) -> Vec<f64> {
    let mut q = g.to_vec();
    let mut alpha = vec![0.0; s.len()];
    for i in (0..s.len()).rev() {
        alpha[i] = rho[i] * dot(&s[i], &q);
        q.iter_mut()
            .zip(&y[i])
            .for_each(|(qj, yj)| *qj -= alpha[i] * yj);
    }
    if let (Some(sl), Some(yl)) = (s.last(), y.last()) {
        let gamma = dot(sl, yl) / dot(yl, yl);
        q.iter_mut().for_each(|v| *v *= gamma);
    }
    for i in 0..s.len() {
        let beta = rho[i] * dot(&y[i], &q);
        q.iter_mut()
            .zip(&s[i])
            .for_each(|(qj, sj)| *qj += (alpha[i] - beta) * sj);
    }
    q.iter_mut().for_each(|v| *v = -*v);
    q
}

struct Trial {
    alpha: f64,
    value: f64,
    slope: f64,
    gradient: Vec<f64>,
}

fn evaluate<F>(f: &F, x: &[f64], d: &[f64], alpha: f64) -> Trial
where
    F: Fn(&[f64]) -> (f64, Vec<f64>),
{
    let point: Vec<f64> = x.iter().zip(d).map(|(xi, di)| xi + alpha * di).collect();
    let (value, gradient) = f(&point);
    Trial {
        alpha,
        value,
        slope: dot(&gradient, d),
        gradient,
    }
}

/// Strong-Wolfe line search; `None` when no acceptable step is found.
fn line_search<F>(
    f: &F,
    x: &[f64],
    f0: f64,
    slope0: f64,
    d: &[f64],
    initial: f64,
) -> Option<(f64, f64, Vec<f64>)>
where
    F: Fn(&[f64]) -> (f64, Vec<f64>),
{
    let mut prev = Trial {
        alpha: 0.0,
        value: f0,
        slope: slope0,
        gradient: Vec::new(),
    };
    let mut alpha = initial;
    for i in 0..40 {
        let t = evaluate(f, x, d, alpha);
        if !t.value.is_finite() {
            alpha = 0.5 * (prev.alpha + alpha);
            continue;
        }
        if t.value > f0 + C1 * alpha * slope0 || (i > 0 && t.value >= prev.value) {
            return zoom(f, x, f0, slope0, d, prev, t);
        }
        if t.slope.abs() <= -C2 * slope0 {
            return Some((t.alpha, t.value, t.gradient));
        }
        if t.slope >= 0.0 {
            return zoom(f, x, f0, slope0, d, t, prev);
        }
        alpha *= 2.0;
        prev = t;
    }
    None
}

fn zoom<F>(
    f: &F,
    x: &[f64],
    f0: f64,
    slope0: f64,
    d: &[f64],
    mut lo: Trial,
    mut hi: Trial,
) -> Option<(f64, f64, Vec<f64>)>
where
    F: Fn(&[f64]) -> (f64, Vec<f64>),
{
    for _ in 0..60 {
        let alpha = interpolate(&lo, &hi);
        let t = evaluate(f, x, d, alpha);
        if t.value > f0 + C1 * alpha * slope0 || t.value >= lo.value {
            hi = t;
        } else {
            if t.slope.abs() <= -C2 * slope0 {
                return Some((t.alpha, t.value, t.gradient));
            }
            if t.slope * (hi.alpha - lo.alpha) >= 0.0 {
                hi = lo;
            }
            lo = t;
        }
        if (hi.alpha - lo.alpha).abs() <= 1e-16 * lo.alpha.abs().max(1e-300) {
            break;
        }
    }
    // Accept the best sufficient-decrease point found, if it moved at all.
    (lo.alpha > 0.0 && lo.value < f0).then(|| {
        let gradient = if lo.gradient.is_empty() {
            evaluate(f, x, d, lo.alpha).gradient
        } else {
            lo.gradient
        };
        (lo.alpha, lo.value, gradient)
    })
}

/// Minimizer of the cubic through both ends (values and slopes), kept inside the middle
/// 80 % of the bracket; bisection when the cubic has no real minimizer.
fn interpolate(a: &Trial, b: &Trial) -> f64 {
    let (lo, hi) = (a.alpha.min(b.alpha), a.alpha.max(b.alpha));
    let d1 = a.slope + b.slope - 3.0 * (a.value - b.value) / (a.alpha - b.alpha);
    let disc = d1 * d1 - a.slope * b.slope;
    let mid = 0.5 * (lo + hi);
    if disc < 0.0 || !disc.is_finite() {
        return mid;
    }
    let d2 = (b.alpha - a.alpha).signum() * disc.sqrt();
    let t = b.alpha - (b.alpha - a.alpha) * (b.slope + d2 - d1) / (b.slope - a.slope + 2.0 * d2);
    let margin = 0.1 * (hi - lo);
    if t.is_finite() && t > lo + margin && t < hi - margin {
        t
    } else {
        mid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimizes_rosenbrock() {
        let f = |x: &[f64]| {
            let (a, b) = (x[0], x[1]);
            let value = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
            let grad = vec![
                -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                200.0 * (b - a * a),
            ];
            (value, grad)
        };
        let r = lbfgs(f, vec![-1.2, 1.0], &LbfgsOptions::default());
        assert!(r.converged);
        assert!(
            (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 1.0).abs() < 1e-6,
            "{:?}",
            r.x
        );
    }
}
