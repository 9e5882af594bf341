//! The configurations of Tables 3 and 4: wall windows as shares of the width.

use gridlore::bench::real::{intel_configs, office_configs, wall_len_for, Weights};

#[test]
fn wall_windows_are_rounded_shares_of_the_width() {
    // The paper's maps: office 188 cells wide, 12 % = 22.56, 2 % = 3.76; Intel 569 wide, 4 % = 22.76, 1 % = 5.69.
    assert_eq!(wall_len_for(188, 1200), 23);
    assert_eq!(wall_len_for(188, 200), 4);
    assert_eq!(wall_len_for(569, 400), 23);
    assert_eq!(wall_len_for(569, 100), 6);
    // Halves round up, exactly (2.5 % of 100 = 2.5); a window is never shorter than two cells.
    assert_eq!(wall_len_for(100, 250), 3);
    assert_eq!(wall_len_for(10, 100), 2);
}

#[test]
fn office_has_five_wall_lengths_under_both_weight_orders() {
    let c = office_configs(188);
    let names: Vec<&str> = c.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["C1_a", "C2_a", "C3_a", "C4_a", "C5_a", "C1_b", "C2_b", "C3_b", "C4_b", "C5_b"]);
    let lens: Vec<u32> = c.iter().map(|c| c.wall_len).collect();
    assert_eq!(lens, [23, 18, 13, 8, 4, 23, 18, 13, 8, 4]);
    assert!(c[..5].iter().all(|c| c.weights == Weights::WallAboveEmpty));
    assert!(c[5..].iter().all(|c| c.weights == Weights::EmptyAboveWall));
    let set = c[0].overrides();
    assert!(set.contains(&("w_wall".into(), "10".into())) && set.contains(&("w_empty".into(), "5".into())));
    let set = c[9].overrides();
    assert!(set.contains(&("w_wall".into(), "5".into())) && set.contains(&("w_empty".into(), "10".into())));
}

#[test]
fn intel_shortens_the_window_from_four_to_one_percent() {
    let c = intel_configs(569);
    let lens: Vec<u32> = c.iter().map(|c| c.wall_len).collect();
    // 4, 3.25, 2.5, 1.75 and 1 % of 569.
    assert_eq!(lens, [23, 18, 14, 10, 6]);
    assert_eq!(c[0].name, "C1");
    assert!(c.iter().all(|c| c.weights == Weights::EmptyAboveWall));
}
