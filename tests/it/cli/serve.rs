//! `gridlore serve`, the playground, through its JSON API: the built server on port 0, asked
//! over plain HTTP/1 as the page asks it, and its answers compared with the commands'.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// A running `gridlore serve --port 0`, ended when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    fn start(args: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
            .arg("serve")
            .args(["--port", "0"])
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start gridlore serve");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("stdout")).read_line(&mut line).expect("the first line");
        let url = line.trim().strip_prefix("gridlore playground on http://").expect("the URL line");
        let addr = url.strip_suffix('/').expect("a URL ending in /").to_string();
        assert!(addr.starts_with("127.0.0.1:"), "{addr}: loopback by default");
        Server { child, addr }
    }

    /// One request; the status and the body.
    fn request(&self, method: &str, path: &str, body: &[u8]) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(&self.addr).expect("connect");
        stream.set_read_timeout(Some(Duration::from_secs(120))).expect("timeout");
        let head = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Length: {}\r\n\r\n",
            self.addr,
            body.len()
        );
        stream.write_all(head.as_bytes()).expect("send");
        stream.write_all(body).expect("send");
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).expect("answer");
        let split = answer.windows(4).position(|w| w == b"\r\n\r\n").expect("a header");
        let head = String::from_utf8_lossy(&answer[..split]).into_owned();
        let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).expect("a status");
        assert!(!head.to_ascii_lowercase().contains("transfer-encoding: chunked"), "{head}");
        (status, answer[split + 4..].to_vec())
    }

    fn json(&self, method: &str, path: &str, body: &[u8]) -> (u16, Value) {
        let (status, body) = self.request(method, path, body);
        (status, serde_json::from_slice(&body).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&body))))
    }

    fn solve(&self, map: &str, rules: &str) -> (u16, Value) {
        self.json("POST", "/api/solve", json!({ "map": map, "rules": rules }).to_string().as_bytes())
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn stdout(args: &[&str]) -> String {
    String::from_utf8(crate::support::cli::gridlore(args).stdout).expect("UTF-8")
}

#[test]
fn diagnostics_are_those_of_check_format_json() {
    let server = Server::start(&[]);
    let text = std::fs::read_to_string("tests/lang/err/unknown_state.rules").expect("fixture");
    let (status, report) = server.json("POST", "/api/check", json!({ "rules": text }).to_string().as_bytes());
    assert_eq!(status, 200);
    let cli: Value =
        serde_json::from_str(&stdout(&["check", "--format", "json", "tests/lang/err/unknown_state.rules"]))
            .expect("check's JSON");
    assert_eq!(report["errors"], 2);
    assert_eq!(report["file"], "playground.rules");
    let strip = |d: &Value| {
        let mut d = d.clone();
        d.as_object_mut().expect("object").remove("file");
        d
    };
    let ours: Vec<Value> = report["diagnostics"].as_array().expect("list").iter().map(strip).collect();
    let theirs: Vec<Value> = cli["diagnostics"].as_array().expect("list").iter().map(strip).collect();
    assert_eq!(ours, theirs);
    assert_eq!(ours[0]["code"], "gridlore::check::unknown_state");
    // A good program: no diagnostics.
    let (_, report) =
        server.json("POST", "/api/check", json!({ "rules": gridlore::OFFICE_RULES }).to_string().as_bytes());
    assert_eq!(report["errors"], 0);
    assert_eq!(report["diagnostics"], json!([]));
}

#[test]
fn a_solve_reports_what_solve_json_reports_and_its_picture() {
    let server = Server::start(&[]);
    let (status, solved) = server.solve("office.map", gridlore::OFFICE_RULES);
    assert_eq!(status, 200, "{solved}");
    let mut cli: Value = serde_json::from_str(&stdout(&["solve", "examples/office.map", "--json"])).expect("JSON");
    let mut ours = solved["summary"].clone();
    for v in [&mut cli, &mut ours] {
        v.as_object_mut().expect("object").remove("seconds");
    }
    assert_eq!(ours, cli);
    assert_eq!(ours["optimal"], true);
    assert!(solved["text"]
        .as_str()
        .expect("text")
        .contains("rule            instances  satisfied  falsified  weight lost"));
    // The derived picture is the PNG that `solve -o X.png` writes.
    let dir = tempfile::tempdir().expect("scratch");
    let png = dir.path().join("derived.png");
    stdout(&["solve", "examples/office.map", "-o", png.to_str().expect("path")]);
    let (status, bytes) = server.request("GET", solved["picture"].as_str().expect("path"), b"");
    assert_eq!(status, 200);
    assert_eq!(bytes, std::fs::read(&png).expect("the PNG"));
    let (status, fused) = server.request("GET", "/api/maps/office.map/fused.png", b"");
    assert_eq!(status, 200);
    let fused = image::load_from_memory(&fused).expect("a PNG").to_rgb8();
    assert_eq!(fused.dimensions(), (240, 180));
}

#[test]
fn explanations_are_the_text_of_explain_cell() {
    let server = Server::start(&[]);
    let rules = std::fs::read_to_string("rules/furniture.rules").expect("rules");
    let (status, solved) = server.solve("chairs.map", &rules);
    assert_eq!(status, 200, "{solved}");
    let id = &solved["id"];
    // Every cell of the small map, changed or not.
    let (w, h) = (solved["map"]["width"].as_u64().expect("w"), solved["map"]["height"].as_u64().expect("h"));
    assert_eq!((w, h), (14, 9));
    for (x, y) in [(4, 4), (0, 0), (13, 8), (10, 3), (11, 4)] {
        let (status, answer) = server.json("GET", &format!("/api/solves/{id}/explain?x={x}&y={y}"), b"");
        assert_eq!(status, 200, "{answer}");
        let cli = stdout(&[
            "explain",
            "examples/chairs.map",
            "--rules",
            "rules/furniture.rules",
            "--cell",
            &format!("{x},{y}"),
        ]);
        assert!(cli.starts_with(&format!("cell ({x},{y}):")), "{cli}");
        assert_eq!(answer["text"], cli, "cell ({x},{y})");
    }
    let (status, answer) = server.json("GET", &format!("/api/solves/{id}/explain?x=14&y=0"), b"");
    assert_eq!(status, 400);
    assert!(answer["error"].as_str().expect("message").contains("outside the map"), "{answer}");
    let (status, _) = server.json("GET", "/api/solves/999/explain?x=0&y=0", b"");
    assert_eq!(status, 404);
}

#[test]
fn maps_above_the_cell_limit_are_refused() {
    let server = Server::start(&["--max-cells", "1000"]);
    let office = std::fs::read("examples/office.map").expect("map");
    let (status, answer) = server.json("POST", "/api/maps?name=office.map", &office);
    assert_eq!(status, 413);
    assert_eq!(
        answer["error"],
        "`office.map` is 240 × 180 = 43200 cells, more than the playground's limit of 1000 cells"
    );
    // A small one is read, and solved.
    let road = std::fs::read("examples/road.map").expect("map");
    let (status, map) = server.json("POST", "/api/maps?name=dir%2Froad.map", &road);
    assert_eq!(status, 200, "{map}");
    assert_eq!(map["name"], "road.map");
    let (status, solved) =
        server.solve(map["id"].as_str().expect("id"), &std::fs::read_to_string("rules/roads.rules").expect("rules"));
    assert_eq!(status, 200, "{solved}");
    // A map given at the start is refused the same way, before the server starts.
    let out = crate::support::cli::gridlore(&["serve", "--port", "0", "--max-cells", "1000", "examples/office.map"]);
    assert_eq!(out.status.code(), Some(1));
    let text = crate::support::cli::flat_text(&out);
    assert!(text.contains("morethantheplayground'slimitof1000cells"), "{text}");
}

#[test]
fn bad_input_is_an_error_and_the_server_goes_on() {
    let server = Server::start(&[]);
    let (status, answer) = server.json("POST", "/api/maps?name=garbage.png", b"\x89PNG not really");
    assert_eq!(status, 400);
    let message = answer["error"].as_str().expect("message");
    assert!(message.contains("garbage.png") && !message.contains("/tmp"), "{message}");
    let (status, answer) = server.json("POST", "/api/maps?name=masses.npy", b"\x93NUMPY garbage");
    assert_eq!(status, 400, "{answer}");
    let (status, answer) = server.json("POST", "/api/maps?name=notes.txt", b"hello");
    assert_eq!(status, 400);
    assert!(answer["error"].as_str().expect("message").contains("notes.txt"), "{answer}");
    let (status, answer) = server.json("POST", "/api/maps?name=office.yaml", b"image: office.pgm\n");
    assert_eq!(status, 400);
    assert!(answer["help"].as_str().expect("help").contains("gridlore serve office.yaml"), "{answer}");
    let (status, _) = server.json("POST", "/api/maps", b"....\n");
    assert_eq!(status, 400, "no name");
    let (status, answer) = server.json("POST", "/api/solve", b"{not json");
    assert_eq!(status, 400);
    assert!(answer["error"].as_str().expect("message").contains("not the JSON expected"), "{answer}");
    let (status, answer) = server.solve("office.map", "rule r weight 1 { then cell(here) is emty }");
    assert_eq!(status, 400);
    assert_eq!(answer["error"], "the rules have 1 error");
    assert_eq!(answer["diagnostics"]["diagnostics"][0]["code"], "gridlore::check::unknown_state");
    let (status, _) = server.solve("upload-77", gridlore::OFFICE_RULES);
    assert_eq!(status, 404);
    let (status, answer) = server.json("GET", "/no/such/page", b"");
    assert_eq!(status, 404, "{answer}");
    // A hard rule the map contradicts is the engine's error, as a message.
    let hard = "rule never hard { then cell(here) is empty and cell(here) is occupied }";
    let (status, answer) = server.solve("fig1d.map", hard);
    assert_eq!(status, 400, "{answer}");
    assert!(answer["error"].is_string());
    // And after all of it, the server still answers.
    let (status, state) = server.json("GET", "/api/state", b"");
    assert_eq!(status, 200);
    assert_eq!(state["first_map"], "office.map");
    let (status, _) = server.solve("fig1d.map", gridlore::OFFICE_RULES);
    assert_eq!(status, 200);
    let (status, page) = server.request("GET", "/", b"");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<title>gridlore playground</title>"));
}

#[test]
fn a_map_given_at_the_start_comes_first() {
    let server = Server::start(&["examples/fig1/fused.npy"]);
    let (_, state) = server.json("GET", "/api/state", b"");
    assert_eq!(state["first_map"], "start-fused.npy");
    assert_eq!(state["maps"][0]["masses"], true);
    let rules = std::fs::read_to_string("rules/office-evidence.rules").expect("rules");
    let (status, solved) = server.solve("start-fused.npy", &rules);
    assert_eq!(status, 200, "{solved}");
    let cli: Value = serde_json::from_str(&stdout(&[
        "solve",
        "examples/fig1/fused.npy",
        "--rules",
        "rules/office-evidence.rules",
        "--json",
    ]))
    .expect("JSON");
    assert_eq!(solved["summary"]["falsified_weight"], cli["falsified_weight"]);
    assert_eq!(solved["summary"]["per_rule"], cli["per_rule"]);
}
