//! The built-in float, vector and string functions of the SDL reference:
//! trigonometry, `pow`, `min`/`max`, `mod`, `select`, the vector
//! functions, and `str`, `concat`, `substr` and the other string
//! functions.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::values::{Declared, Val};

fn truth(b: bool) -> Val {
    Val::Float(f64::from(u8::from(b)))
}

/// The longest string a scene may build.
const MAX_STRING: usize = 1 << 20;

/// The built-in functions; a string longer than [`MAX_STRING`] is refused.
pub(crate) fn builtin(c: &Cursor, name: &str, args: &[Val], pos: Pos) -> Result<Val> {
    let v = builtin_value(c, name, args, pos)?;
    match &v {
        Val::Str(s) if s.len() > MAX_STRING => c.err(
            pos,
            format!(
                "`{name}` would make a string of {} bytes: the limit is {MAX_STRING}",
                s.len()
            ),
        ),
        Val::Str(s) => {
            c.make(
                pos,
                s.len(),
                &format!("a string of {} bytes from `{name}`", s.len()),
            )?;
            Ok(v)
        }
        _ => Ok(v),
    }
}

fn builtin_value(c: &Cursor, name: &str, args: &[Val], pos: Pos) -> Result<Val> {
    let n = args.len();
    let arity = |want: usize| -> Result<()> {
        if n == want {
            Ok(())
        } else {
            c.err(pos, format!("`{name}` takes {want} argument(s), got {n}"))
        }
    };
    let float = |v: &Val| -> Result<f64> {
        match v {
            Val::Float(x) => Ok(*x),
            other => c.err(
                pos,
                format!("`{name}` expects numbers, got a {}", other.kind()),
            ),
        }
    };
    let string = |v: &Val| -> Result<String> {
        match v {
            Val::Str(s) => Ok(s.clone()),
            other => c.err(
                pos,
                format!("`{name}` expects a string, got a {}", other.kind()),
            ),
        }
    };
    let vec3 = |v: &Val| -> Result<glam::DVec3> {
        match v {
            Val::Vector(c) if c.len() >= 3 => Ok(glam::DVec3::new(c[0], c[1], c[2])),
            Val::Vector(v) if v.len() == 2 => Ok(glam::DVec3::new(v[0], v[1], 0.0)),
            Val::Float(x) => Ok(glam::DVec3::splat(*x)),
            _ => c.err(pos, format!("`{name}` expects 3-component vectors")),
        }
    };
    let v3 = |v: glam::DVec3| Val::Vector(vec![v.x, v.y, v.z]);
    let f1 = |f: fn(f64) -> f64| -> Result<Val> {
        arity(1)?;
        Ok(Val::Float(f(float(&args[0])?)))
    };
    let f2 = |f: fn(f64, f64) -> f64| -> Result<Val> {
        arity(2)?;
        Ok(Val::Float(f(float(&args[0])?, float(&args[1])?)))
    };
    match name {
        "sin" => f1(f64::sin),
        "cos" => f1(f64::cos),
        "tan" => f1(f64::tan),
        "asin" => f1(f64::asin),
        "acos" => f1(f64::acos),
        "atan" => f1(f64::atan),
        "sinh" => f1(f64::sinh),
        "cosh" => f1(f64::cosh),
        "tanh" => f1(f64::tanh),
        "asinh" => f1(f64::asinh),
        "acosh" => f1(f64::acosh),
        "atanh" => f1(f64::atanh),
        "sqrt" => f1(f64::sqrt),
        "abs" => f1(f64::abs),
        "exp" => f1(f64::exp),
        "log" => f1(f64::log10),
        "ln" => f1(f64::ln),
        "floor" => f1(f64::floor),
        "ceil" => f1(f64::ceil),
        "int" => f1(f64::trunc),
        "radians" => f1(f64::to_radians),
        "degrees" => f1(f64::to_degrees),
        "atan2" => f2(f64::atan2),
        "pow" => f2(f64::powf),
        // POV-Ray's mod keeps the sign of the dividend, like Rust's %.
        "mod" => f2(|a, b| a % b),
        "div" => f2(|a, b| (a / b).trunc()),
        "bitwise_and" | "bitwise_or" | "bitwise_xor" if n >= 2 => {
            let xs = args.iter().map(float).collect::<Result<Vec<f64>>>()?;
            let v = xs
                .iter()
                .map(|x| *x as i64)
                .reduce(|a, b| match name {
                    "bitwise_and" => a & b,
                    "bitwise_or" => a | b,
                    _ => a ^ b,
                })
                .expect("two or more");
            Ok(Val::Float(v as f64))
        }
        "min" | "max" if n >= 1 => {
            let xs = args.iter().map(float).collect::<Result<Vec<f64>>>()?;
            let pick = if name == "min" { f64::min } else { f64::max };
            Ok(Val::Float(
                xs.into_iter().reduce(pick).expect("one or more"),
            ))
        }
        "select" if n == 3 || n == 4 => {
            let a = float(&args[0])?;
            // select(A, neg, non-neg) or select(A, neg, zero, pos).
            let i = if a < 0.0 {
                1
            } else if n == 3 || a == 0.0 {
                2
            } else {
                3
            };
            Ok(args[i].clone())
        }
        "vlength" => {
            arity(1)?;
            Ok(Val::Float(vec3(&args[0])?.length()))
        }
        "vnormalize" => {
            arity(1)?;
            Ok(v3(vec3(&args[0])?.normalize_or_zero()))
        }
        "vdot" => {
            arity(2)?;
            Ok(Val::Float(vec3(&args[0])?.dot(vec3(&args[1])?)))
        }
        "vcross" => {
            arity(2)?;
            Ok(v3(vec3(&args[0])?.cross(vec3(&args[1])?)))
        }
        "vrotate" => {
            // Rotations about x, then y, then z, in degrees, as `rotate`.
            arity(2)?;
            let (v, r) = (vec3(&args[0])?, vec3(&args[1])?);
            let q = glam::DQuat::from_rotation_z(r.z.to_radians())
                * glam::DQuat::from_rotation_y(r.y.to_radians())
                * glam::DQuat::from_rotation_x(r.x.to_radians());
            Ok(v3(q * v))
        }
        "vaxis_rotate" => {
            arity(3)?;
            let (v, axis, deg) = (vec3(&args[0])?, vec3(&args[1])?, float(&args[2])?);
            let q = glam::DQuat::from_axis_angle(axis.normalize_or_zero(), deg.to_radians());
            Ok(v3(q * v))
        }
        "vturbulence" | "f_noise3d" => c.err(
            pos,
            format!("the function `{name}` is not in the supported POV-Ray subset"),
        ),
        // Strings.
        "str" => {
            arity(3)?;
            let (v, w, p) = (float(&args[0])?, float(&args[1])?, float(&args[2])?);
            Ok(Val::Str(format_float(c, v, w, p, pos)?))
        }
        "vstr" => {
            arity(5)?;
            let (k, v) = ((float(&args[0])? as usize).min(5), &args[1]);
            let sep = string(&args[2])?;
            let (w, p) = (float(&args[3])?, float(&args[4])?);
            let comps = match v {
                Val::Vector(c) => c.clone(),
                Val::Float(f) => vec![*f; k],
                Val::Str(_) => return c.err(pos, "`vstr` takes a vector"),
            };
            let parts = comps
                .iter()
                .take(k)
                .map(|&x| format_float(c, x, w, p, pos))
                .collect::<Result<Vec<String>>>()?;
            Ok(Val::Str(parts.join(&sep)))
        }
        "concat" => {
            let parts = args.iter().map(string).collect::<Result<Vec<String>>>()?;
            Ok(Val::Str(parts.concat()))
        }
        "chr" => {
            arity(1)?;
            let code = float(&args[0])? as u32;
            let ch = char::from_u32(code).ok_or_else(|| super::cursor::PovError {
                pos,
                message: format!("`chr({code})` is not a character"),
            })?;
            Ok(Val::Str(ch.to_string()))
        }
        "asc" => {
            arity(1)?;
            let s = string(&args[0])?;
            Ok(Val::Float(
                s.chars().next().map_or(0.0, |ch| ch as u32 as f64),
            ))
        }
        "strlen" => {
            arity(1)?;
            Ok(Val::Float(string(&args[0])?.chars().count() as f64))
        }
        "strupr" => {
            arity(1)?;
            Ok(Val::Str(string(&args[0])?.to_uppercase()))
        }
        "strlwr" => {
            arity(1)?;
            Ok(Val::Str(string(&args[0])?.to_lowercase()))
        }
        "substr" => {
            arity(3)?;
            let s: Vec<char> = string(&args[0])?.chars().collect();
            let (start, len) = (float(&args[1])?, float(&args[2])?);
            // 1-based, as in POV-Ray.
            let inside = start >= 1.0 && len >= 0.0 && start + len <= s.len() as f64 + 1.0;
            if !inside {
                return c.err(
                    pos,
                    format!(
                        "`substr` from {start} for {len} is outside a string of {} characters",
                        s.len()
                    ),
                );
            }
            let a = start as usize - 1;
            Ok(Val::Str(s[a..a + len as usize].iter().collect()))
        }
        "strcmp" => {
            arity(2)?;
            let (a, b) = (string(&args[0])?, string(&args[1])?);
            Ok(Val::Float(match a.cmp(&b) {
                std::cmp::Ordering::Less => -1.0,
                std::cmp::Ordering::Equal => 0.0,
                std::cmp::Ordering::Greater => 1.0,
            }))
        }
        "val" => {
            arity(1)?;
            let s = string(&args[0])?;
            // POV-Ray's val reads the leading number, like C's atof.
            let t = s.trim_start();
            let end = t
                .char_indices()
                .take_while(|(i, ch)| {
                    ch.is_ascii_digit() || *ch == '.' || ((*ch == '-' || *ch == '+') && *i == 0)
                })
                .count();
            Ok(Val::Float(t[..end].parse::<f64>().unwrap_or(0.0)))
        }
        "file_exists" => {
            arity(1)?;
            let s = string(&args[0])?;
            Ok(truth(c.files.resolve(&s).is_ok()))
        }
        _ => c.err(
            pos,
            format!("the function `{name}` is not in the supported POV-Ray subset"),
        ),
    }
}

/// `str(v, w, p)`: at least `|w|` wide (zero-padded when w < 0), `p`
/// decimals (p < 0: as many as needed); both at most 1000.
fn format_float(c: &Cursor, v: f64, w: f64, p: f64, pos: Pos) -> Result<String> {
    if !(w.abs() <= 1000.0 && p <= 1000.0) {
        return c.err(
            pos,
            format!("`str` with width {w} and precision {p}: each must be at most 1000"),
        );
    }
    let s = if p < 0.0 || p.is_nan() {
        format!("{v}")
    } else {
        format!("{v:.*}", p as usize)
    };
    let width = w.abs() as usize;
    Ok(if s.len() >= width {
        s
    } else if w < 0.0 {
        let (sign, digits) = s.strip_prefix('-').map_or(("", s.as_str()), |d| ("-", d));
        format!("{sign}{}{digits}", "0".repeat(width - s.len()))
    } else {
        format!("{}{s}", " ".repeat(width - s.len()))
    })
}

impl Cursor {
    /// `name(args)`: a built-in float, vector or string function.
    pub(crate) fn call(&mut self, name: &str, pos: Pos) -> Result<Val> {
        if name == "defined" {
            self.punct('(')?;
            let d = self.defined()?;
            self.punct(')')?;
            return Ok(truth(d));
        }
        if name == "dimensions" || name == "dimension_size" {
            self.punct('(')?;
            let (a, apos) = self.raw_name("an array's name")?;
            let dims = match self.lookup(&a) {
                Some(Declared::Array(arr)) => arr.dims.clone(),
                _ => return self.err(apos, format!("`{a}` is not an array")),
            };
            if name == "dimensions" {
                self.punct(')')?;
                return Ok(Val::Float(dims.len() as f64));
            }
            self.punct(',')?;
            let k = self.float()?;
            self.punct(')')?;
            let k = k as usize;
            if !(1..=dims.len()).contains(&k) {
                return self.err(pos, format!("`{a}` has no dimension {k}"));
            }
            return Ok(Val::Float(dims[k - 1] as f64));
        }
        if name == "min_extent" || name == "max_extent" {
            return self.extent_call(name == "min_extent");
        }
        if name == "inside" {
            return self.inside_call();
        }
        if name == "trace" {
            return self.trace_call();
        }
        let args = self.arguments()?;
        if name == "seed" || name == "rand" {
            return self.random(name, &args, pos);
        }
        builtin(self, name, &args, pos)
    }

    /// `seed(S)` starts a stream of random numbers and gives its number;
    /// `rand(I)` is the stream's next number in [0, 1]. POV-Ray's
    /// generator: the 32-bit congruential `s ← 1812433253·s + 12345`,
    /// giving `s / (2³² − 1)`, so that scenes place their random things
    /// where POV-Ray does.
    fn random(&mut self, name: &str, args: &[Val], pos: Pos) -> Result<Val> {
        let [Val::Float(v)] = args else {
            return self.err(pos, format!("`{name}` takes one number"));
        };
        if !v.is_finite() {
            return self.err(pos, format!("`{name}` takes a finite number, got {v}"));
        }
        if name == "seed" {
            if self.random_streams.len() >= 1 << 20 {
                return self.err(pos, "more than 1048576 random streams");
            }
            // POV-Ray converts the seed to an int, then to unsigned.
            let s = *v as i64 as i32 as u32;
            self.state ^= super::runaway::stream(self.random_streams.len(), s);
            self.random_streams.push(s);
            return Ok(Val::Float((self.random_streams.len() - 1) as f64));
        }
        let i = *v as i64;
        let Some(state) = usize::try_from(i)
            .ok()
            .and_then(|i| self.random_streams.get_mut(i))
        else {
            return self.err(
                pos,
                format!("`rand({i})`: no such random stream (seed() gives them)"),
            );
        };
        let old = *state;
        *state = state.wrapping_mul(1_812_433_253).wrapping_add(12_345);
        let new = *state;
        let k = i as usize;
        self.state ^= super::runaway::stream(k, old) ^ super::runaway::stream(k, new);
        Ok(Val::Float(f64::from(new) / f64::from(u32::MAX)))
    }
}
