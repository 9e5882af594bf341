//! Whole sessions: what an editor sends while a user opens, edits, navigates
//! and formats a rules file, and what the server must answer (exact values,
//! compared with `gridlore check --format json` and `gridlore fmt -`).

use super::client::Client;
use serde_json::{json, Value};
use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

/// The `file:` URI of a path, every byte but unreserved characters and `/` percent-encoded.
fn uri(path: &Path) -> String {
    let mut out = String::from("file://");
    for b in path.to_str().expect("UTF-8 path").bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn open(client: &mut Client, uri: &str, text: &str) -> Value {
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": uri, "languageId": "gridlore-rules", "version": 1, "text": text } }),
    );
    client.notification("textDocument/publishDiagnostics")
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": character } })
}

fn range(l0: u32, c0: u32, l1: u32, c1: u32) -> Value {
    json!({ "start": { "line": l0, "character": c0 }, "end": { "line": l1, "character": c1 } })
}

/// `gridlore check --format json FILE`'s document.
fn check_json(dir: &Path, file: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(["check", "--format", "json", file])
        .current_dir(dir)
        .output()
        .expect("run check");
    serde_json::from_slice(&out.stdout).expect("check's JSON")
}

/// `gridlore fmt -` of `text`.
fn fmt_output(text: &str) -> String {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run fmt");
    child.stdin.take().expect("stdin").write_all(text.as_bytes()).expect("write");
    let out = child.wait_with_output().expect("fmt output");
    assert!(out.status.success());
    String::from_utf8(out.stdout).expect("UTF-8")
}

const BROKEN: &str = "\
# Chairs: a Θ cell between two seen legs is a leg.
param w_wall: weight = 10 in 1..20
param free_share: ratio = 75%

stencil chair {
  \"LfL\"
  \"fff\"
}

rule leg weight w_wall {
  at uncertain
  for some p in placements(chair on L)
  when count(n in p.L: fused(n) is occupied) >= 1
  then cell(here) is occupied
}

rule free weight w_wall {
  when count(n in moore(1): fused(n) is empty) >= free_share
  then cell(here) is emty
}
";

/// One session through every capability, the document broken and then fixed.
#[test]
fn a_session_with_diagnostics_navigation_completion_formatting_and_symbols() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("chairs.rules");
    std::fs::write(&path, BROKEN).expect("write");
    let doc = uri(&path);
    let mut client = Client::start(dir.path());

    let capabilities = client.initialize(None);
    assert_eq!(capabilities["positionEncoding"], "utf-16");
    for provider in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "documentFormattingProvider",
        "documentSymbolProvider",
    ] {
        assert_eq!(capabilities[provider], true, "{provider}");
    }
    assert_eq!(capabilities["textDocumentSync"]["change"], 1);

    // The diagnostics of `check --format json`, in the protocol's 0-based positions.
    let published = open(&mut client, &doc, BROKEN);
    let checked = check_json(dir.path(), path.to_str().unwrap());
    assert_eq!(checked["errors"], 1);
    let record = &checked["diagnostics"][0];
    assert_eq!(published["uri"], doc);
    assert_eq!(published["version"], 1);
    let diagnostics = published["diagnostics"].as_array().expect("a list");
    assert_eq!(diagnostics.len(), 1);
    let d = &diagnostics[0];
    assert_eq!(d["code"], record["code"]);
    assert_eq!(d["code"], "gridlore::check::unknown_state");
    assert_eq!(d["message"], record["message"]);
    assert_eq!(d["message"], "unknown state `emty`");
    assert_eq!(d["severity"], 1);
    assert_eq!(d["source"], "gridlore");
    let line = record["line"].as_u64().unwrap() as u32 - 1;
    let (start, end) =
        (record["column"].as_u64().unwrap() as u32 - 1, record["end_column"].as_u64().unwrap() as u32 - 1);
    assert_eq!(d["range"], range(line, start, line, end));
    assert_eq!(d["range"], range(18, 21, 18, 25));
    assert_eq!(d["relatedInformation"][0]["message"], format!("help: {}", record["help"].as_str().unwrap()));

    // Hover on a use of `w_wall`: the program does not check, so the declaration as written.
    let hover = client.call("textDocument/hover", at(&doc, 9, 18));
    assert_eq!(
        hover["contents"]["value"],
        "```gridlore\nparam w_wall: weight = 10 in 1..20\n```\n\nParameter (the program does not check: the value as written)."
    );
    assert_eq!(hover["contents"]["kind"], "markdown");
    assert_eq!(hover["range"], range(9, 16, 9, 22));

    // Definition and references of the parameter.
    let definition = client.call("textDocument/definition", at(&doc, 16, 20));
    assert_eq!(definition, json!({ "uri": doc, "range": range(1, 6, 1, 12) }));
    let mut context = at(&doc, 9, 18);
    context["context"] = json!({ "includeDeclaration": true });
    let references = client.call("textDocument/references", context.clone());
    let ranges: Vec<&Value> = references.as_array().unwrap().iter().map(|l| &l["range"]).collect();
    assert_eq!(ranges, [&range(1, 6, 1, 12), &range(9, 16, 9, 22), &range(16, 17, 16, 23)]);
    context["context"] = json!({ "includeDeclaration": false });
    assert_eq!(client.call("textDocument/references", context).as_array().unwrap().len(), 2);

    // A stencil group: `p.L` goes to the drawing's first `L`; its references are its cells and uses.
    let group = client.call("textDocument/definition", at(&doc, 12, 20));
    assert_eq!(group, json!({ "uri": doc, "range": range(5, 3, 5, 4) }));
    let mut context = at(&doc, 12, 20);
    context["context"] = json!({ "includeDeclaration": true });
    let uses: Vec<Value> = client
        .call("textDocument/references", context)
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["range"].clone())
        .collect();
    assert_eq!(uses, [range(5, 3, 5, 4), range(5, 5, 5, 6), range(11, 36, 11, 37), range(12, 20, 12, 21)]);
    // The stencil's name in `placements(chair on L)`.
    let stencil = client.call("textDocument/definition", at(&doc, 11, 29));
    assert_eq!(stencil, json!({ "uri": doc, "range": range(4, 8, 4, 13) }));

    // Completion after `is ` in the broken rule: state words and the program's parameters.
    let items = client.call("textDocument/completion", at(&doc, 18, 21));
    let items = items.as_array().expect("a list of items");
    let item = |label: &str| items.iter().find(|i| i["label"] == label).unwrap_or_else(|| panic!("no {label}"));
    assert_eq!(item("empty")["kind"], 20);
    assert_eq!(item("uncertain")["detail"], "state {conflict, unknown}");
    assert_eq!(item("w_wall")["kind"], 21);
    assert_eq!(item("chair")["kind"], 22);
    assert_eq!(item("moore")["kind"], 3);
    assert_eq!(item("when")["kind"], 14);
    // The variable `n` is visible only inside its count.
    assert!(items.iter().all(|i| i["label"] != "n"));
    let inside = client.call("textDocument/completion", at(&doc, 17, 44));
    assert!(inside.as_array().unwrap().iter().any(|i| i["label"] == "n" && i["kind"] == 6));

    // Document symbols: parameters, the stencil with its groups, the rules.
    let symbols = client.call("textDocument/documentSymbol", json!({ "textDocument": { "uri": doc } }));
    let outline: Vec<(String, u64)> = symbols
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["name"].as_str().unwrap().to_string(), s["kind"].as_u64().unwrap()))
        .collect();
    let expected: Vec<(String, u64)> = [("w_wall", 14), ("free_share", 14), ("chair", 23), ("leg", 12), ("free", 12)]
        .iter()
        .map(|(n, k)| (n.to_string(), *k))
        .collect();
    assert_eq!(outline, expected);
    assert_eq!(symbols[0]["detail"], "weight = 10");
    assert_eq!(symbols[2]["range"], range(4, 0, 7, 1));
    assert_eq!(symbols[2]["selectionRange"], range(4, 8, 4, 13));
    let groups: Vec<&Value> = symbols[2]["children"].as_array().unwrap().iter().map(|g| &g["name"]).collect();
    assert_eq!(groups, ["L", "f"]);
    assert_eq!(symbols[4]["range"], range(16, 0, 19, 1));

    // The fix: an empty list of diagnostics, for the new version.
    let fixed = BROKEN.replace("emty", "empty");
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": doc, "version": 2 }, "contentChanges": [{ "text": fixed }] }),
    );
    let published = client.notification("textDocument/publishDiagnostics");
    assert_eq!(published["version"], 2);
    assert_eq!(published["diagnostics"], json!([]));

    // Checked now: the values in force, a family's windows, a state set's states, a rule's weight.
    let hover = client.call("textDocument/hover", at(&doc, 9, 18));
    assert_eq!(
        hover["contents"]["value"],
        "```gridlore\nparam w_wall: weight = 10 in 1..20\n```\n\nParameter of type `weight`, value `10`; it may take `1` to `20`."
    );
    let family = client.call("textDocument/hover", at(&doc, 11, 18));
    assert_eq!(
        family["contents"]["value"],
        "`placements(S [on G] [, rotations | symmetries])`: family of the placements of stencil S that put one of its \
         cells (of group G) on the cell.\n\nHere `placements(chair on L)`: 2 placements through each cell (2 cells × 1 \
         orientation), fewer at the map's edge."
    );
    assert_eq!(family["range"], range(11, 16, 11, 26));
    let pattern = client.call("textDocument/hover", at(&doc, 17, 22));
    assert_eq!(
        pattern["contents"]["value"],
        "`moore(r)`: pattern of the cells at Chebyshev distance 1 to r (the centre excluded).\n\nHere `moore(1)`: 8 \
         cells (fewer at the map's edge)."
    );
    let states = client.call("textDocument/hover", at(&doc, 10, 6));
    assert_eq!(states["contents"]["value"], "`uncertain`: the states conflict, unknown.");
    let rule = client.call("textDocument/hover", at(&doc, 9, 6));
    let rule = rule["contents"]["value"].as_str().unwrap();
    assert!(
        rule.starts_with("Rule `leg`, weight 10: each falsified instance costs 10; at `uncertain`.\n\n```gridlore\nrule leg weight 10 {\n"),
        "{rule}"
    );
    let stencil = client.call("textDocument/hover", at(&doc, 11, 29));
    assert_eq!(
        stencil["contents"]["value"],
        "```gridlore\nstencil chair {\n  \"LfL\"\n  \"fff\"\n}\n```\n\nStencil of 3×2 cells; groups `L` (2 cells), `f` (4 cells)."
    );
    // Nothing at a blank.
    assert_eq!(client.call("textDocument/hover", at(&doc, 3, 0)), Value::Null);

    // Formatting: the whole document replaced by `gridlore fmt`'s layout, then no edit.
    let messy_path = dir.path().join("messy.rules");
    let messy = "param   k : int=2   # neighbours\nrule  r weight 3 {then count(n in moore(1): cell(n) is empty)>=k}\n";
    let messy_uri = uri(&messy_path);
    open(&mut client, &messy_uri, messy);
    let formatting = json!({ "textDocument": { "uri": messy_uri }, "options": { "tabSize": 2, "insertSpaces": true } });
    let edits = client.call("textDocument/formatting", formatting.clone());
    let expected = fmt_output(messy);
    assert_ne!(expected, messy);
    assert_eq!(edits, json!([{ "range": range(0, 0, 2, 0), "newText": expected }]));
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": messy_uri, "version": 2 }, "contentChanges": [{ "text": expected }] }),
    );
    client.notification("textDocument/publishDiagnostics");
    assert_eq!(client.call("textDocument/formatting", formatting.clone()), json!([]));
    // A text that does not parse: no edits, and the server goes on.
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": messy_uri, "version": 3 }, "contentChanges": [{ "text": "rule r {" }] }),
    );
    let broken = client.notification("textDocument/publishDiagnostics");
    assert_eq!(broken["diagnostics"][0]["code"], "gridlore::parse::syntax");
    assert_eq!(client.call("textDocument/formatting", formatting), Value::Null);

    let shutdown = client.request("shutdown", Value::Null);
    assert_eq!(shutdown["result"], Value::Null);
    assert!(shutdown.get("error").is_none());
    assert_eq!(client.exit().code(), Some(0));
}

/// Columns count UTF-16 code units by default and bytes when the client offers
/// UTF-8: `Θ` is one unit and two bytes, `𝄞` two units and four bytes.
#[test]
fn positions_after_non_ascii_characters() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("main.rules");
    let text = "# Θ∅ walls\ninclude \"Θ𝄞.rules\"\n";
    std::fs::write(&path, text).expect("write");
    let doc = uri(&path);
    // The absolute path, as the server has it from the URI (the message names the resolved include).
    let checked = check_json(dir.path(), path.to_str().unwrap());
    let record = &checked["diagnostics"][0];
    assert_eq!(record["code"], "gridlore::check::include_failed");
    // `check` counts characters: the path is columns 10 to 17, its end column 18.
    assert_eq!(
        (record["line"].clone(), record["column"].clone(), record["end_column"].clone()),
        (json!(2), json!(10), json!(18))
    );

    let mut client = Client::start(dir.path());
    client.initialize(None);
    let published = open(&mut client, &doc, text);
    let d = &published["diagnostics"][0];
    assert_eq!(d["message"], record["message"]);
    assert_eq!(d["code"], record["code"]);
    assert_eq!(d["range"], range(1, 9, 1, 18));

    // The included file appears and is saved: the include resolves, and goes to that file.
    let included = dir.path().join("Θ𝄞.rules");
    std::fs::write(&included, "rule keep weight 2 {\n  then cell(here) is fused(here)\n}\n").expect("write");
    client.notify("textDocument/didSave", json!({ "textDocument": { "uri": uri(&included) } }));
    assert_eq!(client.notification("textDocument/publishDiagnostics")["diagnostics"], json!([]));
    // Column 17 is the `s` before the closing quote only when counted in UTF-16.
    let definition = client.call("textDocument/definition", at(&doc, 1, 17));
    assert_eq!(definition, json!({ "uri": uri(&included), "range": range(0, 0, 0, 0) }));
    let hover = client.call("textDocument/hover", at(&doc, 1, 17));
    assert_eq!(hover["range"], range(1, 9, 1, 18));
    assert_eq!(
        hover["contents"]["value"],
        format!("The file `{}`: 1 rule, 0 parameters, 0 stencils.", included.display())
    );
    client.request("shutdown", Value::Null);
    assert_eq!(client.exit().code(), Some(0));

    // UTF-8 offered: columns in bytes.
    std::fs::remove_file(&included).expect("remove");
    let mut client = Client::start(dir.path());
    let capabilities = client.initialize(Some(&["utf-8", "utf-16"]));
    assert_eq!(capabilities["positionEncoding"], "utf-8");
    let published = open(&mut client, &doc, text);
    assert_eq!(published["diagnostics"][0]["range"], range(1, 9, 1, 21));
    client.request("shutdown", Value::Null);
    assert_eq!(client.exit().code(), Some(0));
}

/// Errors are answered and the server goes on: requests before `initialize`,
/// unknown methods, bad parameters, frames that are not JSON-RPC, documents
/// that are not open; `exit` without `shutdown` ends with code 1.
#[test]
fn bad_requests_are_answered_and_never_end_the_server() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut client = Client::start(dir.path());
    let early = client.request("textDocument/hover", at("file:///x.rules", 0, 0));
    assert_eq!(early["error"]["code"], -32002);
    client.initialize(None);

    let unknown = client.request("gridlore/unknown", json!({}));
    assert_eq!(unknown["error"]["code"], -32601);
    let bad = client.request("textDocument/hover", json!({ "textDocument": 3 }));
    assert_eq!(bad["error"]["code"], -32602);
    let closed = client.request("textDocument/hover", at("file:///nowhere.rules", 0, 0));
    assert_eq!(closed["error"]["code"], -32602);
    assert_eq!(closed["error"]["message"], "`file:///nowhere.rules` is not an open document");

    client.send_raw("{ this is not JSON");
    let parse_error = client.response(&Value::Null);
    assert_eq!(parse_error["error"]["code"], -32700);
    client.send_raw(r#"{"jsonrpc":"2.0","id":99,"params":{}}"#);
    assert_eq!(client.response(&json!(99))["error"]["code"], -32600);
    client.notify("textDocument/didOpen", json!({ "wrong": true }));
    assert_eq!(client.notification("window/logMessage")["type"], 1);

    // A document that does not parse, and positions past its end, still get answers.
    let doc = "file:///tmp/broken.rules";
    let published = open(&mut client, doc, "rule r weight { then ∅ }\n");
    assert_eq!(published["diagnostics"][0]["code"], "gridlore::parse::syntax");
    assert_eq!(client.call("textDocument/hover", at(doc, 40, 99)), Value::Null);
    assert_eq!(client.call("textDocument/definition", at(doc, 0, 22)), Value::Null);
    assert!(!client.call("textDocument/completion", at(doc, 0, 15)).as_array().unwrap().is_empty());
    assert_eq!(client.call("textDocument/documentSymbol", json!({ "textDocument": { "uri": doc } })), json!([]));

    // Still alive: and `exit` without `shutdown` is exit code 1.
    assert_eq!(client.call("textDocument/hover", at(doc, 0, 0)), Value::Null);
    assert_eq!(client.exit().code(), Some(1));
}

/// After `shutdown`, requests are refused until `exit`.
#[test]
fn requests_after_shutdown_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut client = Client::start(dir.path());
    client.initialize(None);
    client.call("shutdown", Value::Null);
    let late = client.request("textDocument/hover", at("file:///x.rules", 0, 0));
    assert_eq!(late["error"]["code"], -32600);
    assert_eq!(client.exit().code(), Some(0));
}
