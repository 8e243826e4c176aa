//! POV-Ray's cell patterns. `crackle` is the Voronoi pattern of one
//! random nucleus per unit cube (Worley, "A cellular texture basis
//! function", SIGGRAPH 1996): a weighted sum of the distances to the
//! three nearest nuclei, or, `solid`, the noise at the nearest one.
//! `cells` is one random number per unit cube.
//!
//! Both draw on POV-Ray's table of 32768 uniform numbers, the first
//! outputs of the Mersenne Twister MT19937 (Matsumoto & Nishimura 1998)
//! from its default seed 5489, each divided by 2³², and index it by the
//! cube's `Hash3d` ([`noise::hash3`]), so that a scene's cracks fall
//! where POV-Ray's do.

use blobtree_field::noise::{self, Generator};
use glam::DVec3;
use std::cell::RefCell;
use std::sync::OnceLock;

/// POV-Ray's EPSILON, by which it moves a point before taking its cube.
const EPSILON: f64 = 1e-10;

/// How many numbers POV-Ray's pattern table holds.
const RANDS: usize = 32768;

/// The crackle pattern's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Crackle {
    /// The weights of the distances to the nearest, second and third
    /// nearest nuclei (POV-Ray's default ⟨−1, 1, 0⟩: the gap between the
    /// two nearest, 0 on the cell walls).
    pub form: DVec3,
    /// The exponent of the Minkowski distance (default 2, Euclidean).
    pub metric: f64,
    /// Added to every distance (in the metric's power).
    pub offset: f64,
    /// The noise at the nearest nucleus instead: one value per cell.
    pub solid: bool,
}

impl Default for Crackle {
    fn default() -> Crackle {
        Crackle {
            form: DVec3::new(-1.0, 1.0, 0.0),
            metric: 2.0,
            offset: 0.0,
            solid: false,
        }
    }
}

/// The cubes whose nucleus may be nearest to a point of the middle cube,
/// or second or third nearest: those within one step on two axes and two
/// on the third (a nucleus two cubes away on two axes is farther than
/// some three nearer ones). x outermost, in POV-Ray's order.
fn neighbours() -> &'static [[i64; 3]; 81] {
    static TABLE: OnceLock<[[i64; 3]; 81]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [[0; 3]; 81];
        let mut k = 0;
        for x in -2..=2i64 {
            for y in -2..=2i64 {
                for z in -2..=2i64 {
                    if [x, y, z].iter().filter(|c| c.abs() == 2).count() <= 1 {
                        t[k] = [x, y, z];
                        k += 1;
                    }
                }
            }
        }
        t
    })
}

/// POV-Ray's pattern table (see the module's comment).
fn rands() -> &'static [f64] {
    static TABLE: OnceLock<Vec<f64>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut mt = Mt19937::new(5489);
        (0..RANDS)
            .map(|_| mt.next() as f64 / 4294967296.0)
            .collect()
    })
}

/// The Mersenne Twister MT19937, 32-bit.
struct Mt19937 {
    state: [u32; 624],
    index: usize,
}

impl Mt19937 {
    fn new(seed: u32) -> Mt19937 {
        let mut state = [0u32; 624];
        state[0] = seed;
        for i in 1..624 {
            let prev = state[i - 1];
            state[i] = 1812433253u32
                .wrapping_mul(prev ^ (prev >> 30))
                .wrapping_add(i as u32);
        }
        Mt19937 { state, index: 624 }
    }

    fn next(&mut self) -> u32 {
        if self.index >= 624 {
            for i in 0..624 {
                let y = (self.state[i] & 0x8000_0000) | (self.state[(i + 1) % 624] & 0x7FFF_FFFF);
                let mut v = self.state[(i + 397) % 624] ^ (y >> 1);
                if y & 1 != 0 {
                    v ^= 0x9908_B0DF;
                }
                self.state[i] = v;
            }
            self.index = 0;
        }
        let mut y = self.state[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9D2C_5680;
        y ^= (y << 15) & 0xEFC6_0000;
        y ^ (y >> 18)
    }
}

/// The nucleus of cube `c`: POV-Ray's `IntPickInCube`.
fn nucleus(c: [i64; 3]) -> DVec3 {
    let r = rands();
    let seed = noise::hash3(c[0], c[1], c[2]);
    DVec3::new(
        c[0] as f64 + r[seed],
        c[1] as f64 + r[seed + 1],
        c[2] as f64 + r[seed + 2],
    )
}

/// The 81 nuclei around cube `c`, in [`neighbours`]' order; the last
/// cube's are kept per thread, as neighbouring pixels share cubes.
fn with_nuclei<R>(c: [i64; 3], f: impl FnOnce(&[DVec3; 81]) -> R) -> R {
    thread_local! {
        static LAST: RefCell<Option<([i64; 3], [DVec3; 81])>> = const { RefCell::new(None) };
    }
    LAST.with(|last| {
        let mut last = last.borrow_mut();
        match &*last {
            Some((k, n)) if *k == c => f(n),
            _ => {
                let n = neighbours().map(|d| nucleus([c[0] + d[0], c[1] + d[1], c[2] + d[2]]));
                let r = f(&n);
                *last = Some((c, n));
                r
            }
        }
    })
}

impl Crackle {
    /// The value at pattern-space point `q`, in [0, 1].
    pub fn value(&self, q: DVec3, generator: Generator) -> f64 {
        let cube = (q - EPSILON).floor();
        let c = [cube.x as i64, cube.y as i64, cube.z as i64];
        let m = self.metric;
        let power = |d: DVec3| {
            let d = d.abs();
            if m == 2.0 {
                d.length_squared()
            } else if m == 1.0 {
                d.x + d.y + d.z
            } else {
                d.x.powf(m) + d.y.powf(m) + d.z.powf(m)
            }
        };
        let (near, nearest) = with_nuclei(c, |nuclei| {
            // The three least, and the nucleus of the least.
            let mut d = [f64::INFINITY; 3];
            let mut nearest = nuclei[0];
            for &p in nuclei {
                let s = power(p - q);
                if s < d[0] {
                    d = [s, d[0], d[1]];
                    nearest = p;
                } else if s < d[1] {
                    d = [d[0], s, d[1]];
                } else if s < d[2] {
                    d[2] = s;
                }
            }
            (d, nearest)
        });
        if self.solid {
            return noise::value(nearest, generator).clamp(0.0, 1.0);
        }
        let shift = if self.offset == 0.0 {
            0.0
        } else if m == 2.0 {
            self.offset * self.offset
        } else if m == 1.0 {
            self.offset
        } else {
            self.offset.powf(m)
        };
        let root = |s: f64| {
            let s = s + shift;
            if m == 2.0 {
                s.sqrt()
            } else if m == 1.0 {
                s
            } else {
                s.powf(1.0 / m)
            }
        };
        let f = self.form;
        (f.x * root(near[0]) + f.y * root(near[1]) + f.z * root(near[2])).clamp(0.0, 1.0)
    }
}

/// POV-Ray's `cells`: the table's number for the unit cube that holds
/// `q`.
pub fn cells(q: DVec3) -> f64 {
    let c = (q + EPSILON).floor();
    rands()[noise::hash3(c.x as i64, c.y as i64, c.z as i64)].min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_twister_gives_its_published_outputs() {
        // The reference implementation's first outputs from seed 5489.
        let mut mt = Mt19937::new(5489);
        assert_eq!(mt.next(), 3499211612);
        assert_eq!(mt.next(), 581869302);
        assert_eq!(mt.next(), 3890346734);
        // std::mt19937's 10000th output from the default seed (C++11).
        let mut mt = Mt19937::new(5489);
        let v = (0..10000).map(|_| mt.next()).last();
        assert_eq!(v, Some(4123659995));
    }

    #[test]
    fn the_neighbours_are_the_cubes_within_a_knights_move() {
        let n = neighbours();
        assert_eq!(n.len(), 81);
        assert_eq!(n[0], [-2, -1, -1]);
        assert!(n.contains(&[0, 0, 0]) && n.contains(&[2, 1, -1]));
        assert!(!n.contains(&[2, 2, 0]));
    }

    #[test]
    fn crackle_is_the_gap_to_the_second_nucleus() {
        // Checked against a brute force over a wider block of cubes: the
        // 81 cubes hold the three nearest nuclei.
        let k = Crackle::default();
        for i in 0..200 {
            let t = i as f64;
            let q = DVec3::new(
                (t * 0.37).sin() * 7.3,
                (t * 0.71).cos() * 5.1,
                t * 0.093 - 9.0,
            );
            let c = (q - EPSILON).floor();
            let mut d: Vec<f64> = Vec::new();
            for x in -3..=3 {
                for y in -3..=3 {
                    for z in -3..=3 {
                        let cube = [c.x as i64 + x, c.y as i64 + y, c.z as i64 + z];
                        d.push((nucleus(cube) - q).length());
                    }
                }
            }
            d.sort_by(f64::total_cmp);
            let want = (d[1] - d[0]).clamp(0.0, 1.0);
            assert!(
                (k.value(q, Generator::default()) - want).abs() < 1e-12,
                "{q}"
            );
        }
    }

    #[test]
    fn cells_are_constant_in_a_cube_and_differ_between_cubes() {
        let a = cells(DVec3::new(0.2, 0.3, 0.4));
        assert_eq!(a, cells(DVec3::new(0.9, 0.1, 0.7)));
        let b = cells(DVec3::new(1.2, 0.3, 0.4));
        assert!(a != b && (0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
    }
}
