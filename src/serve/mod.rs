//! The playground: a local web page where an author edits rules with live
//! diagnostics, picks or uploads a map, solves it with the native engine and
//! sees the fused and derived maps side by side, the per-rule figures and each
//! cell's explanation (the text of `gridlore explain --cell`).
//!
//! [`run`] serves it over HTTP/1 on a small tokio runtime. The engine is
//! CPU-bound and runs on blocking threads, one solve at a time; a failing
//! request (a program with errors, a bad or oversized map, a panic in the
//! engine) answers a JSON error that the page shows, and the server goes on.
//!
//! | request | answer |
//! |---|---|
//! | `GET /` (and `/app.js`, `/style.css`) | the page |
//! | `GET /api/state` | the example maps and rule programs, the limits |
//! | `POST /api/check` `{"rules": TEXT}` | the diagnostics, as `gridlore check --format json` |
//! | `POST /api/maps?name=FILE` (the file's bytes) | the map read, by the format of `FILE`'s extension |
//! | `GET /api/maps/ID/fused.png` | the map, one pixel per cell |
//! | `POST /api/solve` `{"map": ID, "rules": TEXT}` | the derivation's figures, as `gridlore solve --json` |
//! | `GET /api/solves/ID/derived.png` | the derived map, one pixel per cell |
//! | `GET /api/solves/ID/explain?x=X&y=Y` | the cell's explanation, as `gridlore explain --cell X,Y` |
//!
//! Every request passes a guard first: only the playground's own page, on
//! `localhost` or an IP address, is answered (no other site's page, no DNS
//! rebinding), and a page's program may include only the shipped programs
//! ([`crate::check::Includes::Builtin`]): the server reads no file a request names.

mod api;
mod examples;
mod guard;
mod page;
mod routes;
mod store;

use crate::format::{AnyMap, ReadOptions};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::time::Duration;

/// The default of [`Options::max_cells`]: maps above a million cells are refused.
pub const DEFAULT_MAX_CELLS: u64 = 1_000_000;

/// The default of [`Options::timeout`]: a solve stops after a minute with the best map found.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(60);

/// The largest request body (an uploaded map): a million-cell `.npy` of float64 masses takes 32 MiB.
pub const MAX_BODY_BYTES: usize = 64 << 20;

/// How the playground runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// The address to listen on; the loopback address by default, so only this machine reaches it.
    pub host: IpAddr,
    /// The port; 0 picks a free one.
    pub port: u16,
    /// Maps with more cells than this are refused (uploads, and the map given at the start).
    pub max_cells: u64,
    /// Each solve stops after this long and keeps the best map found (marked not proven optimal).
    pub timeout: Option<Duration>,
    /// The memory limit of a solve ([`crate::DeriveOptions::memory_limit`]).
    pub memory_limit: Option<u64>,
    /// Worker threads of a solve (0: one per core).
    pub threads: usize,
    /// How uploaded maps are read (a ROS map's ambiguous cells).
    pub read: ReadOptions,
    /// A map to start with, before the shipped examples, with its name (`gridlore serve MAP`).
    pub map: Option<(String, AnyMap)>,
    /// Host names the server answers besides `localhost` and IP addresses (`--allow-host`): requests naming any other
    /// host are refused, which defeats DNS rebinding.
    pub allowed_hosts: Vec<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 8080,
            max_cells: DEFAULT_MAX_CELLS,
            timeout: Some(DEFAULT_TIMEOUT),
            memory_limit: None,
            threads: 0,
            read: ReadOptions::default(),
            map: None,
            allowed_hosts: Vec::new(),
        }
    }
}

/// Why the playground could not start or stopped.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ServeError {
    /// The map given at the start has more cells than [`Options::max_cells`].
    #[error("{0}")]
    #[diagnostic(code(gridlore::serve::map_too_large), help("raise --max-cells, or give a smaller map"))]
    TooLarge(String),
    /// The address cannot be listened on (taken, or not this machine's).
    #[error("cannot listen on {addr}: {error}")]
    #[diagnostic(code(gridlore::serve::bind), help("choose another --port (0 picks a free one) or --host"))]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// What the system said.
        error: std::io::Error,
    },
    /// The runtime could not start, or serving failed.
    #[error("the playground's server failed: {0}")]
    #[diagnostic(code(gridlore::serve::io))]
    Io(#[from] std::io::Error),
}

/// Serves the playground until the process ends; `listening` is called with the bound address
/// once connections are accepted (to print the URL).
///
/// # Errors
/// [`ServeError::TooLarge`] when the starting map is above the cell limit, [`ServeError::Bind`] when the address
/// cannot be listened on, [`ServeError::Io`] when the runtime cannot start or serving fails.
pub fn run(options: Options, listening: impl FnOnce(SocketAddr)) -> Result<(), ServeError> {
    let state = routes::State::new(&options).map_err(ServeError::TooLarge)?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        // The engine's work: one solve at a time holds the engine, explanations and checks beside it.
        .max_blocking_threads(8)
        // The checker recurses over expressions (bounded by the parser's limits, `parse::depth`): room for the
        // deepest with a wide margin, as on a main thread.
        .thread_stack_size(8 << 20)
        .build()?;
    runtime.block_on(async move {
        let addr = SocketAddr::new(options.host, options.port);
        let listener = tokio::net::TcpListener::bind(addr).await.map_err(|error| ServeError::Bind { addr, error })?;
        listening(listener.local_addr()?);
        axum::serve(listener, routes::router(state)).await?;
        Ok(())
    })
}

/// The playground's routes called in-process, without a socket: every request goes through the same guard and
/// handlers as over HTTP (for tests and the fuzzer).
pub struct InProcess {
    router: axum::Router,
    runtime: tokio::runtime::Runtime,
}

impl InProcess {
    /// The playground of `options`, ready for requests.
    ///
    /// # Errors
    /// As [`run`], but for binding.
    pub fn new(options: &Options) -> Result<InProcess, ServeError> {
        let state = routes::State::new(options).map_err(ServeError::TooLarge)?;
        let runtime = tokio::runtime::Builder::new_current_thread().thread_stack_size(8 << 20).build()?;
        Ok(InProcess { router: routes::router(state), runtime })
    }

    /// One request: `method` and `uri` (path and query), the headers, the body; the answer's status and body. A
    /// request that is not HTTP (a bad method or URI) is answered 400 here.
    pub fn call(&self, method: &str, uri: &str, headers: &[(&str, &str)], body: Vec<u8>) -> (u16, Vec<u8>) {
        use tower::ServiceExt;
        let mut request = axum::http::Request::builder().method(method).uri(uri);
        for (name, value) in headers {
            request = request.header(*name, *value);
        }
        let Ok(request) = request.body(axum::body::Body::from(body)) else {
            return (400, b"not an HTTP request".to_vec());
        };
        let router = self.router.clone();
        self.runtime.block_on(async move {
            let Ok(response) = router.oneshot(request).await;
            let status = response.status().as_u16();
            let bytes = axum::body::to_bytes(response.into_body(), usize::MAX).await.map(|b| b.to_vec());
            (status, bytes.unwrap_or_default())
        })
    }
}

/// The URL of the page at `addr`, as printed on start.
pub fn url(addr: SocketAddr) -> String {
    format!("http://{addr}/")
}
