//! The fit recovers values that reproduce a known target derivation: maps
//! derived with hidden weights serve as ground truth, and the fit starts from
//! other weights whose derivation differs.

use gridlore::check::{load_roots, Root};
use gridlore::derive::{derive, DeriveOptions};
use gridlore::eval::metrics::count;
use gridlore::fit::{fit, Example, FitOptions, Objective, Stop};
use gridlore::generate::synth::{office, Uncertainty};
use gridlore::ir::{Program, Value};
use gridlore::map::{CategoricalMap, State};

fn builtin() -> Vec<Root> {
    vec![Root::text("office-fit.rules", gridlore::OFFICE_FIT_RULES)]
}

fn program(overrides: &[(&str, &str)]) -> Program {
    let o: Vec<(String, String)> = overrides.iter().map(|(n, v)| (n.to_string(), v.to_string())).collect();
    load_roots(&builtin(), &o).unwrap_or_else(|e| panic!("{e}")).program
}

fn derived(p: &Program, map: &CategoricalMap) -> CategoricalMap {
    derive(p, map, &DeriveOptions::default()).unwrap_or_else(|e| panic!("{e}")).derived
}

/// The target's decisions as ground truth: where it derived e or o from an uncertain cell.
fn truth_of(input: &CategoricalMap, target: &CategoricalMap) -> CategoricalMap {
    let mut truth = target.clone();
    for c in input.positions() {
        if input.get(c).is_uncertain() && !target.get(c).is_fixed() {
            *truth.get_mut(c) = State::Unknown;
        }
    }
    truth
}

#[test]
fn a_fit_recovers_weights_that_reproduce_a_target_derivation() {
    let hidden = program(&[("w_empty", "20"), ("w_wall", "3")]);
    let start = program(&[]);
    let mut train = Vec::new();
    let mut differs = 0;
    for seed in [3, 4] {
        let input = office(48, 36, seed, Uncertainty::INTEL_LIKE).fused;
        let target = derived(&hidden, &input);
        let truth = truth_of(&input, &target);
        let before = count(&input, &derived(&start, &input), &truth).unwrap_or_else(|e| panic!("{e}"));
        differs += before.uncertain - before.correct;
        train.push(Example { name: format!("seed {seed}"), input, evidence: None, truth });
    }
    assert!(differs > 0, "the defaults already give the target derivation: the test would prove nothing");

    let options = FitOptions {
        objective: Objective::Cord,
        only: vec!["w_empty".into(), "w_wall".into()],
        ..FitOptions::default()
    };
    let result = fit(&builtin(), &[], &train, &[], &options, &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(result.stop, Stop::Converged);
    let (before, after) = result.train_pooled();
    assert!(before.correct < before.uncertain);
    assert_eq!(after.correct, after.uncertain, "the fitted values miss the target on some cells: {result:?}");

    // The reported counts are those of the fitted program, derived afresh.
    let fitted: Vec<(&str, String)> = result.knobs.iter().map(|k| (k.name.as_str(), k.fitted.to_string())).collect();
    let fitted: Vec<(&str, &str)> = fitted.iter().map(|(n, v)| (*n, v.as_str())).collect();
    let p = program(&fitted);
    for e in &train {
        let c = count(&e.input, &derived(&p, &e.input), &e.truth).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.correct, c.uncertain, "{}", e.name);
    }
    // Only the named parameters moved, each within its range.
    for k in &result.knobs {
        assert_eq!(k.low.at_most(k.fitted), Some(true));
        assert_eq!(k.fitted.at_most(k.high), Some(true));
        assert!(k.tried.contains(&k.start) && k.tried.contains(&k.fitted));
    }
    assert_eq!(result.knobs.len(), 2);
    assert_ne!(result.knobs.iter().map(|k| k.fitted).collect::<Vec<_>>(), vec![Value::Weight(5), Value::Weight(10)]);
}

#[test]
fn the_cord_guard_keeps_acc_from_deciding_nothing() {
    // The shipped example: ACC alone is raised most by deciding fewer cells.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let read = |f: &str| gridlore::format::read_categorical(&dir.join(f)).unwrap_or_else(|e| panic!("{e}"));
    let train = vec![Example {
        name: "office".into(),
        input: read("office.map"),
        evidence: None,
        truth: read("office_truth.map"),
    }];
    let options = FitOptions { only: vec!["w_default".into()], ..FitOptions::default() };
    // w_default has no range in the office rules: naming it is an error.
    let err = fit(&builtin(), &[], &train, &[], &options, &|_| {}).err().map(|e| e.to_string());
    assert!(err.is_some_and(|e| e.contains("declares no range")));

    let cord = |c: &gridlore::eval::metrics::Counts| c.correct as f64 / c.uncertain as f64;
    let acc = |c: &gridlore::eval::metrics::Counts| c.correct as f64 / (c.correct + c.wrong) as f64;
    let run = |loss: f64| {
        let options = FitOptions { max_rounds: Some(8), max_cord_loss: loss, ..FitOptions::default() };
        let result = fit(&builtin(), &[], &train, &[], &options, &|_| {}).unwrap_or_else(|e| panic!("{e}"));
        assert!(result.rounds <= 8);
        result.train_pooled()
    };
    let (before, unguarded) = run(100.0);
    assert!(acc(&unguarded) > acc(&before));
    assert!(cord(&unguarded) < cord(&before) - 0.01, "without the guard CorD would fall: the test proves nothing");
    let (before, guarded) = run(1.0);
    assert!(acc(&guarded) > acc(&before), "{} <= {}", acc(&guarded), acc(&before));
    assert!(cord(&guarded) >= cord(&before) - 0.01 - 1e-12, "{} < {}", cord(&guarded), cord(&before));
}
