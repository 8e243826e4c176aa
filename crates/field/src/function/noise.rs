//! POV-Ray's solid noise (`f_noise3d`, the `bozo` and `bumps` patterns):
//! Skinner's lattice noise after Perlin, as POV-Ray 3.7 computes it, so
//! that a scene's noise is POV-Ray's noise. Each lattice corner hashes to
//! four numbers of POV-Ray's table (a constant and a gradient), the
//! corners' linear functions are blended by the S-curve 3s² − 2s³, and
//! the sum is moved into [0, 1] by the chosen generator's rule.
//!
//! The one formula runs on jets of `f64` (values and derivatives) and of
//! intervals (bounds and slope bounds over a box, exact within a lattice
//! cell); a box across cells is bounded by the range and by a Lipschitz
//! constant of the formula.

use super::num::{Jet, Scalar};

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

/// Which of POV-Ray's noise generators (`global_settings { noise_generator
/// n }`): 1 is the original, clamped at ±0.5 around 0.5; 2 (POV-Ray 3.7's
/// default) stretches its range to [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Generator {
    /// POV-Ray's first noise.
    Original,
    RangeCorrected,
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
        Generator::Original => sum.offset(shift),
        Generator::RangeCorrected => sum.offset(shift).scale(scale),
    };
    v.max(Jet::constant(0.0)).min(Jet::constant(1.0))
}
