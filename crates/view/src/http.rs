//! What a request must be before the preview acts on it. The server runs
//! on the user's machine, and any web page the user visits can send it
//! requests; so every request is checked for its Host (DNS rebinding), its
//! token (the page's URL holds it, as Jupyter's does), its Origin when it
//! writes, and a path that names one of our routes, never a file.

use std::collections::BTreeMap;
use std::net::IpAddr;

/// The longest request target accepted.
pub const MAX_TARGET: usize = 4096;

/// A refused request: the status and the reason, sent as plain text.
#[derive(Debug, PartialEq)]
pub(crate) struct Refusal {
    pub status: u16,
    pub message: String,
}

pub(crate) fn refuse(status: u16, message: impl Into<String>) -> Refusal {
    Refusal {
        status,
        message: message.into(),
    }
}

/// The routes: the page, its API, its event stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Route {
    Page,
    Scene,
    Frame,
    Events,
    SavePng,
    SaveMesh,
}

impl Route {
    fn of(path: &str) -> Option<Route> {
        Some(match path {
            "/" => Route::Page,
            "/api/scene" => Route::Scene,
            "/api/frame" => Route::Frame,
            "/api/events" => Route::Events,
            "/api/save-png" => Route::SavePng,
            "/api/save-mesh" => Route::SaveMesh,
            _ => return None,
        })
    }

    /// Whether the route writes files (and so takes POST only).
    pub fn writes(self) -> bool {
        matches!(self, Route::SavePng | Route::SaveMesh)
    }
}

/// Who may talk to the server: the Host names it answers to, and the token.
pub(crate) struct Gate {
    pub token: String,
    pub port: u16,
    /// The address it is bound to, also accepted as a Host.
    pub host: IpAddr,
}

/// A checked request: its route and query parameters.
#[derive(Debug)]
pub(crate) struct Checked {
    pub route: Route,
    pub query: BTreeMap<String, String>,
}

impl Gate {
    /// Checks one request: `method`, the request target, and its Host
    /// and Origin headers.
    pub fn check(
        &self,
        method: &str,
        target: &str,
        host: Option<&str>,
        origin: Option<&str>,
    ) -> Result<Checked, Refusal> {
        if target.len() > MAX_TARGET {
            return Err(refuse(414, "the request target is too long"));
        }
        let host = host.ok_or_else(|| refuse(400, "the request has no Host header"))?;
        if !self.host_ok(host) {
            return Err(refuse(
                403,
                format!("Host `{host}` is not this preview's address: open the URL `blobtree view` printed"),
            ));
        }
        let (path, query) = target.split_once('?').unwrap_or((target, ""));
        // Nothing in a path reaches the file system; these are refused
        // outright so that no route could ever be mistaken for a file.
        if !path.starts_with('/')
            || path.contains("..")
            || path.contains('%')
            || path.contains('\\')
            || path.contains("//")
            || path.contains('\0')
        {
            return Err(refuse(
                400,
                format!("the path `{path}` is refused: the preview serves no files"),
            ));
        }
        let route = Route::of(path).ok_or_else(|| refuse(404, format!("no page `{path}` here")))?;
        let query = parse_query(query)?;
        if query.get("token") != Some(&self.token) {
            return Err(refuse(
                403,
                "a missing or wrong token: open the URL `blobtree view` printed, with its ?token=",
            ));
        }
        match (route.writes(), method) {
            (true, "POST") => {
                if let Some(o) = origin {
                    let own = o
                        .strip_prefix("http://")
                        .is_some_and(|h| h.eq_ignore_ascii_case(host));
                    if !own {
                        return Err(refuse(403, format!("Origin `{o}` may not save files here")));
                    }
                }
            }
            (true, _) => return Err(refuse(405, "saving takes POST")),
            (false, "GET" | "HEAD") => {}
            (false, _) => return Err(refuse(405, "this route takes GET")),
        }
        Ok(Checked { route, query })
    }

    /// Host values the server answers to: its address or a loopback name,
    /// or any IP address literal when bound to one that is not loopback (a
    /// DNS rebinding attack needs a name, not a literal). The port is not
    /// checked: `ssh -L 9000:127.0.0.1:8080` sends port 9000.
    fn host_ok(&self, host: &str) -> bool {
        let Some((name, port)) = host.rsplit_once(':') else {
            return false;
        };
        if port.parse::<u16>().is_err() {
            return false;
        }
        let name = name.trim_start_matches('[').trim_end_matches(']');
        if name.eq_ignore_ascii_case("localhost") {
            return true;
        }
        match name.parse::<IpAddr>() {
            Ok(ip) => ip == self.host || ip.is_loopback() || !self.host.is_loopback(),
            Err(_) => false,
        }
    }
}

/// `a=1&b=x%20y` as a map; a repeated or undecodable parameter is refused.
fn parse_query(q: &str) -> Result<BTreeMap<String, String>, Refusal> {
    let mut out = BTreeMap::new();
    for part in q.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = part.split_once('=').unwrap_or((part, ""));
        let (k, v) = (decode(k)?, decode(v)?);
        if out.insert(k.clone(), v).is_some() {
            return Err(refuse(400, format!("parameter `{k}` is given twice")));
        }
    }
    Ok(out)
}

/// Percent-decoding (and `+` as a space) into UTF-8.
fn decode(s: &str) -> Result<String, Refusal> {
    let bad = || refuse(400, "a parameter is not valid percent-encoded UTF-8");
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                let hex = s.get(i + 1..i + 3).ok_or_else(bad)?;
                out.push(u8::from_str_radix(hex, 16).map_err(|_| bad())?);
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).map_err(|_| bad())
}

/// Typed access to checked parameters, each refused with a clear 400.
pub(crate) struct Params<'a>(pub &'a BTreeMap<String, String>);

impl Params<'_> {
    /// An integer in `lo..=hi`, `default` when absent.
    pub fn int(&self, key: &str, lo: u32, hi: u32, default: u32) -> Result<u32, Refusal> {
        let Some(v) = self.0.get(key) else {
            return Ok(default);
        };
        match v.parse::<u64>() {
            Ok(n) if (u64::from(lo)..=u64::from(hi)).contains(&n) => Ok(n as u32),
            _ => Err(refuse(
                400,
                format!("{key} = `{v}`: expected a whole number from {lo} to {hi}"),
            )),
        }
    }

    /// Finite numbers separated by commas, `n` of them or `n + optional`.
    pub fn numbers(
        &self,
        key: &str,
        n: usize,
        optional: usize,
    ) -> Result<Option<Vec<f64>>, Refusal> {
        let Some(v) = self.0.get(key) else {
            return Ok(None);
        };
        let nums: Option<Vec<f64>> = v
            .split(',')
            .map(|x| x.trim().parse::<f64>().ok().filter(|f| f.is_finite()))
            .collect();
        match nums {
            Some(x) if (n..=n + optional).contains(&x.len()) => Ok(Some(x)),
            _ => Err(refuse(
                400,
                format!("{key} = `{v}`: expected {n} finite numbers separated by commas"),
            )),
        }
    }

    /// One of `choices`, the first when absent.
    pub fn choice<'c>(&self, key: &str, choices: &[&'c str]) -> Result<&'c str, Refusal> {
        let Some(v) = self.0.get(key) else {
            return Ok(choices[0]);
        };
        choices.iter().find(|c| **c == v).copied().ok_or_else(|| {
            refuse(
                400,
                format!("{key} = `{v}`: expected one of {}", choices.join(", ")),
            )
        })
    }

    /// A page's id: 1 to 64 letters, digits, `-` or `_`.
    pub fn page(&self) -> Result<String, Refusal> {
        let v = self.0.get("page").map_or("", String::as_str);
        let ok = (1..=64).contains(&v.len())
            && v.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_');
        if ok {
            Ok(v.to_string())
        } else {
            Err(refuse(
                400,
                "page: expected an id of 1 to 64 letters, digits, - or _",
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gate() -> Gate {
        Gate {
            token: "t0k".into(),
            port: 8080,
            host: "127.0.0.1".parse().unwrap(),
        }
    }

    #[test]
    fn hosts_tokens_paths_origins() {
        let g = gate();
        let ok = |t: &str| g.check("GET", t, Some("127.0.0.1:8080"), None);
        assert_eq!(ok("/?token=t0k").unwrap().route, Route::Page);
        assert_eq!(ok("/").unwrap_err().status, 403, "no token");
        assert_eq!(ok("/?token=bad").unwrap_err().status, 403);
        for t in [
            "/../etc/passwd?token=t0k",
            "/%2e%2e/x?token=t0k",
            "//etc/passwd?token=t0k",
            "/a\\b?token=t0k",
        ] {
            assert_eq!(ok(t).unwrap_err().status, 400, "{t}");
        }
        assert_eq!(ok("/etc/passwd?token=t0k").unwrap_err().status, 404);
        assert_eq!(ok("/?token=t0k&token=t0k").unwrap_err().status, 400);
        let host = |h| {
            g.check("GET", "/?token=t0k", Some(h), None)
                .map(|c| c.route)
        };
        assert!(host("localhost:8080").is_ok());
        assert!(host("[::1]:8080").is_ok());
        assert_eq!(host("evil.example:8080").unwrap_err().status, 403);
        assert!(host("127.0.0.1:9999").is_ok(), "a forwarded port");
        assert_eq!(host("127.0.0.1").unwrap_err().status, 403);
        assert_eq!(host("localhost.evil.example:8080").unwrap_err().status, 403);
        assert_eq!(host("192.168.1.5:8080").unwrap_err().status, 403);
        let save = |o| g.check("POST", "/api/save-png?token=t0k", Some("127.0.0.1:8080"), o);
        assert!(save(None).is_ok());
        assert!(save(Some("http://127.0.0.1:8080")).is_ok());
        assert_eq!(save(Some("http://evil.example")).unwrap_err().status, 403);
        let get_save = g.check(
            "GET",
            "/api/save-png?token=t0k",
            Some("127.0.0.1:8080"),
            None,
        );
        assert_eq!(get_save.unwrap_err().status, 405);
    }

    #[test]
    fn any_address_literal_when_bound_wide() {
        let g = Gate {
            host: "0.0.0.0".parse().unwrap(),
            ..gate()
        };
        assert!(g
            .check("GET", "/?token=t0k", Some("192.168.1.5:8080"), None)
            .is_ok());
        assert!(g
            .check("GET", "/?token=t0k", Some("evil.example:8080"), None)
            .is_err());
    }

    #[test]
    fn parameters() {
        let q = parse_query("w=800&cam=1,2,3&view=normals&s=a%20b+c").unwrap();
        let p = Params(&q);
        assert_eq!(p.int("w", 1, 8192, 5).unwrap(), 800);
        assert_eq!(p.int("h", 1, 8192, 5).unwrap(), 5);
        assert_eq!(q["s"], "a b c");
        assert_eq!(
            p.numbers("cam", 3, 0).unwrap().unwrap(),
            vec![1.0, 2.0, 3.0]
        );
        assert_eq!(p.choice("view", &["shaded", "normals"]).unwrap(), "normals");
        let q = parse_query("w=9000&cam=1,NaN,3&samples=257").unwrap();
        let p = Params(&q);
        assert!(p.int("w", 1, 8192, 5).unwrap_err().message.contains("8192"));
        assert!(p.numbers("cam", 3, 0).is_err());
        assert!(p.int("samples", 1, 256, 1).is_err());
        assert!(parse_query("a=%zz").is_err());
    }
}
