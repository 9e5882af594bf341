//! The HTTP side: the router, the shared state and one handler per request.
//! Every handler answers JSON (or a picture, or the page); the engine's work
//! runs on a blocking thread, and a panic there becomes a 500 answer.

use super::api::{self, ApiError, Limits};
use super::examples;
use super::guard::{self, Guard};
use super::page;
use super::store::Store;
use super::Options;
use crate::format::ReadOptions;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path, RawQuery};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use serde_json::{json, Value};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

/// What every request shares.
pub struct State {
    store: Mutex<Store>,
    /// Held by a solve: one at a time, so that solves do not share the cores.
    engine: Mutex<()>,
    read: ReadOptions,
    max_cells: u64,
    limits: Limits,
    /// The map the page starts with.
    first_map: String,
    /// Whom the server answers.
    guard: Guard,
}

/// A lock, also after a panic while it was held (the store stays consistent: every change is one push or pop).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl State {
    /// The state with the shipped examples read, and the map of `options` first.
    ///
    /// # Errors
    /// The message when the map of `options` is above the cell limit, or an example cannot be read.
    pub fn new(options: &Options) -> Result<Arc<State>, String> {
        let mut maps = Vec::new();
        if let Some((name, map)) = &options.map {
            if let Some(message) = api::above_limit(name, map, options.max_cells) {
                return Err(message);
            }
            let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
            let m = api::loaded(format!("start-{base}"), base.to_string(), map.clone()).map_err(|e| e.message)?;
            maps.push(Arc::new(m));
        }
        for e in &examples::MAPS {
            let mut m = api::read_map(e.name, e.bytes, &options.read, u64::MAX).map_err(|e| e.message)?;
            // `--max-cells` holds for the shipped maps too.
            if u64::from(m.map.width()) * u64::from(m.map.height()) > options.max_cells {
                continue;
            }
            m.rules = Some(e.rules);
            maps.push(Arc::new(m));
        }
        let first_map = maps.first().map(|m| m.id.clone()).unwrap_or_default();
        Ok(Arc::new(State {
            store: Mutex::new(Store::new(maps)),
            engine: Mutex::new(()),
            read: options.read,
            max_cells: options.max_cells,
            limits: Limits { timeout: options.timeout, memory_limit: options.memory_limit, threads: options.threads },
            first_map,
            guard: Guard::new(&options.allowed_hosts),
        }))
    }

    /// Whom the server answers.
    pub fn guard(&self) -> &Guard {
        &self.guard
    }
}

/// The routes.
pub fn router(state: Arc<State>) -> Router {
    Router::new()
        .route("/", get(|| async { asset("text/html; charset=utf-8", page::INDEX) }))
        .route("/app.js", get(|| async { asset("text/javascript; charset=utf-8", page::SCRIPT) }))
        .route("/style.css", get(|| async { asset("text/css; charset=utf-8", page::STYLE) }))
        .route("/api/state", get(state_json))
        .route("/api/check", post(check).layer(DefaultBodyLimit::max(guard::MAX_PROGRAM_BYTES)))
        .route("/api/maps", post(upload))
        .route("/api/maps/{id}/fused.png", get(fused_picture))
        .route("/api/solve", post(solve).layer(DefaultBodyLimit::max(guard::MAX_PROGRAM_BYTES)))
        .route("/api/solves/{id}/derived.png", get(derived_picture))
        .route("/api/solves/{id}/explain", get(explain))
        .fallback(|| async { error(&ApiError::gone("no such page or request")) })
        .layer(DefaultBodyLimit::max(super::MAX_BODY_BYTES))
        .layer(axum::middleware::from_fn_with_state(Arc::clone(&state), guard::check))
        .with_state(state)
}

type Shared = axum::extract::State<Arc<State>>;

fn asset(kind: &'static str, text: &'static str) -> Response {
    ([(header::CONTENT_TYPE, kind), (header::CACHE_CONTROL, "no-cache")], text).into_response()
}

fn json_response(status: StatusCode, value: &Value) -> Response {
    let body = serde_json::to_vec(value).unwrap_or_default();
    (status, [(header::CONTENT_TYPE, "application/json"), (header::CACHE_CONTROL, "no-store")], body).into_response()
}

fn ok(value: &Value) -> Response {
    json_response(StatusCode::OK, value)
}

/// The answer of a failed request: its status, and its JSON.
pub(super) fn error(e: &ApiError) -> Response {
    json_response(StatusCode::from_u16(e.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR), &e.to_json())
}

fn picture(bytes: Vec<u8>) -> Response {
    ([(header::CONTENT_TYPE, "image/png"), (header::CACHE_CONTROL, "no-store")], bytes).into_response()
}

/// Runs the engine's `work` on a blocking thread; a panic there is a 500 answer, not a dead server.
async fn blocking<T: Send + 'static>(
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    match tokio::task::spawn_blocking(work).await {
        Ok(result) => result,
        Err(e) => {
            let why = match e.try_into_panic() {
                Ok(payload) => payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic".into()),
                Err(e) => e.to_string(),
            };
            Err(ApiError::new(500, format!("the engine failed on this request (a bug in gridlore): {why}")))
        }
    }
}

/// The JSON body of a request, or a 400 saying what is wrong with it.
fn body<T: serde::de::DeserializeOwned>(bytes: Result<Bytes, BytesRejection>) -> Result<T, ApiError> {
    let bytes = bytes.map_err(too_large)?;
    serde_json::from_slice(&bytes).map_err(|e| ApiError::bad(format!("the request is not the JSON expected: {e}")))
}

fn too_large(e: BytesRejection) -> ApiError {
    ApiError::new(e.status().as_u16(), format!("the request was not read: {}", e.body_text()))
}

/// The value of `key` in a query string (`a=1&b=2`), percent-decoded.
fn query_value(query: Option<&str>, key: &str) -> Option<String> {
    query?.split('&').filter_map(|pair| pair.split_once('=')).find(|(k, _)| *k == key).map(|(_, v)| percent_decode(v))
}

fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let hex = |b: u8| (b as char).to_digit(16);
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let escaped = match bytes.get(i..i + 3) {
            Some([b'%', a, b]) => hex(*a).zip(hex(*b)).map(|(a, b)| (a * 16 + b) as u8),
            _ => None,
        };
        match (escaped, bytes[i]) {
            (Some(byte), _) => {
                out.push(byte);
                i += 3;
            }
            (None, b'+') => {
                out.push(b' ');
                i += 1;
            }
            (None, b) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

async fn state_json(axum::extract::State(state): Shared) -> Response {
    let store = lock(&state.store);
    let maps: Vec<Value> = store.examples().iter().map(|m| api::map_json(m)).collect();
    let legend: Vec<Value> = crate::render::legend::states()
        .iter()
        .map(|e| {
            let [r, g, b] = e.colour;
            json!({ "colour": format!("#{r:02x}{g:02x}{b:02x}"), "label": e.label })
        })
        .collect();
    let rules: Vec<Value> = examples::RULES.iter().map(|r| json!({ "name": r.name, "text": r.text })).collect();
    ok(&json!({
        "version": env!("CARGO_PKG_VERSION"),
        "maps": maps,
        "first_map": state.first_map,
        "rules": rules,
        "legend": legend,
        "rules_name": api::RULES_NAME,
        "max_cells": state.max_cells,
        "max_upload_bytes": super::MAX_BODY_BYTES,
        "timeout_seconds": state.limits.timeout.map(|t| t.as_secs_f64()),
    }))
}

#[derive(serde::Deserialize)]
struct CheckRequest {
    rules: String,
}

async fn check(bytes: Result<Bytes, BytesRejection>) -> Response {
    let result = async {
        let request: CheckRequest = body(bytes)?;
        blocking(move || Ok(api::check(&request.rules))).await
    }
    .await;
    match result.and_then(|report| serde_json::to_value(report).map_err(|e| ApiError::new(500, e.to_string()))) {
        Ok(value) => ok(&value),
        Err(e) => error(&e),
    }
}

async fn upload(
    axum::extract::State(state): Shared,
    RawQuery(query): RawQuery,
    bytes: Result<Bytes, BytesRejection>,
) -> Response {
    let result = async {
        let name = query_value(query.as_deref(), "name")
            .ok_or_else(|| ApiError::bad("say the file's name: POST /api/maps?name=FILE"))?;
        let bytes = bytes.map_err(too_large)?;
        let worker = Arc::clone(&state);
        let mut map = blocking(move || api::read_map(&name, &bytes, &worker.read, worker.max_cells)).await?;
        let mut store = lock(&state.store);
        map.id = format!("upload-{}", store.next_id());
        let map = Arc::new(map);
        store.add_upload(Arc::clone(&map));
        Ok(api::map_json(&map))
    }
    .await;
    match result {
        Ok(value) => ok(&value),
        Err(e) => error(&e),
    }
}

async fn fused_picture(axum::extract::State(state): Shared, Path(id): Path<String>) -> Response {
    match lock(&state.store).map(&id) {
        Some(m) => picture(m.picture.clone()),
        None => error(&ApiError::gone(format!("no map `{id}` (uploads are kept a while only: upload it again)"))),
    }
}

#[derive(serde::Deserialize)]
struct SolveRequest {
    map: String,
    rules: String,
}

async fn solve(axum::extract::State(state): Shared, bytes: Result<Bytes, BytesRejection>) -> Response {
    let result = async {
        let request: SolveRequest = body(bytes)?;
        let map = lock(&state.store)
            .map(&request.map)
            .ok_or_else(|| ApiError::gone(format!("no map `{}` (upload it again)", request.map)))?;
        let worker = Arc::clone(&state);
        let solved = blocking(move || {
            let _engine = lock(&worker.engine);
            api::solve(map, &request.rules, &worker.limits)
        })
        .await?;
        let mut store = lock(&state.store);
        let id = store.next_id();
        let value = api::solved_json(id, &solved);
        store.add_solve(id, Arc::new(solved));
        Ok(value)
    }
    .await;
    match result {
        Ok(value) => ok(&value),
        Err(e) => error(&e),
    }
}

fn solve_id(state: &State, id: &str) -> Result<Arc<super::store::Solved>, ApiError> {
    id.parse::<u64>()
        .ok()
        .and_then(|n| lock(&state.store).solve(n))
        .ok_or_else(|| ApiError::gone(format!("no solve `{id}` (only the latest few are kept: solve again)")))
}

async fn derived_picture(axum::extract::State(state): Shared, Path(id): Path<String>) -> Response {
    match solve_id(&state, &id) {
        Ok(s) => picture(s.picture.clone()),
        Err(e) => error(&e),
    }
}

async fn explain(axum::extract::State(state): Shared, Path(id): Path<String>, RawQuery(query): RawQuery) -> Response {
    let result = async {
        let solved = solve_id(&state, &id)?;
        let coordinate = |key: &str| {
            let text = query_value(query.as_deref(), key).unwrap_or_default();
            text.parse::<u32>().map_err(|_| ApiError::bad(format!("`{key}={text}` is not a cell coordinate")))
        };
        let (x, y) = (coordinate("x")?, coordinate("y")?);
        blocking(move || api::explain(&solved, x, y)).await
    }
    .await;
    match result {
        Ok(value) => ok(&value),
        Err(e) => error(&e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_values_are_decoded() {
        assert_eq!(query_value(Some("name=a%20b.map&x=1"), "name").as_deref(), Some("a b.map"));
        assert_eq!(query_value(Some("x=1&y=2"), "y").as_deref(), Some("2"));
        assert_eq!(query_value(Some("x=%zz%"), "x").as_deref(), Some("%zz%"));
        assert_eq!(query_value(Some("x=%4"), "x").as_deref(), Some("%4"));
        assert_eq!(query_value(None, "x"), None);
    }

    #[test]
    fn a_panic_in_the_engine_is_a_500_answer() {
        let runtime = tokio::runtime::Builder::new_current_thread().build().expect("runtime");
        let answer: Result<(), ApiError> = runtime.block_on(blocking(|| panic!("boom")));
        let e = answer.expect_err("an error");
        assert_eq!(e.status, 500);
        assert!(e.message.ends_with("(a bug in gridlore): boom"), "{}", e.message);
        // And the runtime goes on serving.
        assert_eq!(runtime.block_on(blocking(|| Ok(7))).ok(), Some(7));
    }
}
