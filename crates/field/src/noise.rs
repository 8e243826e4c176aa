//! POV-Ray's solid noise, so that a scene's noise is POV-Ray's noise: the
//! `Noise` of its patterns and of `f_noise3d`, the vector `DNoise` that
//! turbulence and bumps displace by, and the turbulence sums of both.
//!
//! Generators 1 and 2 are Skinner's lattice noise after Perlin
//! ("Hypertexture", SIGGRAPH 1989), as POV-Ray 3.7 computes it: each
//! lattice corner hashes to numbers of POV-Ray's table (a constant and a
//! gradient), the corners' linear functions are blended by the S-curve
//! 3s² − 2s³, and the sum is moved into [0, 1] by the generator's rule.
//! Generator 3 is Perlin's gradient noise on POV-Ray's own tables of 2048
//! unit gradients and a permutation, both drawn from its documented random
//! generator.
//!
//! [`noise`] runs on jets of `f64` (values and derivatives) and of
//! intervals (bounds and slope bounds over a box, exact within a lattice
//! cell); a box across cells is bounded by the range and by a Lipschitz
//! constant of the formula. [`value`], [`vector`] and [`Turbulence`] are
//! the plain forms the texture patterns use.

use crate::function::num::{Jet, Scalar};
use glam::DVec3;
use std::sync::OnceLock;

/// POV-Ray 3.7's `RTable` (texture.cpp): 267 numbers in [−1, 1], each
/// corner's four read from its hash on.
const RTABLE: [f64; 267] = [
    -1.0,
    0.604974,
    -0.937102,
    0.414115,
    0.576226,
    -0.0161593,
    0.432334,
    0.103685,
    0.590539,
    0.0286412,
    0.46981,
    -0.84622,
    -0.0734112,
    -0.304097,
    -0.40206,
    -0.210132,
    -0.919127,
    0.652033,
    -0.83151,
    -0.183948,
    -0.671107,
    0.852476,
    0.043595,
    -0.404532,
    0.75494,
    -0.335653,
    0.618433,
    0.605707,
    0.708583,
    -0.477195,
    0.899474,
    0.490623,
    0.221729,
    -0.400381,
    -0.853727,
    -0.932586,
    0.659113,
    0.961303,
    0.325948,
    -0.750851,
    0.842466,
    0.734401,
    -0.649866,
    0.394491,
    -0.466056,
    -0.434073,
    0.109026,
    0.0847028,
    -0.738857,
    0.241505,
    0.16228,
    -0.71426,
    -0.883665,
    -0.150408,
    -0.90396,
    -0.686549,
    -0.785214,
    0.488548,
    0.0246433,
    0.142473,
    -0.602136,
    0.375845,
    -0.00779736,
    0.498955,
    -0.268147,
    0.856382,
    -0.386007,
    -0.596094,
    -0.867735,
    -0.570977,
    -0.914366,
    0.28896,
    0.672206,
    -0.233783,
    0.94815,
    0.895262,
    0.343252,
    -0.173388,
    -0.767971,
    -0.314748,
    0.824308,
    -0.342092,
    0.721431,
    -0.24004,
    -0.63653,
    0.553277,
    0.376272,
    0.158984,
    -0.452659,
    0.396323,
    -0.420676,
    -0.454154,
    0.122179,
    0.295857,
    0.0664225,
    -0.202075,
    -0.724788,
    0.453513,
    0.224567,
    -0.908812,
    0.176349,
    -0.320516,
    -0.697139,
    0.742702,
    -0.900786,
    0.471489,
    -0.133532,
    0.119127,
    -0.889769,
    -0.23183,
    -0.669673,
    -0.046891,
    -0.803433,
    -0.966735,
    0.475578,
    -0.652644,
    0.0112459,
    -0.730007,
    0.128283,
    0.145647,
    -0.619318,
    0.272023,
    0.392966,
    0.646418,
    -0.0207675,
    -0.315908,
    0.480797,
    0.535668,
    -0.250172,
    -0.83093,
    -0.653773,
    -0.443809,
    0.119982,
    -0.897642,
    0.89453,
    0.165789,
    0.633875,
    -0.886839,
    0.930877,
    -0.537194,
    0.587732,
    0.722011,
    -0.209461,
    -0.0424659,
    -0.814267,
    -0.919432,
    0.280262,
    -0.66302,
    -0.558099,
    -0.537469,
    -0.598779,
    0.929656,
    -0.170794,
    -0.537163,
    0.312581,
    0.959442,
    0.722652,
    0.499931,
    0.175616,
    -0.534874,
    -0.685115,
    0.444999,
    0.17171,
    0.108202,
    -0.768704,
    -0.463828,
    0.254231,
    0.546014,
    0.869474,
    0.875212,
    -0.944427,
    0.130724,
    -0.110185,
    0.312184,
    -0.33138,
    -0.629206,
    0.0606546,
    0.722866,
    -0.0979477,
    0.821561,
    0.0931258,
    -0.972808,
    0.0318151,
    -0.867033,
    -0.387228,
    0.280995,
    -0.218189,
    -0.539178,
    -0.427359,
    -0.602075,
    0.311971,
    0.277974,
    0.773159,
    0.592493,
    -0.0331884,
    -0.630854,
    -0.269947,
    0.339132,
    0.581079,
    0.209461,
    -0.317433,
    -0.284993,
    0.181323,
    0.341634,
    0.804959,
    -0.229572,
    -0.758907,
    -0.336721,
    0.605463,
    -0.991272,
    -0.0188754,
    -0.300191,
    0.368307,
    -0.176135,
    -0.3832,
    -0.749569,
    0.62356,
    -0.573938,
    0.278309,
    -0.971313,
    0.839994,
    -0.830686,
    0.439078,
    0.66128,
    0.694514,
    0.0565042,
    0.54342,
    -0.438804,
    -0.0228428,
    -0.687068,
    0.857267,
    0.301991,
    -0.494255,
    -0.941039,
    0.775509,
    0.410575,
    -0.362081,
    -0.671534,
    -0.348379,
    0.932433,
    0.886442,
    0.868681,
    -0.225666,
    -0.062211,
    -0.0976425,
    -0.641444,
    -0.848112,
    0.724697,
    0.473503,
    0.998749,
    0.174701,
    0.559625,
    -0.029099,
    -0.337392,
    -0.958129,
    -0.659785,
    0.236042,
    -0.246937,
    0.659449,
    -0.027512,
    0.821897,
    -0.226215,
    0.0181735,
    0.500481,
    -0.420127,
    -0.427878,
    0.566186,
];

/// The lattice offset that keeps coordinates positive (POV-Ray's MINX).
const MIN_LATTICE: i64 = -10000;

/// POV-Ray's hash table: the numbers 0..4096 shuffled by its generator
/// (`next = next · 1812433253 + 12345` in 32 bits, 15 bits from bit 16
/// on), repeated once so that an index up to 8191 reads it.
static HASH: [u16; 8192] = hash_table();

const fn hash_table() -> [u16; 8192] {
    let mut h = [0u16; 8192];
    let mut i = 0;
    while i < 4096 {
        h[i] = i as u16;
        i += 1;
    }
    let mut next: i32 = 0;
    let mut i = 4096;
    while i > 0 {
        i -= 1;
        next = (next as i64 * 1812433253 + 12345) as i32;
        let j = ((next >> 16) & 0x7FFF) as usize % 4096;
        let t = h[i];
        h[i] = h[j];
        h[j] = t;
    }
    let mut i = 0;
    while i < 4096 {
        h[4096 + i] = h[i];
        i += 1;
    }
    h
}

/// POV-Ray's `Hash3d` of an integer cell: the hash table read three
/// times, with each coordinate's low 12 bits (two's complement, as C's
/// `& 0xfff` on an int). Its crackle and cells patterns pick their
/// random numbers by it.
pub fn hash3(a: i64, b: i64, c: i64) -> usize {
    let h = |k: usize| HASH[k] as usize;
    h(h(h((a & 0xFFF) as usize) ^ (b & 0xFFF) as usize) ^ (c & 0xFFF) as usize)
}

/// Which of POV-Ray's noise generators (`global_settings { noise_generator
/// n }`): 1 is the original, clamped at ±0.5 around 0.5; 2 (POV-Ray 3.7's
/// default) stretches its range to [0, 1]; 3 is Perlin's gradient noise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Generator {
    /// POV-Ray's first noise (`noise_generator 1`).
    Original,
    /// The original, its range stretched to [0, 1] (`noise_generator 2`).
    #[default]
    RangeCorrected,
    /// Perlin's gradient noise (`noise_generator 3`).
    Perlin,
}

impl Generator {
    /// The generator POV-Ray numbers `n` (1, 2 or 3).
    pub fn from_number(n: f64) -> Option<Generator> {
        match n {
            1.0 => Some(Generator::Original),
            2.0 => Some(Generator::RangeCorrected),
            3.0 => Some(Generator::Perlin),
            _ => None,
        }
    }
}

/// The lattice cell of a coordinate as POV-Ray finds it: truncation, with
/// negative values moved down by 1 − 10⁻¹⁰ first (so a value within 10⁻¹⁰
/// below an integer keeps the cell above).
fn lattice(x: f64) -> f64 {
    if x >= 0.0 {
        x.trunc()
    } else {
        (x - (1.0 - 1e-10)).trunc()
    }
}

/// A bound of the formula's partial derivatives (before the generator's
/// scale): the S-curve's slope is at most 3/2, a corner's linear function
/// at most 7/2 in size and 1 in slope, and the blend weights sum to 1, so
/// |∂n/∂x| ≤ 2 · 3/2 · 7/2 + 1.
const LIPSCHITZ: f64 = 11.5;

/// The noise at `p` (jets of x, y and z), in [0, 1].
pub fn noise<T: Scalar, const N: usize>(p: &[Jet<T, N>; 3], generator: Generator) -> Jet<T, N> {
    let p = *p;
    let (shift, scale) = match generator {
        Generator::Original => (0.5, 1.0),
        Generator::RangeCorrected => (1.05242, 0.48985582),
        Generator::Perlin => return perlin(&p),
    };
    if !p.iter().all(|c| c.v.steady(lattice)) {
        // Across lattice cells (or unbounded): the range, and the slope
        // bound.
        let l = LIPSCHITZ * scale;
        let slope = T::k(-l).hull(T::k(l));
        return Jet {
            v: T::k(0.0).hull(T::k(1.0)),
            d: std::array::from_fn(|i| p.iter().fold(T::k(0.0), |s, c| s.add(slope.mul(c.d[i])))),
        };
    }
    let cell = p.map(|c| lattice(c.v.sample()));
    if cell.iter().any(|t| !t.is_finite()) {
        // No cell holds an infinite or NaN coordinate: no value (outside).
        return Jet::constant(f64::NAN);
    }
    // Far out the lattice wraps (POV-Ray's int arithmetic, without its
    // overflow).
    let [ix, iy, iz] = cell.map(|t| ((t as i64).wrapping_sub(MIN_LATTICE) & 0xFFF) as usize);
    // Offsets from the near corners (x − ix) and the far ones (x − jx).
    let near: [Jet<T, N>; 3] = std::array::from_fn(|k| p[k].offset(-cell[k]));
    let far = near.map(|f| f.offset(-1.0));
    // s = f² (3 − 2f) and t = 1 − s, in POV-Ray's order of operations.
    let s = near.map(|f| f.square().mul(f.scale(-2.0).offset(3.0)));
    let t = s.map(|s| s.neg().offset(1.0));
    let hash2 = |a: usize, b: usize| HASH[HASH[a] as usize ^ b] as usize;
    let xy = [
        (hash2(ix, iy), t[0].mul(t[1]), near[0], near[1]),
        (hash2(ix + 1, iy), s[0].mul(t[1]), far[0], near[1]),
        (hash2(ix, iy + 1), t[0].mul(s[1]), near[0], far[1]),
        (hash2(ix + 1, iy + 1), s[0].mul(s[1]), far[0], far[1]),
    ];
    let mut sum: Option<Jet<T, N>> = None;
    for (dz, wz, z) in [(0, t[2], near[2]), (1, s[2], far[2])] {
        for &(h, wxy, x, y) in &xy {
            let m = (HASH[h ^ (iz + dz)] & 0xFF) as usize;
            let r = &RTABLE[m..m + 4];
            let linear = x
                .scale(r[1])
                .offset(r[0] * 0.5)
                .add(y.scale(r[2]))
                .add(z.scale(r[3]));
            let term = wxy.mul(wz).mul(linear);
            sum = Some(match sum {
                None => term,
                Some(s) => s.add(term),
            });
        }
    }
    let sum = sum.expect("eight corners");
    let v = match generator {
        Generator::RangeCorrected => sum.offset(shift).scale(scale),
        _ => sum.offset(shift),
    };
    v.max(Jet::constant(0.0)).min(Jet::constant(1.0))
}

/// Perlin's tables as POV-Ray draws them: entries 2048 and on repeat the
/// first ones, so that `perm[perm[x] + y] + z` needs no wrapping.
struct PerlinTables {
    perm: Vec<usize>,
    gradients: Vec<[f64; 3]>,
}

/// POV-Ray's count of Perlin gradients (a power of two).
const PERLIN_ENTRIES: usize = 2048;

/// POV-Ray adds 10000000.023157213 to each coordinate before its lattice
/// cell is taken, which rounds the coordinate to 2·10⁻⁹ and makes the
/// noise a staircase at that scale. Adding the integer part to the cell
/// and only the fraction to the coordinate gives the same lattice and
/// the same noise, smooth (within 10⁻⁸ of POV-Ray's values).
const ROLLOVER_CELLS: i64 = 10_000_000;
const ROLLOVER_FRACTION: f64 = 10000000.023157213 - 10_000_000.0;

fn perlin_tables() -> &'static PerlinTables {
    static TABLES: OnceLock<PerlinTables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let n = PERLIN_ENTRIES;
        let mut next: i32 = 1;
        let mut draw = || {
            next = (next as i64 * 1812433253 + 12345) as i32;
            ((next >> 16) & 0x7FFF) as usize
        };
        // Unit gradients: points of the cube [-1, 1)³ on a 1/2048 grid,
        // kept if inside the unit ball (and not near its centre).
        let mut gradients = vec![[0.0; 3]; 2 * (n + 1)];
        for g in gradients.iter_mut().take(n) {
            loop {
                let v: [f64; 3] =
                    std::array::from_fn(|_| ((draw() % (n << 1)) as f64 - n as f64) / n as f64);
                let s = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                if (1.0e-5..=1.0).contains(&s) {
                    let l = s.sqrt();
                    *g = v.map(|c| c / l);
                    break;
                }
            }
        }
        // The permutation: every second entry swapped with a drawn one,
        // from entry 2048 (still 0) down.
        let mut perm = vec![0usize; 2 * (n + 1)];
        for (i, p) in perm.iter_mut().enumerate().take(n) {
            *p = i;
        }
        let mut i = n;
        while i > 0 {
            let k = perm[i];
            let j = draw() % n;
            perm[i] = perm[j];
            perm[j] = k;
            i -= 2;
        }
        for i in 0..n + 2 {
            perm[n + i] = perm[i];
            gradients[n + i] = gradients[i];
        }
        PerlinTables { perm, gradients }
    })
}

/// A bound of Perlin noise's partial derivatives, after POV-Ray's scale
/// of 0.795: three blends, each with slope at most 3/2 over a difference
/// of two gradient terms (each at most √3), plus a unit gradient.
const PERLIN_LIPSCHITZ: f64 = (3.0 * 1.5 * 2.0 * 1.7320508075688772 + 1.0) * 0.795;

/// Generator 3: Perlin's noise, 0.5 (1.59 n + 0.985) clamped to [0, 1].
fn perlin<T: Scalar, const N: usize>(p: &[Jet<T, N>; 3]) -> Jet<T, N> {
    let shifted = p.map(|c| c.offset(ROLLOVER_FRACTION));
    if !shifted.iter().all(|c| c.v.steady(f64::floor)) {
        let l = PERLIN_LIPSCHITZ;
        let slope = T::k(-l).hull(T::k(l));
        return Jet {
            v: T::k(0.0).hull(T::k(1.0)),
            d: std::array::from_fn(|i| p.iter().fold(T::k(0.0), |s, c| s.add(slope.mul(c.d[i])))),
        };
    }
    let cell = shifted.map(|c| c.v.sample().floor());
    if cell.iter().any(|t| !t.is_finite()) {
        return Jet::constant(f64::NAN);
    }
    let t = perlin_tables();
    let mask = PERLIN_ENTRIES - 1;
    let b0 = cell.map(|c| ((c as i64).wrapping_add(ROLLOVER_CELLS) as usize) & mask);
    let b1 = b0.map(|b| (b + 1) & mask);
    let r0: [Jet<T, N>; 3] = std::array::from_fn(|k| shifted[k].offset(-cell[k]));
    let r1 = r0.map(|r| r.offset(-1.0));
    let s = r0.map(|r| r.square().mul(r.scale(-2.0).offset(3.0)));
    let (i, j) = (t.perm[b0[0]], t.perm[b1[0]]);
    let b00 = t.perm[i + b0[1]];
    let b10 = t.perm[j + b0[1]];
    let b01 = t.perm[i + b1[1]];
    let b11 = t.perm[j + b1[1]];
    let at = |g: usize, x: Jet<T, N>, y: Jet<T, N>, z: Jet<T, N>| {
        let g = t.gradients[g];
        x.scale(g[0]).add(y.scale(g[1])).add(z.scale(g[2]))
    };
    let lerp = |w: Jet<T, N>, a: Jet<T, N>, b: Jet<T, N>| a.add(w.mul(b.sub(a)));
    let layer = |bz: usize, rz: Jet<T, N>| {
        let a = lerp(
            s[0],
            at(b00 + bz, r0[0], r0[1], rz),
            at(b10 + bz, r1[0], r0[1], rz),
        );
        let b = lerp(
            s[0],
            at(b01 + bz, r0[0], r1[1], rz),
            at(b11 + bz, r1[0], r1[1], rz),
        );
        lerp(s[1], a, b)
    };
    let c = layer(b0[2], r0[2]);
    let d = layer(b1[2], r1[2]);
    let n = lerp(s[2], c, d);
    n.scale(1.59)
        .offset(0.985)
        .scale(0.5)
        .max(Jet::constant(0.0))
        .min(Jet::constant(1.0))
}

/// POV-Ray's `Noise` at `p`, in [0, 1].
pub fn value(p: DVec3, generator: Generator) -> f64 {
    let jet = |v: f64| Jet::<f64, 0> { v, d: [] };
    noise(&[jet(p.x), jet(p.y), jet(p.z)], generator).v
}

/// POV-Ray's `DNoise` at `p`: three lattice noises with no offset or
/// clamp, each component in about [−1, 1]. Turbulence and the `bumps`
/// normal displace by it. POV-Ray has it for the original lattice only,
/// whichever generator a scene names.
pub fn vector(p: DVec3) -> DVec3 {
    let c = [p.x, p.y, p.z];
    let cell = c.map(lattice);
    if cell.iter().any(|t| !t.is_finite()) {
        return DVec3::ZERO;
    }
    let [ix, iy, iz] = cell.map(|t| ((t as i64).wrapping_sub(MIN_LATTICE) & 0xFFF) as usize);
    let near: [f64; 3] = std::array::from_fn(|k| c[k] - cell[k]);
    let far = near.map(|f| f - 1.0);
    let s = near.map(|f| f * f * (3.0 - 2.0 * f));
    let t = s.map(|s| 1.0 - s);
    let hash2 = |a: usize, b: usize| HASH[HASH[a] as usize ^ b] as usize;
    let (ixiy, jxiy, ixjy, jxjy) = (
        hash2(ix, iy),
        hash2(ix + 1, iy),
        hash2(ix, iy + 1),
        hash2(ix + 1, iy + 1),
    );
    // POV-Ray's order of the corners (the sums round in that order).
    let corners = [
        (ixiy, 0, t[0] * t[1] * t[2], near[0], near[1], near[2]),
        (jxiy, 0, s[0] * t[1] * t[2], far[0], near[1], near[2]),
        (jxjy, 0, s[0] * s[1] * t[2], far[0], far[1], near[2]),
        (ixjy, 0, t[0] * s[1] * t[2], near[0], far[1], near[2]),
        (ixjy, 1, t[0] * s[1] * s[2], near[0], far[1], far[2]),
        (jxjy, 1, s[0] * s[1] * s[2], far[0], far[1], far[2]),
        (jxiy, 1, s[0] * t[1] * s[2], far[0], near[1], far[2]),
        (ixiy, 1, t[0] * t[1] * s[2], near[0], near[1], far[2]),
    ];
    let mut out = [0.0; 3];
    for (h, dz, w, x, y, z) in corners {
        let m = (HASH[h ^ (iz + dz)] & 0xFF) as usize;
        for (k, o) in out.iter_mut().enumerate() {
            let r = &RTABLE[m + 4 * k..m + 4 * k + 4];
            *o += w * (r[0] * 0.5 + r[1] * x + r[2] * y + r[3] * z);
        }
    }
    DVec3::from_array(out)
}

/// POV-Ray's fractal sum of noise: `octaves` layers, each `lambda` times
/// finer and `omega` times weaker than the one before.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Turbulence {
    /// Layers of noise (≥ 1).
    pub octaves: u32,
    /// Each layer's weight against the one before.
    pub omega: f64,
    /// Each layer's frequency against the one before.
    pub lambda: f64,
}

impl Default for Turbulence {
    /// POV-Ray's defaults: 6 octaves, omega 0.5, lambda 2.
    fn default() -> Self {
        Turbulence {
            octaves: 6,
            omega: 0.5,
            lambda: 2.0,
        }
    }
}

impl Turbulence {
    /// The layers' scales and weights, finest last.
    fn layers(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (mut l, mut o) = (1.0, 1.0);
        (1..=self.octaves.max(1)).map(move |i| {
            let layer = (l, o);
            if i == 1 {
                (l, o) = (self.lambda, self.omega);
            } else if i < self.octaves {
                l *= self.lambda;
                o *= self.omega;
            }
            layer
        })
    }

    /// POV-Ray's `Turbulence`: the weighted sum of noise. Past generator
    /// 1, each layer is 2n − 0.5, the first clamped to [0, 1].
    pub fn scalar(&self, p: DVec3, generator: Generator) -> f64 {
        let mut sum = 0.0;
        for (i, (l, o)) in self.layers().enumerate() {
            let q = if i == 0 { p } else { p * l };
            let n = value(q, generator);
            sum += match (generator, i) {
                (Generator::Original, 0) => n,
                (Generator::Original, _) => o * n,
                (_, 0) => (2.0 * n - 0.5).clamp(0.0, 1.0),
                _ => o * (2.0 * n - 0.5),
            };
        }
        sum
    }

    /// POV-Ray's `DTurbulence`: the weighted sum of [`vector`].
    pub fn vector(&self, p: DVec3) -> DVec3 {
        let mut sum = DVec3::ZERO;
        for (i, (l, o)) in self.layers().enumerate() {
            sum += if i == 0 { vector(p) } else { o * vector(p * l) };
        }
        sum
    }
}
