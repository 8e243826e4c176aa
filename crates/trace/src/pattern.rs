//! POV-Ray's patterns: a number at each point of space, which a pigment
//! maps to colours and a normal turns into bumps.
//!
//! Each is computed as POV-Ray 3.7 computes it (its documentation, and
//! its printed values: data/reference/pattern_values.txt), on the noise of
//! [`blobtree_field::noise`], so that a scene's marble is POV-Ray's
//! marble. The value here is the raw one; the pigment applies frequency,
//! phase and the wave ([`crate::Pigment`]).

use blobtree_field::noise::{self, Generator, Turbulence};
use glam::{DAffine3, DVec3};
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

use crate::warp::{PatternWarp, TurbulenceWarp};

/// How a pattern's value in [0, 1) is shaped before the colour map.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Wave {
    /// The value as it is.
    Ramp,
    /// Up and back down.
    Triangle,
    /// `(1 + sin 2πv) / 2`.
    Sine,
    /// `|sin πv|`.
    Scallop,
    /// `3v² − 2v³`.
    Cubic,
    /// `v^e`.
    Poly(f64),
}

/// A pattern.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Pattern {
    /// Unit cubes of alternating colours: map entries 0 and 1.
    Checker,
    /// Stripes across `direction` (a unit vector), one per unit.
    Gradient {
        /// The direction the value grows in.
        direction: DVec3,
    },
    /// Concentric spheres about the origin, one per unit.
    Onion,
    /// Concentric cylinders about the z axis, one per unit; the pattern's
    /// turbulence ripples them.
    Wood,
    /// Bands along x, moved along x by the pattern's turbulence.
    Marble,
    /// Regular spots: `((sin x + sin y + sin z) / 3)²`.
    Leopard,
    /// A user's function of the point (a function leaf's language); like
    /// POV-Ray's `function` pattern, its value wraps into [0, 1).
    Function(blobtree_field::Function),
    /// The noise itself: POV-Ray's `bozo`, `spotted` and `bumps`.
    Noise,
    /// Bands along z disturbed by the pattern's turbulence sum, scaled by
    /// `turbulence` (`agate_turb`).
    Agate {
        /// The weight of the turbulence sum (POV-Ray's default 1).
        turbulence: f64,
    },
    /// The noise cubed.
    Dents,
    /// Six octaves of |noise| (1/f), for stone.
    Granite,
    /// Ten octaves of noise.
    Wrinkles,
    /// Concentric waves from POV-Ray's ten wave sources.
    Ripples,
    /// Waves of ten frequencies from POV-Ray's ten wave sources.
    Waves,
    /// A spiral about the z axis with `arms` arms.
    Spiral1 {
        /// How many arms.
        arms: f64,
    },
    /// Two spirals about the z axis, crossing.
    Spiral2 {
        /// How many arms.
        arms: f64,
    },
    /// The angle about the y axis, one turn per unit.
    Radial,
    /// Cushions in unit cubes, shaped by two control values.
    Quilted {
        /// The curve's first control value (POV-Ray's default 1).
        control0: f64,
        /// The curve's second control value (POV-Ray's default 1).
        control1: f64,
    },
    /// Hexagons in the xz plane: map entries 0, 1 and 2.
    Hexagon,
    /// POV-Ray's `crackle`: the Voronoi cells of a random nucleus per
    /// unit cube.
    Crackle(crate::Crackle),
    /// POV-Ray's `cells`: a random value per unit cube.
    Cells,
    /// Bricks (entry 1) in mortar (entry 0).
    Brick {
        /// A brick's size (POV-Ray's default ⟨8, 3, 4.5⟩).
        size: DVec3,
        /// The mortar's thickness (POV-Ray's default 0.5).
        mortar: f64,
    },
    /// 1 on the y axis, falling to 0 at distance 1.
    Cylindrical,
    /// 1 at the origin, falling to 0 at distance 1.
    Spherical,
    /// 1 at the origin, falling to 0 on the cube's faces at ±1.
    Boxed,
    /// 1 on the xz plane, falling to 0 at distance 1.
    Planar,
    /// A channel of a pigment's colour there: POV-Ray's `pigment_pattern`
    /// (its grey), and a function pattern that reads a pigment function
    /// (`function { F(x, y, z).gray }`). Clamped to [0, 1].
    Pigment {
        /// The pigment, placed in this pattern's space.
        pigment: Box<crate::Pigment>,
        /// Which channel.
        channel: Channel,
    },
    /// POV-Ray's `slope`: how the surface faces `direction`, 0.5 +
    /// asin(n · direction) / π (1 facing it, 0.5 across, 0 away), mixed
    /// with the height along `altitude`; each optionally stretched from
    /// its [lo, hi] to [0, 1]. Without a surface normal it is 0, as in
    /// POV-Ray.
    Slope {
        /// The unit direction the slope is measured against.
        direction: DVec3,
        /// The slope's [lo, hi], stretched to [0, 1] where lo < hi.
        slope_range: (f64, f64),
        /// The unit direction heights are measured along (zero: none).
        altitude: DVec3,
        /// The height's [lo, hi], stretched to [0, 1] where lo < hi.
        altitude_range: (f64, f64),
        /// The slope's share, |direction| / (|direction| + |altitude|)
        /// of the vectors as written; the height has the rest.
        weight: f64,
    },
}

/// A channel of a colour with filter and transmit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Channel {
    /// Red.
    Red,
    /// Green.
    Green,
    /// Blue.
    Blue,
    /// Filter.
    Filter,
    /// Transmit.
    Transmit,
    /// POV-Ray's grey: 0.297 r + 0.589 g + 0.114 b.
    Gray,
}

impl Channel {
    /// The channel of `c`.
    pub fn of(self, c: &crate::Rgbft) -> f64 {
        match self {
            Channel::Red => c.colour.x,
            Channel::Green => c.colour.y,
            Channel::Blue => c.colour.z,
            Channel::Filter => c.filter,
            Channel::Transmit => c.transmit,
            Channel::Gray => 0.297 * c.colour.x + 0.589 * c.colour.y + 0.114 * c.colour.z,
        }
    }
}

/// What a pattern reads besides the point.
#[derive(Clone, Copy, Debug)]
pub struct PatternContext<'a> {
    /// The pattern's own turbulence (`turbulence` in the pigment).
    pub turbulence: Option<&'a TurbulenceWarp>,
    /// The noise generator.
    pub generator: Generator,
    /// The pigment's frequency and phase, which ripples and waves read.
    pub frequency: f64,
    /// See `frequency`.
    pub phase: f64,
    /// The surface normal in the pattern's space, where the pattern is
    /// read on a surface (the slope pattern reads it).
    pub normal: Option<DVec3>,
}

/// A pattern where it lies, as POV-Ray's pigments and normals both hold
/// one: its transform and warps, its own turbulence, its noise generator,
/// and the frequency, phase and wave that shape its value.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Placed {
    /// The pattern.
    pub pattern: Pattern,
    /// World space to the pattern's space.
    pub to_pattern: DAffine3,
    /// Warps after `to_pattern`, in order (POV-Ray's `warp { }` blocks and
    /// the transforms between them).
    #[cfg_attr(feature = "serde", serde(default))]
    pub warps: Vec<PatternWarp>,
    /// The pattern's own turbulence, applied last: it moves the point,
    /// except for marble and wood, which read it (and agate its octaves).
    #[cfg_attr(feature = "serde", serde(default))]
    pub turbulence: Option<TurbulenceWarp>,
    /// The noise generator of noise patterns.
    #[cfg_attr(feature = "serde", serde(default))]
    pub generator: Generator,
    /// Repeats per unit of the value (0 leaves it as it is).
    pub frequency: f64,
    /// Offset of the value, in repeats.
    pub phase: f64,
    /// The wave.
    pub wave: Wave,
}

/// POV-Ray clamps warped points to ±10¹⁷.
const COORDINATE_LIMIT: f64 = 1e17;

impl Placed {
    /// `pattern` at the origin, unwarped, frequency 1, its default wave.
    pub fn new(pattern: Pattern) -> Placed {
        Placed {
            wave: pattern.default_wave(),
            pattern,
            to_pattern: DAffine3::IDENTITY,
            warps: Vec::new(),
            turbulence: None,
            generator: Generator::default(),
            frequency: 1.0,
            phase: 0.0,
        }
    }

    /// World point `p` in the pattern's space: after the transform, the
    /// warps and the turbulence.
    pub fn warp(&self, p: DVec3) -> DVec3 {
        let mut q = self.to_pattern.transform_point3(p);
        for w in &self.warps {
            q = w.apply(q);
        }
        if let Some(t) = &self.turbulence {
            if !self.pattern.reads_turbulence() {
                q = t.apply(q);
            }
        }
        q.clamp(
            DVec3::splat(-COORDINATE_LIMIT),
            DVec3::splat(COORDINATE_LIMIT),
        )
    }

    /// The context the pattern reads.
    pub(crate) fn context(&self) -> PatternContext<'_> {
        PatternContext {
            turbulence: self.turbulence.as_ref(),
            generator: self.generator,
            frequency: self.frequency,
            phase: self.phase,
            normal: None,
        }
    }

    /// The value at pattern-space point `q` (already warped): after
    /// frequency, phase and wave; a discrete pattern's index as it is.
    pub fn value_in_pattern_space(&self, q: DVec3) -> f64 {
        let v = self.pattern.value(q, &self.context());
        if self.pattern.is_discrete() {
            v
        } else {
            self.shape(v)
        }
    }

    /// The value at world point `p`.
    pub fn value_at(&self, p: DVec3) -> f64 {
        self.value_in_pattern_space(self.warp(p))
    }

    /// The value at world point `p` of a surface whose outward normal
    /// there is `n` (the slope pattern reads it; the rest ignore it).
    pub fn value_on(&self, p: DVec3, n: DVec3) -> f64 {
        if !matches!(self.pattern, Pattern::Slope { .. }) {
            return self.value_at(p);
        }
        let mut cx = self.context();
        cx.normal = Some(self.normal_to_pattern(n));
        self.shape(self.pattern.value(self.warp(p), &cx))
    }

    /// The value after frequency, phase and wave, as POV-Ray shapes it.
    fn shape(&self, v: f64) -> f64 {
        let mut v = v;
        if self.frequency != 0.0 {
            v = (v * self.frequency + self.phase) % 1.00001;
        }
        if v < 0.0 {
            v -= v.floor();
        }
        match self.wave {
            Wave::Ramp => v,
            Wave::Triangle => triangle(v),
            Wave::Sine => (1.0 + cycloidal(v)) * 0.5,
            Wave::Scallop => cycloidal(v * 0.5).abs(),
            Wave::Cubic => v * v * (3.0 - 2.0 * v),
            Wave::Poly(e) => v.powf(e),
        }
    }

    /// The linear maps a normal goes through into the pattern's space:
    /// the transform's and those of the transform warps (turbulence
    /// leaves normals alone, as POV-Ray's does).
    fn linear_maps(&self) -> impl Iterator<Item = glam::DMat3> + '_ {
        std::iter::once(self.to_pattern.matrix3).chain(self.warps.iter().filter_map(|w| match w {
            PatternWarp::Transform(m) => Some(m.matrix3),
            _ => None,
        }))
    }

    /// A world normal in the pattern's space, unit length.
    pub fn normal_to_pattern(&self, n: DVec3) -> DVec3 {
        let mut n = n.normalize_or_zero();
        for m in self.linear_maps() {
            n = m.inverse().transpose() * n;
        }
        n.normalize_or_zero()
    }

    /// A pattern-space normal back in world space, unit length.
    pub fn normal_to_world(&self, n: DVec3) -> DVec3 {
        let maps: Vec<glam::DMat3> = self.linear_maps().collect();
        let mut n = n;
        for m in maps.iter().rev() {
            n = m.transpose() * n;
        }
        n.normalize_or_zero()
    }
}

/// POV-Ray's EPSILON.
const EPSILON: f64 = 1e-10;

impl Pattern {
    /// Whether the value is an index into the map (checker, hexagon,
    /// brick) rather than a number in [0, 1].
    pub fn is_discrete(&self) -> bool {
        matches!(
            self,
            Pattern::Checker | Pattern::Hexagon | Pattern::Brick { .. }
        )
    }

    /// Whether the pattern reads its turbulence itself (marble, wood)
    /// instead of moving the point by it.
    pub fn reads_turbulence(&self) -> bool {
        matches!(self, Pattern::Marble | Pattern::Wood)
    }

    /// POV-Ray's default wave for the pattern: triangle for wood, marble
    /// and the spirals, ramp for the rest.
    pub fn default_wave(&self) -> Wave {
        match self {
            Pattern::Wood | Pattern::Marble | Pattern::Spiral1 { .. } | Pattern::Spiral2 { .. } => {
                crate::Wave::Triangle
            }
            _ => Wave::Ramp,
        }
    }

    /// The raw value at pattern-space point `q`.
    pub fn value(&self, q: DVec3, cx: &PatternContext) -> f64 {
        let g = cx.generator;
        let n = |p: DVec3| noise::value(p, g);
        match self {
            Pattern::Checker => {
                // POV-Ray nudges the cell edges so that faces on integer
                // planes take one colour; the nudge is wider here, for the
                // tracer's hit points.
                let e = 1e-6;
                let s = (q.x + e).floor() + (q.y + e).floor() + (q.z + e).floor();
                if s.rem_euclid(2.0) >= 1.0 {
                    1.0
                } else {
                    0.0
                }
            }
            Pattern::Gradient { direction } => {
                let r = q.dot(*direction);
                if r > 1.0 {
                    r % 1.0
                } else {
                    r
                }
            }
            Pattern::Onion => q.length() % 1.0,
            Pattern::Wood => {
                let mut p = DVec3::new(q.x, q.y, 0.0);
                if let Some(t) = cx.turbulence {
                    let d = t.sum.vector(q);
                    p.x += cycloidal((q.x + d.x) * t.amount.x);
                    p.y += cycloidal((q.y + d.y) * t.amount.y);
                }
                p.length()
            }
            Pattern::Marble => {
                q.x + cx
                    .turbulence
                    .map_or(0.0, |t| t.amount.x * t.sum.scalar(q, g))
            }
            Pattern::Leopard => {
                let s = (q.x.sin() + q.y.sin() + q.z.sin()) / 3.0;
                s * s
            }
            Pattern::Function(f) => match f.compile() {
                Ok(t) => {
                    let v = t.value(q);
                    if v.is_finite() {
                        v - v.floor()
                    } else {
                        0.0
                    }
                }
                // Checked where the pigment was made: unreachable there.
                Err(_) => 0.0,
            },
            Pattern::Noise => n(q),
            Pattern::Agate { turbulence } => {
                let t = cx.turbulence.map_or_else(Turbulence::default, |t| t.sum);
                let turb = turbulence * t.scalar(q, g);
                let v = 0.5 * (cycloidal(1.3 * turb + 1.1 * q.z) + 1.0);
                if v < 0.0 {
                    0.0
                } else {
                    v.min(1.0).powf(0.77)
                }
            }
            Pattern::Dents => {
                let v = n(q);
                v * v * v
            }
            Pattern::Granite => {
                let p = q * 4.0;
                let mut sum = 0.0;
                let mut freq = 1.0;
                for _ in 0..6 {
                    let v = n(p * freq);
                    let t = match g {
                        Generator::Original => (0.5 - v).abs(),
                        _ => (1.0 - 2.0 * v).abs().min(0.5),
                    };
                    sum += t / freq;
                    freq *= 2.0;
                }
                sum
            }
            Pattern::Wrinkles => {
                let layer = |p: DVec3| match g {
                    Generator::Original => n(p),
                    _ => (n(p) * 2.0 - 0.5).clamp(0.0, 1.0),
                };
                let mut v = layer(q);
                let (mut lambda, mut omega) = (2.0, 0.5);
                for _ in 1..10 {
                    v += omega * layer(q * lambda);
                    lambda *= 2.0;
                    omega *= 0.5;
                }
                v / 2.0
            }
            Pattern::Ripples => {
                let w = waves();
                let sum: f64 = w
                    .sources
                    .iter()
                    .map(|s| {
                        let l = nonzero((q - *s).length());
                        cycloidal(l * cx.frequency + cx.phase)
                    })
                    .sum();
                0.5 * (1.0 + sum / w.sources.len() as f64)
            }
            Pattern::Waves => {
                let w = waves();
                let sum: f64 = w
                    .sources
                    .iter()
                    .zip(&w.frequencies)
                    .map(|(s, f)| {
                        let l = nonzero((q - *s).length());
                        cycloidal(l * cx.frequency * f + cx.phase) / f
                    })
                    .sum();
                0.2 * (2.5 + sum / w.sources.len() as f64)
            }
            Pattern::Spiral1 { arms } => spiral(q, *arms, cx) + turbulence_term(q, cx),
            Pattern::Spiral2 { arms } => {
                let rad = (q.x * q.x + q.y * q.y).sqrt();
                triangle(rad) + triangle(spiral(q, *arms, cx) + turbulence_term(q, cx))
            }
            Pattern::Radial => {
                if q.x.abs() < 0.001 && q.z.abs() < 0.001 {
                    0.25
                } else {
                    0.25 + (q.x.atan2(q.z) + PI) / TAU
                }
            }
            Pattern::Quilted { control0, control1 } => {
                let v = DVec3::new(
                    q.x - pov_floor(q.x) - 0.5,
                    q.y - pov_floor(q.y) - 0.5,
                    q.z - pov_floor(q.z) - 0.5,
                );
                let v = v * quilt_cubic(v.length(), *control0, *control1);
                (v.x.abs() + v.y.abs() + v.z.abs()) / 3.0
            }
            Pattern::Hexagon => hexagon(q),
            Pattern::Brick { size, mortar } => brick(q, *size, *mortar),
            Pattern::Cylindrical => clip_density((q.x * q.x + q.z * q.z).sqrt()),
            Pattern::Spherical => clip_density(q.length()),
            Pattern::Boxed => clip_density(q.abs().max_element()),
            Pattern::Planar => clip_density(q.y.abs()),
            Pattern::Crackle(k) => k.value(q, g),
            Pattern::Cells => crate::crackle::cells(q),
            Pattern::Pigment { pigment, channel } => {
                channel.of(&pigment.rgbft_at(q)).clamp(0.0, 1.0)
            }
            Pattern::Slope {
                direction,
                slope_range,
                altitude,
                altitude_range,
                weight,
            } => {
                let Some(n) = cx.normal else { return 0.0 };
                let stretch = |v: f64, (lo, hi): (f64, f64)| {
                    if lo < hi {
                        (v - lo) / (hi - lo)
                    } else {
                        v
                    }
                };
                let slope = 0.5 + n.dot(*direction).clamp(-1.0, 1.0).asin() / PI;
                let slope = stretch(slope, *slope_range);
                if *weight >= 1.0 {
                    return slope;
                }
                weight * slope + (1.0 - weight) * stretch(q.dot(*altitude), *altitude_range)
            }
        }
    }
}

/// POV-Ray's density falloff: 1 − v inside [0, 1].
fn clip_density(v: f64) -> f64 {
    if v < 0.0 {
        1.0
    } else if v > 1.0 {
        0.0
    } else {
        1.0 - v
    }
}

/// A wave source's distance, 1 where it is 0 (as POV-Ray).
pub(crate) fn nonzero(l: f64) -> f64 {
    if l == 0.0 {
        1.0
    } else {
        l
    }
}

/// POV-Ray's floor for its patterns (its FLOOR macro).
pub(crate) fn pov_floor(x: f64) -> f64 {
    if x >= 0.0 {
        x.floor()
    } else {
        -(-x).floor() - 1.0
    }
}

/// The spiral's value: height, radius and arms times the turn.
fn spiral(q: DVec3, arms: f64, _cx: &PatternContext) -> f64 {
    let rad = (q.x * q.x + q.y * q.y).sqrt();
    let phi = if rad == 0.0 {
        0.0
    } else if q.x < 0.0 {
        3.0 * PI / 2.0 - (q.y / rad).asin()
    } else {
        PI / 2.0 + (q.y / rad).asin()
    };
    q.z + rad + arms * phi / TAU
}

/// The spirals' own turbulence term: the turbulence sum times its x
/// amount.
fn turbulence_term(q: DVec3, cx: &PatternContext) -> f64 {
    cx.turbulence
        .map_or(0.0, |t| t.amount.x * t.sum.scalar(q, cx.generator))
}

/// POV-Ray's `Triangle_Wave`: up from 0 to 1 over half a unit and back.
pub(crate) fn triangle(v: f64) -> f64 {
    let f = v - v.floor();
    if f >= 0.5 {
        2.0 * (1.0 - f)
    } else {
        2.0 * f
    }
}

/// POV-Ray's `cycloidal`: sin 2πv.
pub(crate) fn cycloidal(v: f64) -> f64 {
    (v * TAU).sin()
}

/// The cubic of the quilted pattern.
pub(crate) fn quilt_cubic(t: f64, p1: f64, p2: f64) -> f64 {
    let it = 1.0 - t;
    (t * t * t + 3.0 * t * it * it * p1 + 3.0 * t * t * it * p2) * 1.154700538
}

/// POV-Ray's wave sources for ripples and waves: ten unit directions from
/// DNoise at (i, 0, 0), and frequencies from its random generator.
pub(crate) struct WaveSources {
    pub(crate) sources: Vec<DVec3>,
    pub(crate) frequencies: Vec<f64>,
}

pub(crate) fn waves() -> &'static WaveSources {
    static W: OnceLock<WaveSources> = OnceLock::new();
    W.get_or_init(|| {
        let mut next: i32 = -560851967;
        let mut sources = Vec::new();
        let mut frequencies = Vec::new();
        for i in 0..10 {
            sources.push(noise::vector(DVec3::new(f64::from(i), 0.0, 0.0)).normalize_or_zero());
            next = (i64::from(next) * 1812433253 + 12345) as i32;
            frequencies.push(f64::from((next >> 16) & 0x7FFF) * 0.000030518509476 + 0.01);
        }
        WaveSources {
            sources,
            frequencies,
        }
    })
}

/// POV-Ray's hexagon pattern: 0, 1 or 2.
fn hexagon(q: DVec3) -> f64 {
    const XF: f64 = 0.5;
    const ZF: f64 = 0.866025404;
    let x = q.x.abs();
    let z = if q.z < 0.0 {
        5.196152424 - q.z.abs()
    } else {
        q.z
    };
    let mut xs = x / XF;
    let mut zs = z / ZF;
    xs -= (xs / 6.0).floor() * 6.0;
    zs -= (zs / 6.0).floor() * 6.0;
    let xm = (pov_floor(xs) as i64).rem_euclid(6);
    let zm = (pov_floor(zs) as i64).rem_euclid(6);
    let v = match xm {
        0 | 5 => match zm {
            0 | 5 => 0,
            1 | 2 => 1,
            _ => 2,
        },
        2 | 3 => match zm {
            0 | 1 => 2,
            2 | 3 => 0,
            _ => 1,
        },
        _ => {
            let mut xl = xs - xm as f64;
            let zl = zs - zm as f64;
            if (xm + zm) % 2 == 1 {
                xl = 1.0 - xl;
            }
            if xl == 0.0 {
                xl = 0.0001;
            }
            if zl / xl < 1.0 {
                match zm {
                    0 | 3 => 0,
                    2 | 5 => 1,
                    _ => 2,
                }
            } else {
                match zm {
                    0 | 3 => 2,
                    2 | 5 => 0,
                    _ => 1,
                }
            }
        }
    };
    f64::from(v)
}

/// POV-Ray's brick pattern: 0 in the mortar, 1 in a brick.
fn brick(q: DVec3, size: DVec3, mortar: f64) -> f64 {
    // POV-Ray keeps the mortar in single precision.
    let mortar = mortar as f32 as f64;
    let fudge = EPSILON + mortar;
    let p = q + DVec3::splat(fudge);
    let m = DVec3::splat(mortar) / size;
    let frac = |v: f64| {
        let f = v - v.trunc();
        if f < 0.0 {
            f + 1.0
        } else {
            f
        }
    };
    if frac(p.y / size.y) <= m.y {
        return 0.0;
    }
    let course = frac(p.y / size.y * 0.5);
    let odd = course <= 0.5;
    let bx = frac(p.x / size.x + if odd { 0.0 } else { 0.5 });
    if bx <= m.x {
        return 0.0;
    }
    let bz = frac(p.z / size.z + if odd { 0.5 } else { 0.0 });
    if bz <= m.z {
        return 0.0;
    }
    1.0
}
