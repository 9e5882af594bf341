//! The quality criteria of SEMANTICS §5 on small hand-computed maps.

use gridlore::eval::metrics::{count, evaluate, Metrics};
use gridlore::format::parse_text_map as parse;
use gridlore::map::CategoricalMap;

fn map(text: &str) -> CategoricalMap {
    parse(text).expect("test map")
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < 1e-12)
}

/// Five evaluated cells, one of each outcome (TP, FN, FP, not derived, TN).
#[test]
fn hand_computed_three_by_three() {
    let truth = map("##.\n#..\n...\n");
    let input = map("#?.\n!?.\n.!?\n");
    let derived = map("##.\n.#.\n.?.\n");
    // Evaluated: (row 0, col 1) GT o D o: correct, TP.
    //            (1, 0) GT o D e: wrong, FN.   (1, 1) GT e D o: wrong, FP.
    //            (2, 1) GT e D Θ: not derived. (2, 2) GT e D e: correct, TN.
    let c = count(&input, &derived, &truth).expect("same shape");
    assert_eq!((c.uncertain, c.correct, c.wrong, c.tp, c.fp, c.tn, c.fn_), (5, 2, 2, 1, 1, 1, 1));
    let m = c.metrics();
    assert!(close(m.cor_d, 0.4) && close(m.wro_d, 0.4) && close(m.not_d, 0.2));
    assert!(close(m.acc, 0.5));
    for v in [m.tp, m.fp, m.tn, m.fn_] {
        assert!(close(v, 0.2));
    }
    assert!(close(m.tpr, 0.5) && close(m.tnr, 0.5));
}

/// Cells whose ground truth is not e/o, and fixed input cells, are not evaluated,
/// even when the derived map changes them.
#[test]
fn only_uncertain_input_with_known_truth_counts() {
    let truth = map("?#.#\n");
    let input = map("!?..\n");
    let derived = map("##..\n");
    // Cell 0: GT Θ → skipped. Cell 1: evaluated, correct. Cells 2, 3: fixed in Y.
    let m = evaluate(&input, &derived, &truth).expect("same shape");
    assert_eq!(m.uncertain, 1);
    assert!(close(m.cor_d, 1.0) && close(m.acc, 1.0) && close(m.tpr, 1.0));
    assert_eq!(m.tnr, None, "no empty ground-truth cell is evaluated");
}

#[test]
fn no_uncertain_cells_leaves_everything_undefined() {
    let truth = map("#.\n.#\n");
    let m = evaluate(&truth, &truth, &truth).expect("same shape");
    assert_eq!(m.uncertain, 0);
    assert!(m.named().iter().all(|(_, v)| v.is_none()), "{m:?}");
}

#[test]
fn nothing_derived_gives_zero_fractions_and_undefined_ratios() {
    let truth = map("#.\n.#\n");
    let input = map("?!\n!?\n");
    let derived = map("?!\n?!\n");
    let m = evaluate(&input, &derived, &truth).expect("same shape");
    assert_eq!(m.uncertain, 4);
    assert!(close(m.cor_d, 0.0) && close(m.wro_d, 0.0) && close(m.not_d, 1.0));
    assert_eq!((m.acc, m.tpr, m.tnr), (None, None, None));
    assert!(close(m.tp, 0.0) && close(m.fn_, 0.0));
}

#[test]
fn all_derived_correctly() {
    let truth = map("#..\n##.\n");
    let input = map("?!?\n!??\n");
    let m = evaluate(&input, &truth, &truth).expect("same shape");
    assert!(close(m.cor_d, 1.0) && close(m.not_d, 0.0) && close(m.acc, 1.0));
    assert!(close(m.tp, 0.5) && close(m.tn, 0.5));
    assert!(close(m.tpr, 1.0) && close(m.tnr, 1.0));
}

#[test]
fn all_derived_wrongly() {
    let truth = map("#..\n##.\n");
    let input = map("?!?\n!??\n");
    let derived = map(".##\n..#\n");
    let m: Metrics = evaluate(&input, &derived, &truth).expect("same shape");
    assert!(close(m.cor_d, 0.0) && close(m.wro_d, 1.0) && close(m.not_d, 0.0));
    assert!(close(m.acc, 0.0) && close(m.tpr, 0.0) && close(m.tnr, 0.0));
    assert!(close(m.fp, 0.5) && close(m.fn_, 0.5));
}

/// A derived ∅ or Θ on a known cell is "not derived", never wrong.
#[test]
fn derived_conflict_is_not_derived() {
    let truth = map("#.\n");
    let input = map("!!\n");
    let derived = map("!?\n");
    let m = evaluate(&input, &derived, &truth).expect("same shape");
    assert!(close(m.wro_d, 0.0) && close(m.not_d, 1.0));
}

#[test]
fn shape_mismatch_is_an_error_naming_the_shapes() {
    let a = map("#.\n");
    let b = map("#.\n..\n");
    let err = evaluate(&a, &b, &a).expect_err("shapes differ");
    let text = err.to_string();
    assert!(text.contains("2×1") && text.contains("2×2"), "{text}");
}

#[test]
fn json_has_the_paper_keys_and_null_for_undefined() {
    let truth = map("#.\n");
    let m = evaluate(&truth, &truth, &truth).expect("same shape");
    let v = serde_json::to_value(m).expect("json");
    let mut keys: Vec<&str> = v.as_object().expect("object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = ["acc", "cord", "fn", "fp", "notd", "tn", "tnr", "tp", "tpr", "uncertain", "wrod"];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert!(v["acc"].is_null());
}
