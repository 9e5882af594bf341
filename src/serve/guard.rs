//! Whom the playground answers, checked before any route runs: what Jupyter's
//! and VS Code's local servers check.
//!
//! - The `Host` must be `localhost` (or a name under it), an IP address, or a
//!   name given with `--allow-host`: a page of another site that makes its
//!   name resolve to 127.0.0.1 (DNS rebinding) sends its own name, and is refused.
//! - An `Origin`, when the browser sends one, must be this server's own: a page
//!   of another site cannot drive it from the user's browser.
//! - A request that changes something (`POST`) must say `Content-Type:
//!   application/json` (uploads: `application/octet-stream`): a page of another
//!   site can only send those after a CORS preflight, which this server never
//!   answers, so it cannot send them at all.
//! - At most [`MAX_IN_FLIGHT`] requests, and [`MAX_UPLOADS_IN_FLIGHT`] uploads,
//!   are read at once; more are answered 503 at once instead of queueing
//!   their bodies in memory.

use super::api::ApiError;
use axum::extract::Request;
use axum::http::{header, HeaderMap, Method};
use axum::middleware::Next;
use axum::response::Response;
use std::net::IpAddr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Requests handled at once; more are refused with 503 until one ends.
pub const MAX_IN_FLIGHT: usize = 32;
/// Uploads (up to [`super::MAX_BODY_BYTES`] each) read at once.
pub const MAX_UPLOADS_IN_FLIGHT: usize = 2;
/// The largest body of a request that carries a program (`/api/check`, `/api/solve`): a rules program is a few
/// kilobytes, the shipped ones together under 40 KB.
pub const MAX_PROGRAM_BYTES: usize = 512 << 10;

/// What the guard knows: the names it accepts besides `localhost` and IP addresses, and the requests under way.
pub struct Guard {
    allowed_hosts: Vec<String>,
    in_flight: Counter,
    uploads: Counter,
}

impl Guard {
    /// A guard accepting `allowed_hosts` (lower case, without port) besides `localhost` and IP addresses.
    pub fn new(allowed_hosts: &[String]) -> Guard {
        Guard {
            allowed_hosts: allowed_hosts.iter().map(|h| h.to_ascii_lowercase()).collect(),
            in_flight: Counter::new(MAX_IN_FLIGHT),
            uploads: Counter::new(MAX_UPLOADS_IN_FLIGHT),
        }
    }

    /// Why `request` is refused, if it is: a foreign `Host` or `Origin`, or a `POST` of the wrong content type.
    pub fn refusal(&self, method: &Method, path: &str, headers: &HeaderMap) -> Option<ApiError> {
        let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
        let Some(host) = host else {
            return Some(ApiError::bad("the request has no `Host` header"));
        };
        if !self.host_allowed(host) {
            return Some(ApiError {
                help: Some(
                    "open the playground at the address `gridlore serve` printed, or start it with \
                     `--allow-host NAME` to reach it under another name"
                        .into(),
                ),
                ..ApiError::new(403, format!("the playground does not answer requests for the host `{}`", shown(host)))
            });
        }
        if let Some(origin) = headers.get(header::ORIGIN) {
            let own = format!("http://{host}");
            if !origin.to_str().is_ok_and(|o| o.eq_ignore_ascii_case(&own)) {
                let origin = shown(&String::from_utf8_lossy(origin.as_bytes()));
                return Some(ApiError::new(
                    403,
                    format!("the playground answers its own page only, not a page of `{origin}`"),
                ));
            }
        }
        if method == Method::POST {
            let wanted = if path == "/api/maps" { "application/octet-stream" } else { "application/json" };
            let given = headers.get(header::CONTENT_TYPE).and_then(|t| t.to_str().ok()).unwrap_or("");
            let essence = given.split(';').next().unwrap_or("").trim();
            if !essence.eq_ignore_ascii_case(wanted) {
                return Some(ApiError {
                    help: Some(format!("send the body with `Content-Type: {wanted}`, as the playground's page does")),
                    ..ApiError::new(415, format!("`POST {path}` takes `{wanted}`, not `{}`", shown(given)))
                });
            }
        }
        None
    }

    /// `localhost`, a name under it, an IP address (with or without a port), or an allowed name.
    fn host_allowed(&self, host: &str) -> bool {
        let name = match host.strip_prefix('[') {
            // `[::1]:8080`
            Some(rest) => return rest.split(']').next().is_some_and(|ip| ip.parse::<IpAddr>().is_ok()),
            None => match host.rsplit_once(':') {
                Some((name, port)) if port.bytes().all(|b| b.is_ascii_digit()) => name,
                _ => host,
            },
        };
        let name = name.to_ascii_lowercase();
        name == "localhost"
            || name.ends_with(".localhost")
            || name.parse::<IpAddr>().is_ok()
            || self.allowed_hosts.contains(&name)
    }
}

/// At most 60 characters of a header, for a message (a header can be kilobytes long).
fn shown(text: &str) -> String {
    const MOST: usize = 60;
    if text.chars().nth(MOST).is_some() {
        format!("{}…", text.chars().take(MOST).collect::<String>())
    } else {
        text.to_string()
    }
}

/// Requests under way, up to a limit.
struct Counter {
    count: Arc<AtomicUsize>,
    limit: usize,
}

/// One request counted, until dropped.
struct Ticket(Arc<AtomicUsize>);

impl Drop for Ticket {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

impl Counter {
    fn new(limit: usize) -> Counter {
        Counter { count: Arc::new(AtomicUsize::new(0)), limit }
    }

    /// A ticket, or `None` when `limit` requests are under way.
    fn take(&self) -> Option<Ticket> {
        let mut now = self.count.load(Ordering::Acquire);
        loop {
            if now >= self.limit {
                return None;
            }
            match self.count.compare_exchange(now, now + 1, Ordering::AcqRel, Ordering::Acquire) {
                Ok(_) => return Some(Ticket(Arc::clone(&self.count))),
                Err(seen) => now = seen,
            }
        }
    }
}

fn busy(what: &str) -> ApiError {
    ApiError {
        help: Some("try again in a moment".into()),
        ..ApiError::new(503, format!("the playground is busy with other {what}"))
    }
}

/// The middleware: refuses what [`Guard::refusal`] refuses, and requests past the limits, before the body is read.
pub async fn check(
    axum::extract::State(state): axum::extract::State<Arc<super::routes::State>>,
    request: Request,
    next: Next,
) -> Response {
    let guard = state.guard();
    if let Some(e) = guard.refusal(request.method(), request.uri().path(), request.headers()) {
        return super::routes::error(&e);
    }
    let Some(_ticket) = guard.in_flight.take() else {
        return super::routes::error(&busy("requests"));
    };
    let _upload = if request.uri().path() == "/api/maps" {
        match guard.uploads.take() {
            Some(t) => Some(t),
            None => return super::routes::error(&busy("uploads")),
        }
    } else {
        None
    };
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn headers(pairs: &[(header::HeaderName, &str)]) -> HeaderMap {
        let mut h = HeaderMap::new();
        for (name, value) in pairs {
            h.insert(name.clone(), HeaderValue::from_str(value).expect("header"));
        }
        h
    }

    #[test]
    fn hosts_are_localhost_ip_addresses_or_allowed_names() {
        let guard = Guard::new(&["Lab-PC".into()]);
        for ok in
            ["127.0.0.1:8080", "localhost:1", "LOCALHOST", "app.localhost:9", "[::1]:80", "10.0.0.7", "lab-pc:8080"]
        {
            assert!(guard.host_allowed(ok), "{ok}");
        }
        for bad in ["evil.example:8080", "127.0.0.1.evil.example", "localhost.evil.example", "[evil]:80", "lab-pc.evil"]
        {
            assert!(!guard.host_allowed(bad), "{bad}");
        }
    }

    #[test]
    fn foreign_origins_and_simple_content_types_are_refused() {
        let guard = Guard::new(&[]);
        let json = (header::CONTENT_TYPE, "application/json");
        let host = (header::HOST, "127.0.0.1:8080");
        let status = |method: Method, path: &str, h: HeaderMap| guard.refusal(&method, path, &h).map(|e| e.status);
        assert_eq!(status(Method::POST, "/api/check", headers(&[host.clone(), json.clone()])), None);
        assert_eq!(
            status(
                Method::POST,
                "/api/check",
                headers(&[host.clone(), json.clone(), (header::ORIGIN, "http://127.0.0.1:8080")])
            ),
            None
        );
        assert_eq!(
            status(
                Method::POST,
                "/api/check",
                headers(&[host.clone(), json.clone(), (header::ORIGIN, "https://evil.example")])
            ),
            Some(403)
        );
        assert_eq!(status(Method::GET, "/api/state", headers(&[host.clone(), (header::ORIGIN, "null")])), Some(403));
        assert_eq!(
            status(Method::POST, "/api/check", headers(&[host.clone(), (header::CONTENT_TYPE, "text/plain")])),
            Some(415)
        );
        assert_eq!(status(Method::POST, "/api/solve", headers(std::slice::from_ref(&host))), Some(415));
        assert_eq!(status(Method::POST, "/api/maps", headers(&[host.clone(), json])), Some(415));
        assert_eq!(
            status(
                Method::POST,
                "/api/maps",
                headers(&[host.clone(), (header::CONTENT_TYPE, "application/octet-stream")])
            ),
            None
        );
        assert_eq!(status(Method::GET, "/", headers(&[(header::HOST, "evil.example")])), Some(403));
        assert_eq!(status(Method::GET, "/", HeaderMap::new()), Some(400));
    }

    #[test]
    fn counters_refuse_past_their_limit_and_free_on_drop() {
        let counter = Counter::new(2);
        let a = counter.take().expect("first");
        let _b = counter.take().expect("second");
        assert!(counter.take().is_none());
        drop(a);
        assert!(counter.take().is_some());
    }
}
