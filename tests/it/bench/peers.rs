//! `gridlore bench solve --external NAME=CMD`, end to end, with stand-in
//! peers (shell scripts that print a given `o COST`): PySAT and the real
//! peers are a benchmark (`bench/peers.sh`), never a test.

use crate::support::cli::gridlore;
use std::path::Path;

/// Our optimum on the 50 × 50 map with `wall_len` 6, and that less the offset: what an agreeing peer prints.
fn ours() -> (u64, u64) {
    let o = gridlore(&["bench", "solve-run", "--width", "50", "--height", "50", "--wall-len", "6", "--seed", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let (w, off) = (m["falsified_weight"].as_u64().expect("weight"), m["offset"].as_u64().expect("offset"));
    assert!(m["optimal"].as_bool().expect("optimal") && w > off, "{m}");
    (w, w - off)
}

/// A stand-in peer: checks that it was given a WCNF, then prints `o COST` and the status line.
fn script(dir: &Path, name: &str, cost: u64) -> String {
    let path = dir.join(name);
    let body =
        format!("grep -q '^p wcnf' \"$1\" || exit 3\necho 'c a stand-in'\necho 'o {cost}'\necho 's OPTIMUM FOUND'\n");
    std::fs::write(&path, body).expect("write script");
    format!("sh {}", path.display())
}

fn bench(peers: &[String], extra: &[&str]) -> std::process::Output {
    let mut args = vec!["bench", "solve", "--sizes", "50", "--wall-len", "6", "--runs", "2", "--no-mono"];
    args.extend(extra);
    for p in peers {
        args.extend(["--external", p.as_str()]);
    }
    gridlore(&args)
}

/// gridlore's rows of the table, as cells.
fn gridlore_rows(stdout: &str) -> Vec<Vec<String>> {
    stdout
        .lines()
        .filter(|l| l.starts_with("| 50×50 ") && l.contains("| gridlore |"))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect())
        .collect()
}

/// The peer rows of the table, by name.
fn peer_rows(stdout: &str) -> Vec<(String, Vec<String>)> {
    stdout
        .lines()
        .filter(|l| l.starts_with("| 50×50 ") && !l.contains("| gridlore |"))
        .map(|l| {
            let cells: Vec<String> = l.trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect();
            (cells[3].clone(), cells)
        })
        .collect()
}

#[test]
fn peers_that_find_our_optimum_get_a_row_each_and_the_bench_succeeds() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (ours, cost) = ours();
    let agree = script(dir.path(), "agree.sh", cost);
    let o = bench(&[format!("first={agree}"), agree.clone()], &[]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    let rows = peer_rows(&stdout);
    // In the order given; a plain CMD is named after its first word.
    let names: Vec<&str> = rows.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["first", "sh"], "{stdout}");
    for (_, cells) in &rows {
        assert_eq!(cells.len(), 20, "{cells:?}");
        assert_eq!(cells[6], "2", "two runs: {cells:?}");
        assert_eq!(cells[16], format!("{ours} = ours"), "{cells:?}");
        assert_eq!(cells[17], "yes");
        assert!(cells[18].ends_with('×') && cells[19].ends_with('×'), "{cells:?}");
    }
    assert!(stdout.lines().next().is_some_and(|h| h.contains("| solver |")), "{stdout}");
}

#[test]
fn a_peer_with_another_optimum_is_flagged_and_fails_the_bench_after_the_whole_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (ours, cost) = ours();
    let agree = script(dir.path(), "agree.sh", cost);
    let wrong = script(dir.path(), "wrong.sh", cost + 1);
    std::fs::write(dir.path().join("slow.sh"), "sleep 5\n").expect("write");
    let slow = format!("slow=sh {}", dir.path().join("slow.sh").display());
    let o = bench(
        &[format!("wrong={wrong}"), slow, format!("agree={agree}"), "broken=false".to_owned()],
        &["--external-timeout", "0.5"],
    );
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(!o.status.success(), "{stdout}");
    let rows = peer_rows(&stdout);
    let optimum = |name: &str| rows.iter().find(|(n, _)| n == name).map(|(_, c)| c[16].clone()).expect(name);
    assert_eq!(optimum("wrong"), format!("**differs: {}** (ours {ours})", ours + 1));
    assert_eq!(optimum("slow"), "timeout after 0.5 s");
    assert_eq!(optimum("agree"), format!("{ours} = ours"), "the rows after a disagreement are still measured");
    assert_eq!(optimum("broken"), "failed: exit 1");
    assert!(stderr.contains("wrong on 50×50, wall_len 6: optimum"), "{stderr}");
    assert!(stderr.contains("external optima differ from gridlore's (1 of them)"), "{stderr}");
    assert!(stderr.contains("warning: broken on 50×50"), "{stderr}");
    assert!(stdout.contains("\npeers: each run of `CMD FILE.wcnf`"), "the table is complete: {stdout}");
}

#[test]
fn two_peers_of_one_name_are_refused_before_anything_runs() {
    let o = bench(&["a=true".to_owned(), "a=false".to_owned()], &[]);
    assert!(!o.status.success());
    assert!(o.stdout.is_empty(), "no table");
    assert!(String::from_utf8_lossy(&o.stderr).contains("a peer is already named `a`"));
}

#[test]
fn each_thread_count_gets_a_row_with_the_same_optimum_and_ratios_over_the_first() {
    let o = bench(&[], &["--threads", "1,2"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    let rows = gridlore_rows(&stdout);
    assert_eq!(rows.len(), 2, "{stdout}");
    assert_eq!((rows[0][5].as_str(), rows[1][5].as_str()), ("1", "2"), "{stdout}");
    // Threads never change the optimum (SEMANTICS §3.8), nor the problem.
    assert_eq!(rows[0][13..18], rows[1][13..18], "{stdout}");
    assert_eq!((rows[0][18].as_str(), rows[0][19].as_str()), ("1.0×", "1.0×"), "{stdout}");
    assert!(rows[1][18].ends_with('×') && rows[1][19].ends_with('×'), "{stdout}");
    let bad = bench(&[], &["--threads", "x"]);
    assert!(!bad.status.success());
}

#[test]
fn each_tile_side_gets_a_row_with_the_whole_maps_problem_and_optimum() {
    let o = bench(&[], &["--threads", "2", "--tiles", "0,16"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    let rows = gridlore_rows(&stdout);
    assert_eq!(rows.len(), 2, "{stdout}");
    assert_eq!((rows[0][4].as_str(), rows[1][4].as_str()), ("on", "tiles 16"), "{stdout}");
    // Components, variables, clauses, optimum and proof: tiles derive the whole map's problem.
    assert_eq!(rows[0][13..18], rows[1][13..18], "{stdout}");
    let peers = bench(&["p=true".to_owned()], &["--tiles", "16"]);
    assert!(!peers.status.success() && String::from_utf8_lossy(&peers.stderr).contains("add 0 to --tiles"));
}
