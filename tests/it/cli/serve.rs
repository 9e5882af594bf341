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
        // As the page sends them: JSON, and uploads as bytes.
        let kind = if path.starts_with("/api/maps") { "application/octet-stream" } else { "application/json" };
        let kind = if method == "POST" { format!("Content-Type: {kind}\r\n") } else { String::new() };
        self.raw(&format!("{method} {path} HTTP/1.1\r\nHost: {}\r\n{kind}", self.addr), body)
    }

    /// A request with the head lines `head` (each ending in CRLF), closed and sized here.
    fn raw(&self, head: &str, body: &[u8]) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(&self.addr).expect("connect");
        stream.set_read_timeout(Some(Duration::from_secs(120))).expect("timeout");
        let head = format!("{head}Connection: close\r\nContent-Length: {}\r\n\r\n", body.len());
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

/// The attacks of a web page the user visits, or of a client on the network: none reads a file of the
/// server's machine, none crashes it, and it answers its own page all along.
#[test]
fn hostile_requests_are_refused_and_the_server_goes_on() {
    let server = Server::start(&["--max-cells", "20000"]);
    let host = format!("Host: {}\r\n", server.addr);
    let check_body = |rules: &str| json!({ "rules": rules }).to_string();
    let error_of = |(status, body): (u16, Vec<u8>)| -> (u16, Value) {
        (status, serde_json::from_slice(&body).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&body))))
    };
    // A page of another site can send text/plain without a preflight: refused before the program is read.
    let body = check_body("include office\n");
    let (status, answer) = error_of(
        server.raw(&format!("POST /api/check HTTP/1.1\r\n{host}Content-Type: text/plain\r\n"), body.as_bytes()),
    );
    assert_eq!(status, 415, "{answer}");
    // A foreign Origin, or a Host that is another site's name resolved to us (DNS rebinding).
    let json_type = "Content-Type: application/json\r\n";
    let (status, _) = server.raw(
        &format!("POST /api/check HTTP/1.1\r\n{host}{json_type}Origin: https://evil.example\r\n"),
        body.as_bytes(),
    );
    assert_eq!(status, 403);
    let (status, answer) = error_of(server.raw("GET /api/state HTTP/1.1\r\nHost: evil.example:8080\r\n", b""));
    assert_eq!(status, 403, "{answer}");
    assert!(answer["help"].as_str().expect("help").contains("--allow-host"), "{answer}");
    // Its own page's origin is answered.
    let (status, _) = server.raw(
        &format!("POST /api/check HTTP/1.1\r\n{host}{json_type}Origin: http://{}\r\n", server.addr),
        body.as_bytes(),
    );
    assert_eq!(status, 200);
    // No file is read, nor its existence told: every path is the same refusal, a device or a FIFO too.
    let mut answers = Vec::new();
    for path in ["/etc/passwd", "/no/such/file", "/dev/zero", "../../../../etc/hostname", "Cargo.toml"] {
        let (status, report) =
            server.json("POST", "/api/check", check_body(&format!("include \"{path}\"\n")).as_bytes());
        assert_eq!(status, 200);
        assert_eq!(report["errors"], 1, "{report}");
        let d = &report["diagnostics"][0];
        assert_eq!(d["code"], "gridlore::check::include_not_allowed", "{report}");
        answers.push(d["message"].as_str().expect("message").replace(path, "PATH"));
    }
    assert!(answers.windows(2).all(|w| w[0] == w[1]), "{answers:?}");
    let (status, answer) = server.solve("road.map", "include \"/etc/passwd\"\n");
    assert_eq!(status, 400);
    assert_eq!(answer["diagnostics"]["diagnostics"][0]["code"], "gridlore::check::include_not_allowed");
    // A flat chain of 10,000 terms: a diagnostic with a span, not a stack overflow.
    let chain = format!(
        "rule r weight 1 {{ at uncertain when count(n in moore(1): fused(n) is empty) >= {} then cell(here) is empty }}",
        vec!["1"; 10_000].join("+")
    );
    let (status, report) = server.json("POST", "/api/check", check_body(&chain).as_bytes());
    assert_eq!(status, 200);
    assert_eq!(report["diagnostics"][0]["code"], "gridlore::parse::chain_too_long", "{report}");
    // A program of megabytes is refused unread, and nothing of it is echoed.
    let huge = check_body(&"a".repeat(3 << 20));
    let (status, answer) = server.request("POST", "/api/check", huge.as_bytes());
    assert_eq!(status, 413);
    assert!(answer.len() < 1000, "{} bytes answered", answer.len());
    // A word of a few hundred kilobytes is quoted cut.
    let (status, report) = server.json("POST", "/api/check", check_body(&"a".repeat(300_000)).as_bytes());
    assert_eq!(status, 200);
    let message = report["diagnostics"][0]["message"].as_str().expect("message");
    assert!(message.len() < 200 && message.contains("(a word of 300000 characters)"), "{message}");
    // A 2 KB PNG claiming 65535² 16-bit RGBA pixels: refused from its header.
    let bomb = std::fs::read("tests/bad/png_bomb.png").expect("fixture");
    let (status, answer) = server.json("POST", "/api/maps?name=bomb.png", &bomb);
    assert_eq!(status, 413, "{answer}");
    assert!(answer["error"].as_str().expect("message").contains("more than the limit of 20000 cells"), "{answer}");
    // `--max-cells` holds for the shipped maps too: the 240 × 180 office is not offered.
    let (_, state) = server.json("GET", "/api/state", b"");
    let names: Vec<&str> =
        state["maps"].as_array().expect("maps").iter().map(|m| m["id"].as_str().expect("id")).collect();
    assert!(!names.contains(&"office.map") && names.contains(&"road.map"), "{names:?}");
    // And after all of it the page is answered.
    let (status, solved) = server.solve("road.map", &std::fs::read_to_string("rules/roads.rules").expect("rules"));
    assert_eq!(status, 200, "{solved}");
}

#[test]
fn no_cell_limit_of_zero() {
    let out = crate::support::cli::gridlore(&["serve", "--port", "0", "--max-cells", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-cells"));
}

mod in_process {
    //! The routes called in-process with arbitrary bodies, uploads and headers (what `fuzz/fuzz_targets/serve.rs`
    //! does without end): never a 500 or a panic, and the page is answered afterwards.

    use gridlore::serve::{InProcess, Options};
    use proptest::prelude::*;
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

    fn body() -> impl Strategy<Value = Vec<u8>> {
        prop_oneof![
            prop::collection::vec(any::<u8>(), 0..300),
            "\\PC{0,200}".prop_map(|rules| serde_json::json!({ "rules": rules }).to_string().into_bytes()),
            ("\\PC{0,12}", "\\PC{0,200}")
                .prop_map(|(map, rules)| serde_json::json!({ "map": map, "rules": rules }).to_string().into_bytes()),
            Just(std::fs::read("examples/road.map").expect("map")),
            Just(std::fs::read("tests/bad/png_bomb.png").expect("bomb")),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

        #[test]
        fn any_request_is_answered_without_a_failure(
            route in 0usize..6,
            name in "[a-z._/%]{0,12}(\\.map|\\.png|\\.npy|\\.yaml|)",
            host in prop::sample::select(vec!["127.0.0.1:1", "localhost", "[::1]:9", "evil.example", ""]),
            origin in prop::sample::select(vec!["", "http://localhost", "null", "https://evil.example"]),
            kind in prop::sample::select(vec!["application/json", "application/octet-stream", "text/plain", ""]),
            body in body(),
        ) {
            let (method, uri) = match route {
                0 => ("POST", "/api/check".to_string()),
                1 => ("POST", "/api/solve".to_string()),
                2 => ("POST", format!("/api/maps?name={name}")),
                3 => ("GET", format!("/api/maps/{name}/fused.png")),
                4 => ("GET", format!("/api/solves/1/explain?x={}&y=0", name.len())),
                _ => ("GET", "/api/state".to_string()),
            };
            let mut headers = vec![("content-type", kind)];
            if !host.is_empty() {
                headers.push(("host", host));
            }
            if !origin.is_empty() {
                headers.push(("origin", origin));
            }
            let (status, answer) = playground().call(method, &uri, &headers, body);
            prop_assert!(status != 500, "{method} {uri}: {}", String::from_utf8_lossy(&answer));
            if !host.is_empty() && (host == "evil.example" || origin == "null" || origin.contains("evil")) {
                prop_assert_eq!(status, 403);
            }
            let (status, _) = playground().call("GET", "/api/state", &[("host", "127.0.0.1")], Vec::new());
            prop_assert_eq!(status, 200);
        }
    }
}
