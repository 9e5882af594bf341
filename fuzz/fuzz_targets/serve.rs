//! The playground's request handling, in-process: any request line, headers and body (an upload of any bytes
//! under any name) is answered, never with a panic, and the playground answers its own page afterwards.
//! Input: one byte choosing the route, one choosing the headers, then the body (for an upload: a file name up
//! to the first NUL, then the file's bytes).
#![no_main]

use gridlore::serve::{InProcess, Options};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn playground() -> &'static InProcess {
    static ONE: OnceLock<InProcess> = OnceLock::new();
    ONE.get_or_init(|| {
        let options = Options {
            max_cells: 20_000,
            timeout: Some(std::time::Duration::from_secs(2)),
            threads: 1,
            ..Options::default()
        };
        InProcess::new(&options).expect("the playground starts")
    })
}

const ROUTES: &[(&str, &str)] = &[
    ("POST", "/api/check"),
    ("POST", "/api/solve"),
    ("POST", "/api/maps?name="),
    ("GET", "/api/state"),
    ("GET", "/api/solves/1/explain?"),
    ("GET", "/api/maps/"),
    ("GET", "/"),
];

fuzz_target!(|data: &[u8]| {
    let [route, headers, body @ ..] = data else { return };
    let (method, path) = ROUTES[*route as usize % ROUTES.len()];
    let mut uri = path.to_string();
    let mut body = body.to_vec();
    if path.ends_with('=') || path.ends_with('?') || path.ends_with('/') {
        // The first part of the body goes into the URI: a file name, a query, a map id.
        let cut = body.iter().position(|&b| b == 0).unwrap_or(body.len());
        let part: String =
            String::from_utf8_lossy(&body[..cut]).chars().filter(|c| !c.is_control() && *c != ' ').collect();
        uri.push_str(&part);
        body.drain(..(cut + 1).min(body.len()));
    }
    let kind = if path.starts_with("/api/maps") { "application/octet-stream" } else { "application/json" };
    let head: Vec<(&str, &str)> = match headers % 4 {
        0 => vec![("host", "127.0.0.1:8080"), ("content-type", kind)],
        1 => vec![("host", "localhost"), ("content-type", kind), ("origin", "http://localhost")],
        2 => vec![("host", "evil.example"), ("content-type", kind)],
        _ => vec![("host", "127.0.0.1"), ("content-type", "text/plain")],
    };
    let (status, _) = playground().call(method, &uri, &head, body);
    assert_ne!(status, 500, "{method} {uri}");
    let (status, _) = playground().call("GET", "/api/state", &[("host", "127.0.0.1")], Vec::new());
    assert_eq!(status, 200);
});
