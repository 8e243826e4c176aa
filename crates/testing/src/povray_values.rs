//! POV-Ray's printed values of its noise, turbulence and patterns at the
//! points of data/reference/pattern_values.pov (its `Pts` array), which
//! data/reference/pattern_values.txt holds: the reference the noise and
//! pattern tests compare with.

use glam::DVec3;

const POV: &str = include_str!("../../../data/reference/pattern_values.pov");
const VALUES: &str = include_str!("../../../data/reference/pattern_values.txt");

/// The points, in the POV file's order (its `Pts = array[12] { ... }`).
pub fn points() -> Vec<DVec3> {
    let start = POV.find("#declare Pts").expect("the Pts array");
    let body = &POV[start..];
    let body = &body[body.find('{').expect("{") + 1..body.find('}').expect("}")];
    body.split('<')
        .skip(1)
        .map(|v| {
            let c: Vec<f64> = v[..v.find('>').expect(">")]
                .split(',')
                .map(|x| x.trim().parse().expect("a number"))
                .collect();
            DVec3::new(c[0], c[1], c[2])
        })
        .collect()
}

/// POV-Ray's printed values of `what` at the points, in order.
pub fn values(what: &str) -> Vec<f64> {
    let v: Vec<f64> = VALUES
        .lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            (w.next() == Some(what)).then(|| w.nth(1).expect("a value").parse().expect("a number"))
        })
        .collect();
    assert_eq!(v.len(), points().len(), "{what}");
    v
}

/// The pattern variants the POV file prints: `(name, the pattern { }'s
/// body)`.
pub fn patterns() -> Vec<(&'static str, &'static str)> {
    POV.lines()
        .filter(|l| l.starts_with("Show(\""))
        .map(|l| {
            let name = l.split('"').nth(1).expect("a name");
            let body = l
                .split_once("pattern { ")
                .and_then(|(_, r)| r.rsplit_once(" } })"))
                .expect("a pattern body")
                .0;
            (name, body)
        })
        .collect()
}
