//! Function leaves: values against closed forms, forward-mode gradients
//! against central differences, interval and slope bounds against dense
//! samples, tape simplification against the full tape, and located errors.

use blobtree_field::glam::DVec3;
use blobtree_field::{Aabb, Function, FunctionPart, Interval, BUILTINS};

fn tape(expr: &str) -> std::sync::Arc<blobtree_field::FunctionTape> {
    Function::new(expr).compile().expect(expr).clone()
}

/// Expressions that use every operator and built-in between them.
const EXPRESSIONS: [&str; 16] = [
    "sqrt(x^2 + y^2 + z^2) - 1",
    "max(sqrt(x*x + y*y + z*z) - 1.8, abs(sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) + sin(3*z)*cos(3*x)) - 0.35)",
    "min(x, y, z) + max(x - y, 0.3) - x^3 * y^-2",
    "exp(-x*x) * ln(y + 2) - log(z + 3) + tan(x / 3)",
    "asin(x / 2) + acos(y / 3) + atan(z) + atan2(y, x)",
    "floor(x * 2) + ceil(y) - int(z) + sqr(x) - degrees(radians(y))",
    "pow(abs(x) + 0.1, 1.7) + pow(y, 3) + x % 0.7 - mod(y, 0.3) + div(z, 0.4)",
    "hypot(x, y) - clamp(z, -0.5, 0.5)",
    "select(x, y, z) + select(y - 0.2, 1, 2, 3) + if(z > 0.1, x, -x)",
    "(x < y) + (x <= z) + (y == 0) + (z != 0) + (x >= 0 & y > 0) + (x > 1 | !(y < 0))",
    "x / (y - 0.25) + 1 / z",
    "-x^2 + 2^-y - (y - z) ^ 2",
    "abs(x) - abs(y) + sin(x*y*z*9) - cos(x+y+z)",
    "sqrt(x - 0.5) + ln(y) - asin(z * 3)",
    "noise3d(x * 2, y * 2, z * 2) - 0.5 + 0.3 * noise3d(x + 7, y, z, 1)",
    "noise3d(x * 3, y - 1, z * 2, 3) - 0.5",
];

fn rng(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn every_builtin_is_exercised() {
    for (name, _) in BUILTINS {
        assert!(
            EXPRESSIONS.iter().any(|e| e.contains(&format!("{name}("))),
            "{name} is not in the test expressions"
        );
    }
}

#[test]
fn values_match_closed_forms() {
    let p = DVec3::new(0.3, -0.7, 1.1);
    let gyroid = |p: DVec3| {
        (3.0 * p.x).sin() * (3.0 * p.y).cos()
            + (3.0 * p.y).sin() * (3.0 * p.z).cos()
            + (3.0 * p.z).sin() * (3.0 * p.x).cos()
    };
    let want = (p.length() - 1.8).max(gyroid(p).abs() - 0.35);
    assert_eq!(tape(EXPRESSIONS[1]).value(p), want);
    assert_eq!(tape("-x^2").value(p), -(p.x * p.x));
    assert_eq!(tape("2^3^2").value(p), 512.0);
    assert_eq!(tape("select(-1, 5, 6)").value(p), 5.0);
    assert_eq!(tape("select(0, 5, 6, 7)").value(p), 6.0);
    assert_eq!(tape("select(2, 5, 6, 7)").value(p), 7.0);
    assert_eq!(tape("x % 0.25").value(p), 0.3 % 0.25);
    assert_eq!(tape("log(100)").value(p), 2.0);
    assert_eq!(tape("div(7, 2) + int(-2.5)").value(p), 1.0);
    // Total functions: no NaN from sqrt or ln of a negative number.
    assert_eq!(tape("sqrt(-4)").value(p), 0.0);
    assert_eq!(tape("ln(0)").value(p), f64::NEG_INFINITY);
    // 0/0 reads as outside.
    assert_eq!(tape("0 / (x - x)").value(p), f64::INFINITY);

    // Parameters, sub-functions and time.
    let f = Function::new("g(x, y) * k + t")
        .with_param("k", 2.0)
        .with_function("g(a, b) = a * b - h(a)")
        .with_function("h(c) = c * c")
        .at_time(0.5);
    let t = f.compile().unwrap();
    assert_eq!(t.value(p), (p.x * p.y - p.x * p.x) * 2.0 + 0.5);
}

#[test]
fn shared_subexpressions_and_constants_fold() {
    // The gyroid written twice is one gyroid; constant arithmetic is gone.
    let once = tape("sin(3*x)*cos(3*y) + 1").len();
    let twice = tape("(sin(3*x)*cos(3*y) + 1) * (sin(3*x)*cos(3*y) + 1) + 2 * 3 - 6").len();
    // The shared factor squared (x·x is x²), then + 6 and − 6 as offsets
    // (2 · 3 folds to 6).
    assert_eq!(twice, once + 3, "{once} {twice}");
    assert_eq!(tape("2 * 3 + sqrt(16)").len(), 1);
    // x·x is x²: its bound over a box across 0 does not go below 0.
    let b = Aabb::new(DVec3::splat(-1.0), DVec3::splat(2.0));
    assert!(tape("x*x + y*y").bound(&b).lo > -1e-300);
    // A chain of sub-functions that doubles at each level stays linear.
    let f = (1..=20)
        .map(|i| format!("f{i}(a) = f{}(a) + f{}(a) * 2", i - 1, i - 1))
        .fold(Function::new("f20(x)"), Function::with_function)
        .with_function("f0(a) = sin(a)");
    assert!(f.compile().unwrap().len() < 100);
}

#[test]
fn gradients_match_central_differences() {
    let mut r = rng(7);
    for e in EXPRESSIONS {
        let t = tape(e);
        for _ in 0..300 {
            let p = DVec3::new(r() * 4.0 - 2.0, r() * 4.0 - 2.0, r() * 4.0 - 2.0);
            let (v, g) = t.value_and_gradient(p);
            assert_eq!(v, t.value(p), "{e} at {p}");
            let fd = |h: f64| {
                let d = |u: DVec3| (t.value(p + u * h) - t.value(p - u * h)) / (2.0 * h);
                DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z))
            };
            let (a, b) = (fd(1e-6), fd(1e-4));
            // Skip kinks and jumps, where two step sizes disagree.
            if !a.is_finite() || (a - b).length() > 1e-3 * (1.0 + a.length()) {
                continue;
            }
            assert!(
                (g - a).length() <= 1e-4 * (1.0 + a.length()),
                "{e} at {p}: {g} vs {a}"
            );
        }
    }
}

/// The batch evaluator (each step over a chunk of points at once) gives
/// the one-point values, bit for bit, over runs of every length around
/// its chunk of 64, NaNs (read as +∞) and infinities included.
#[test]
fn batch_values_are_the_point_values() {
    let mut r = rng(11);
    for e in EXPRESSIONS {
        let t = tape(e);
        for n in [1, 3, 63, 64, 65, 200] {
            let mut pts: Vec<DVec3> = (0..n)
                .map(|_| DVec3::new(r() * 6.0 - 3.0, r() * 6.0 - 3.0, r() * 6.0 - 3.0))
                .collect();
            pts[0] = DVec3::new(0.0, 0.25, 0.0);
            if n > 2 {
                pts[n - 1] = DVec3::new(f64::INFINITY, -1e308, f64::NAN);
            }
            let mut out = vec![0.0; n];
            t.values(&pts, &mut out);
            for (p, v) in pts.iter().zip(&out) {
                assert_eq!(v.to_bits(), t.value(*p).to_bits(), "{e} at {p}: {v}");
            }
        }
    }
}

/// POV-Ray's noise, value for value: POV-Ray 3.7.0.10 printed these
/// (`#debug str(f_noise3d(...), 0, 15)` and `f_noise_generator(..., 1)`),
/// at points on both sides of zero, near a cell wall from below, and far
/// out where the lattice wraps.
#[test]
fn noise_is_povray_noise() {
    let points = [
        ([0.3, 0.7, 0.1], 0.395001395366071, 0.253942564736030),
        ([-1.25, 2.5, -3.75], 0.565737269314048, 0.602485680847168),
        ([10.1, -20.2, 30.3], 0.764159263030937, 1.0),
        (
            [-0.00000000001, 0.5, 0.5],
            0.446921763717244,
            0.359933687493686,
        ),
        (
            [123.456, -654.321, 0.001],
            0.615317859427390,
            0.703700340526708,
        ),
        (
            [-4095.5, 4096.5, 7.25],
            0.575201393979987,
            0.621805905859375,
        ),
    ];
    let (two, one) = (tape("noise3d(x, y, z)"), tape("noise3d(x, y, z, 1)"));
    for (p, by_two, by_one) in points {
        let p = DVec3::from_array(p);
        assert!(
            (two.value(p) - by_two).abs() < 1e-13,
            "{p}: {}",
            two.value(p)
        );
        assert!(
            (one.value(p) - by_one).abs() < 1e-13,
            "{p}: {}",
            one.value(p)
        );
    }
    let f = Function::new("noise3d(x, y, z, 4)");
    let e = f.compile().unwrap_err();
    assert!(e.to_string().contains("1, 2 or 3"), "{e}");
}

/// Constants on either side of a difference, a quotient, a min and a max,
/// which the point steps hold inline, and quotients by powers of two,
/// which fold into scales; NaN operands (∞ − ∞) included.
const CONSTANT_OPERANDS: [&str; 5] = [
    "1 - x + (2 - y) * (0.5 - z)",
    "x / 4 + y / 3 + 3 / z - 1 / (x - x) + (y + z) / 1 + x / 0.125 + y / -2",
    "min(x, 0.5) + min(0.5, y) + max(z, 0) + max(0, x) + min(x - x, 1) + max(2, y - y)",
    "max(1 - (x*x + y*y + z*z) / (1*1), 0)^2 - 0.5",
    "0.5 - x + max(0.25, x) - min(1, max(0, z)) / 2",
];

/// The point steps (fused variables and constants, inline sin/cos pairs)
/// give the jets' values bit for bit, and the batch gives the points'.
#[test]
fn point_steps_are_the_jets_values() {
    let mut r = rng(5);
    for e in CONSTANT_OPERANDS.iter().chain(&EXPRESSIONS) {
        let t = tape(e);
        let mut pts: Vec<DVec3> = (0..100)
            .map(|_| DVec3::new(r() * 6.0 - 3.0, r() * 6.0 - 3.0, r() * 6.0 - 3.0))
            .collect();
        pts.push(DVec3::new(f64::INFINITY, -1e308, f64::NAN));
        pts.push(DVec3::new(0.0, f64::NEG_INFINITY, 0.25));
        let mut out = vec![0.0; pts.len()];
        t.values(&pts, &mut out);
        for (p, v) in pts.iter().zip(&out) {
            let (jet, _) = t.value_and_gradient(*p);
            assert_eq!(t.value(*p).to_bits(), jet.to_bits(), "{e} at {p}");
            assert_eq!(v.to_bits(), jet.to_bits(), "{e} at {p}, batch");
        }
    }
    // The blob's `/ (1*1)` and the `/ 4` fold away: fewer instructions
    // than the text has operators.
    assert!(tape("x / 1").len() == 1 && tape("x / 4").len() == 2);
}

/// Boxes of every size around random points, with samples on a 5³ lattice.
fn boxes(seed: u64) -> Vec<(Aabb, Vec<DVec3>)> {
    let mut r = rng(seed);
    (0..400)
        .map(|i| {
            let c = DVec3::new(r() * 4.0 - 2.0, r() * 4.0 - 2.0, r() * 4.0 - 2.0);
            let h = [0.001, 0.05, 0.4, 2.0][i % 4] * DVec3::new(r(), r(), r());
            let b = Aabb::new(c - h, c + h);
            let pts = (0..125)
                .map(|k| {
                    let t = DVec3::new((k % 5) as f64, (k / 5 % 5) as f64, (k / 25) as f64) / 4.0;
                    (b.min + (b.max - b.min) * t).clamp(b.min, b.max)
                })
                .collect();
            (b, pts)
        })
        .collect()
}

#[test]
fn bounds_hold_every_sampled_value() {
    for e in EXPRESSIONS {
        let t = tape(e);
        for (b, pts) in boxes(11) {
            let iv = t.bound(&b);
            for &p in &pts {
                let v = t.value(p);
                assert!(iv.contains(v), "{e}: {v} at {p} outside {iv:?} over {b:?}");
            }
        }
    }
}

#[test]
fn slope_bounds_hold_every_sampled_slope() {
    let mut r = rng(5);
    for e in EXPRESSIONS {
        let t = tape(e);
        for (b, pts) in boxes(13) {
            let dir = DVec3::new(r() - 0.5, r() - 0.5, r() - 0.5);
            let (iv, slope) = t.bound_slope(&b, &dir.to_array().map(Interval::point));
            assert_eq!(iv, t.bound(&b), "{e}");
            for &p in &pts {
                let (_, g) = t.value_and_gradient(p);
                let s = g.dot(dir);
                // Where the gradient is that of a kink's side, the slope
                // bound holds both sides; only check smooth points.
                let h = 1e-7;
                let fd = (t.value(p + dir * h) - t.value(p - dir * h)) / (2.0 * h);
                if (fd - s).abs() > 1e-4 * (1.0 + s.abs())
                    || !b.contains(p + dir * h)
                    || !b.contains(p - dir * h)
                {
                    continue;
                }
                assert!(
                    slope.contains(s),
                    "{e}: slope {s} at {p} outside {slope:?} over {b:?}"
                );
            }
        }
    }
}

#[test]
fn simplified_tapes_agree_inside_their_box_and_are_shorter() {
    for e in EXPRESSIONS {
        let f = Function::new(e);
        let full = f.compile().unwrap().clone();
        for (b, pts) in boxes(17) {
            let g = f.restricted(&b);
            let s = g.compile().unwrap();
            assert!(s.len() <= full.len());
            for &p in &pts {
                let (a, c) = (full.value(p), s.value(p));
                assert!(
                    a == c || (a.is_nan() && c.is_nan()),
                    "{e} at {p}: {a} vs {c}"
                );
            }
        }
    }
    // Deep inside the ball the gyroid wins: its tape alone is left.
    let f = Function::new(EXPRESSIONS[1]);
    let inner = f.restricted(&Aabb::cube(DVec3::splat(0.2), 0.1));
    let n = inner.compile().unwrap().len();
    let full = f.compile().unwrap().len();
    let gyroid =
        tape("abs(sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) + sin(3*z)*cos(3*x)) - 0.35").len();
    assert!(
        n < full && n <= gyroid + 1,
        "{n} of {full} (gyroid {gyroid})"
    );
}

#[test]
fn errors_say_where() {
    let err = |f: &Function| f.compile().unwrap_err().clone();
    let e = err(&Function::new("sqrt(x*x + q) - 1"));
    assert_eq!((e.part.clone(), e.at), (FunctionPart::Expr, 11));
    assert!(e.message.contains("unknown name `q`"), "{}", e.message);
    let e = err(&Function::new("atan2(x) + y"));
    assert_eq!(e.at, 0);
    assert!(
        e.message.contains("takes 2 argument(s), given 1"),
        "{}",
        e.message
    );
    let e = err(&Function::new("foo(x)"));
    assert!(
        e.message.contains("unknown function `foo`"),
        "{}",
        e.message
    );
    let e = err(&Function::new("x +* y"));
    assert_eq!(e.at, 3);

    let f = Function::new("g(x)")
        .with_function("g(a) = h(a) + 1")
        .with_function("h(b) = g(b) * q");
    let e = err(&f);
    // h's body names `g` first, which recurses: it points into h's text.
    assert_eq!(e.part, FunctionPart::Function(1));
    assert_eq!(e.at, 7);
    assert!(e.message.contains("calls itself"), "{}", e.message);

    let f = Function::new("x").with_param("y", 1.0);
    assert_eq!(err(&f).part, FunctionPart::Param("y".into()));
    let f = Function::new("x").with_param("k", f64::NAN);
    assert!(err(&f).message.contains("finite"));
    let f = Function::new("x").with_function("sin(a) = a");
    assert!(err(&f).message.contains("built-in"));
    // A change after compiling is seen: the cache goes with it.
    let f = Function::new("x + k").with_param("k", 1.0);
    assert_eq!(f.compile().unwrap().value(DVec3::ZERO), 1.0);
    let f = f.with_param("k", 2.0);
    assert_eq!(f.compile().unwrap().value(DVec3::ZERO), 2.0);
}

/// Any text is either a function or a located error: never a panic, an
/// offset inside the text, and a bound that holds the value.
#[test]
fn random_text_compiles_or_fails_cleanly() {
    const ATOMS: [&str; 32] = [
        "x", "y", "z", "t", "pi", "1", "0", "2.5", "1e308", "1e-320", "+", "-", "*", "/", "%", "^",
        "(", ")", ",", "<", "<=", "==", "!", "&", "|", "sin(", "max(", "sqrt(", "select(", "pow(",
        "atan2(", "g(",
    ];
    let mut r = rng(99);
    let b = Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.5));
    let mut ok = 0;
    for _ in 0..20_000 {
        let n = 1 + (r() * 14.0) as usize;
        let text: String = (0..n)
            .map(|_| ATOMS[(r() * ATOMS.len() as f64) as usize])
            .collect::<Vec<_>>()
            .join(" ");
        let f = Function::new(text.clone()).with_function("g(a, b) = a * b - 1");
        match f.compile() {
            Ok(t) => {
                ok += 1;
                let iv = t.bound(&b);
                for p in [b.min, b.max, b.center(), DVec3::new(0.3, -0.2, 1.1)] {
                    let v = t.value(p);
                    assert!(iv.contains(v), "{text}: {v} at {p} outside {iv:?}");
                }
            }
            Err(e) => assert!(e.at <= text.len(), "{text}: {e:?}"),
        }
    }
    assert!(ok > 500, "only {ok} of the texts compiled");
}

#[test]
fn noise_dnoise_and_turbulence_are_povrays() {
    use blobtree_field::noise::{self, Generator, Turbulence};
    use blobtree_testing::povray_values::{points, values as povray_values};
    let pts = points();
    for (what, g) in [
        ("noise", Generator::RangeCorrected),
        ("noise1", Generator::Original),
        ("noise3", Generator::Perlin),
    ] {
        for (p, want) in pts.iter().zip(povray_values(what)) {
            let got = noise::value(*p, g);
            // POV-Ray's Perlin noise adds 10⁷ to each coordinate, which
            // rounds it to 2·10⁻⁹; ours adds only the fraction.
            let tol = if g == Generator::Perlin { 1e-8 } else { 1e-12 };
            assert!(
                (got - want).abs() < tol,
                "{what} at {p}: {got} vs POV-Ray {want}"
            );
        }
    }
    // vturbulence(2, 0.5, octaves, p) is POV-Ray's DTurbulence.
    for (what, octaves) in [("dnoise", 1), ("dturb3", 3)] {
        let t = Turbulence {
            octaves,
            omega: 0.5,
            lambda: 2.0,
        };
        let want: Vec<[f64; 3]> = {
            let c = ["x", "y", "z"].map(|k| povray_values(&format!("{what}.{k}")));
            (0..pts.len())
                .map(|i| [c[0][i], c[1][i], c[2][i]])
                .collect()
        };
        for (p, w) in pts.iter().zip(want) {
            let got = t.vector(*p);
            assert!(
                (got - DVec3::from_array(w)).abs().max_element() < 1e-12,
                "{what} at {p}: {got} vs POV-Ray {w:?}"
            );
        }
    }
}
