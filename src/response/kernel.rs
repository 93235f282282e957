//! The response of `q'' + a1 q' + a0 q = f(t)`, `f(t) = sum of Re[c t^k e^(s t)]`, from
//! `q(0) = x0` and `q'(0) = v0`, evaluated without cancellation for every forcing frequency,
//! damping and time, at resonance, near it and far from it.
//!
//! With the characteristic roots `l1`, `l2` of `z^2 + a1 z + a0` and `E[z_0, ..., z_n]` the
//! divided difference of `z -> e^(z t)` at the nodes `z_i`:
//!
//! ```text
//! q(t)  = x0 (e^(l2 t) - l2 E[l1, l2]) + v0 E[l1, l2] + sum of Re[c k! E[l1, l2, s, ..., s]]
//! q'(t) = -a0 x0 E[l1, l2] + v0 (l1 E[l1, l2] + e^(l2 t)) + sum of Re[c k! (s E[N] + E[N - s])]
//! ```
//!
//! where `s` is repeated `k + 1` times in the multiset `N` of a drive, and `N - s` is `N`
//! with one `s` less. The response from rest to `e^(s t)` is the convolution of the impulse
//! response `E[l1, l2]` with it, `E[l1, l2, s]`, and differentiating `k` times in `s` gives
//! `t^k e^(s t)`; a velocity is the divided difference of `z e^(z t)`, which Leibniz's rule
//! for divided differences writes as above.
//!
//! A divided difference is a smooth function of its nodes: it has no singularity where two
//! nodes meet (a resonance `s = l1`, critical damping `l1 = l2`), so nothing here chooses a
//! case. What would lose digits is only the textbook way of computing it near such a meeting,
//! `(e^(a t) - e^(b t)) / (a - b)`. [`divided_difference`] therefore groups the nodes into
//! clusters that lie within [`CLUSTER`] of each other in `z t` and sums a cluster's divided
//! differences from their Taylor series about the cluster's mean (a series in the detuning
//! times `t`); only nodes of different clusters are combined by the recurrence, whose
//! denominators are then at least [`CLUSTER`].
//!
//! This file is self-contained: harmonic compiles it as `response::kernel`, and copies it
//! verbatim into every emitted `solution.rs`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number `re + i im`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C {
    /// The real part.
    pub re: f64,
    /// The imaginary part.
    pub im: f64,
}

impl C {
    /// `re + i im`.
    pub const fn new(re: f64, im: f64) -> C {
        C { re, im }
    }

    /// `|z|`.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// `e^z`.
    pub fn exp(self) -> C {
        let m = self.re.exp();
        let (sin, cos) = self.im.sin_cos();
        C::new(m * cos, m * sin)
    }

    /// `x z` for a real `x`.
    pub fn scale(self, x: f64) -> C {
        C::new(self.re * x, self.im * x)
    }
}

impl Add for C {
    type Output = C;
    fn add(self, b: C) -> C {
        C::new(self.re + b.re, self.im + b.im)
    }
}

impl Sub for C {
    type Output = C;
    fn sub(self, b: C) -> C {
        C::new(self.re - b.re, self.im - b.im)
    }
}

impl Mul for C {
    type Output = C;
    fn mul(self, b: C) -> C {
        C::new(
            self.re * b.re - self.im * b.im,
            self.re * b.im + self.im * b.re,
        )
    }
}

impl Div for C {
    type Output = C;
    /// Smith's algorithm: no overflow or underflow in `|b|^2`.
    fn div(self, b: C) -> C {
        if b.re.abs() >= b.im.abs() {
            let r = b.im / b.re;
            let d = b.re + b.im * r;
            C::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = b.re / b.im;
            let d = b.re * r + b.im;
            C::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}

impl Neg for C {
    type Output = C;
    fn neg(self) -> C {
        C::new(-self.re, -self.im)
    }
}

/// One term `Re[c t^k e^(s t)]` of the forcing per unit inertia: a constant is `s = 0`,
/// `A cos(w t + p)` is `c = A e^(i p)`, `s = i w`, and `A sin(w t + p)` is `c = -i A e^(i p)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// The complex amplitude.
    pub c: C,
    /// The complex frequency.
    pub s: C,
    /// The power of `t`.
    pub k: u32,
}

/// Nodes closer than this in `z t` are summed together from a Taylor series.
pub const CLUSTER: f64 = 1.0;

/// The roots of `z^2 + a1 z + a0`, the one of larger magnitude first when they are real
/// (the other is `a0` divided by it, so that neither is lost to cancellation).
pub fn roots(a1: f64, a0: f64) -> (C, C) {
    let h = -0.5 * a1;
    let disc = h * h - a0;
    if disc < 0.0 {
        let w = (-disc).sqrt();
        (C::new(h, w), C::new(h, -w))
    } else {
        let r = disc.sqrt();
        let big = if h < 0.0 { h - r } else { h + r };
        let small = if big == 0.0 { 0.0 } else { a0 / big };
        (C::new(big, 0.0), C::new(small, 0.0))
    }
}

/// `(q(t), q'(t))` of `q'' + a1 q' + a0 q = sum of the drives`, `q(0) = x0`, `q'(0) = v0`.
pub fn response(a1: f64, a0: f64, x0: f64, v0: f64, drives: &[Drive], t: f64) -> (f64, f64) {
    let (l1, l2) = roots(a1, a0);
    let e12 = divided_difference(&[l1, l2], t);
    let e2 = l2.scale(t).exp();
    let mut x = (e2 - l2 * e12).scale(x0) + e12.scale(v0);
    let mut v = e12.scale(-a0 * x0) + (l1 * e12 + e2).scale(v0);
    let mut nodes = Vec::new();
    for d in drives {
        nodes.clear();
        nodes.extend([l1, l2]);
        nodes.extend(std::iter::repeat_n(d.s, d.k as usize + 1));
        let full = divided_difference(&nodes, t);
        nodes.pop();
        let rest = divided_difference(&nodes, t);
        let k_factorial: f64 = (1..=d.k).map(f64::from).product();
        let c = d.c.scale(k_factorial);
        x = x + c * full;
        v = v + c * (d.s * full + rest);
    }
    (x.re, v.re)
}

/// The divided difference of `z -> e^(z t)` at `nodes` (in any order, repeated or not).
pub fn divided_difference(nodes: &[C], t: f64) -> C {
    let n = nodes.len();
    if n == 0 {
        return C::new(0.0, 0.0);
    }
    // Clusters by single linkage: each node is labelled with the first node of its cluster.
    let mut label: Vec<usize> = (0..n).collect();
    let mut merged = true;
    while merged {
        merged = false;
        for i in 0..n {
            for j in i + 1..n {
                if label[i] != label[j] && (nodes[i] - nodes[j]).scale(t).abs() <= CLUSTER {
                    let (keep, drop) = (label[i].min(label[j]), label[i].max(label[j]));
                    for l in label.iter_mut().filter(|l| **l == drop) {
                        *l = keep;
                    }
                    merged = true;
                }
            }
        }
    }
    // The nodes cluster by cluster, so that a run of nodes that spans two clusters starts and
    // ends in different ones.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (label[i], i));
    let z: Vec<C> = order.iter().map(|&i| nodes[i]).collect();
    let label: Vec<usize> = order.iter().map(|&i| label[i]).collect();
    // table[i] holds E[z_i, ..., z_(i + len)] (in units of z t) after the pass for `len`.
    let mut table: Vec<C> = z.iter().map(|zi| zi.scale(t).exp()).collect();
    for len in 1..n {
        for i in 0..n - len {
            let j = i + len;
            table[i] = if label[i] == label[j] {
                taylor(&z[i..=j], t)
            } else {
                (table[i + 1] - table[i]) / (z[j] - z[i]).scale(t)
            };
        }
    }
    table[0].scale(t.powi(n as i32 - 1))
}

/// The divided difference of `w -> e^w` at the nodes `z_i t` of one cluster:
/// `e^c sum over p of h_p(u) / (p + m)!`, with `c` the mean node, `u_i = z_i t - c`, `m + 1`
/// nodes and `h_p` the complete homogeneous symmetric polynomial of degree `p`.
fn taylor(z: &[C], t: f64) -> C {
    let count = z.len();
    let m = count - 1;
    let mean = z
        .iter()
        .fold(C::new(0.0, 0.0), |a, &b| a + b)
        .scale(1.0 / count as f64);
    let u: Vec<C> = z.iter().map(|&zi| (zi - mean).scale(t)).collect();
    let radius = u.iter().map(|ui| ui.abs()).fold(0.0, f64::max);
    // |h_p(u)| / (p + m)! <= radius^p / (p! m!): stop once that is below the rounding error of
    // the sum, which is at least about e^(-radius) / m!.
    let stop = 1e-17 * (-radius).exp();
    let mut inverse_factorial: f64 = (1..=m).map(|i| 1.0 / i as f64).product();
    let mut h = vec![C::new(1.0, 0.0); count];
    let mut sum = C::new(inverse_factorial, 0.0);
    let mut bound = 1.0;
    for p in 1..200 {
        // h_p(u_0..u_j) = h_p(u_0..u_(j-1)) + u_j h_(p-1)(u_0..u_j).
        let mut previous = C::new(0.0, 0.0);
        for (hj, &uj) in h.iter_mut().zip(&u) {
            *hj = previous + uj * *hj;
            previous = *hj;
        }
        inverse_factorial /= (p + m) as f64;
        sum = sum + previous.scale(inverse_factorial);
        bound *= radius / p as f64;
        if bound <= stop {
            break;
        }
    }
    mean.scale(t).exp() * sum
}
