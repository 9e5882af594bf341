//! The layout rules one by one, on small programs written badly.

use super::{format_source, FmtError};

fn fmt(source: &str) -> String {
    match format_source(source) {
        Ok(text) => text,
        Err(e) => panic!("{e:?}\n{source}"),
    }
}

#[test]
fn tokens_are_spaced_and_clauses_indented() {
    let messy = "rule  wall weight w*size( r )@ 1{for each r in regions( {unknown ,conflict} ,moore,max 40)\n\
                 when count ( n in moore (1) except here : fused( n ) is occupied )>=3/8 then all(n in r:cell(n+(1,- 2)) is not empty)}";
    let expected = "\
rule wall weight w * size(r) @ 1 {
  for each r in regions({unknown, conflict}, moore, max 40)
  when count(n in moore(1) except here: fused(n) is occupied) >= 3/8
  then all(n in r: cell(n + (1, -2)) is not empty)
}
";
    assert_eq!(fmt(messy), expected);
}

#[test]
fn line_breaks_at_top_level_and_or_are_kept_and_others_joined() {
    let source = "rule r weight 1 {\n when fused(here) is empty and\n fused(here) is empty\n  or (cell(here) is empty\n   and true) and false then\n count(n in moore(1):\n true) >= 2 }";
    let expected = "\
rule r weight 1 {
  when fused(here) is empty
   and fused(here) is empty
    or (cell(here) is empty and true) and false
  then count(n in moore(1): true) >= 2
}
";
    assert_eq!(fmt(source), expected);
}

#[test]
fn comments_stay_where_they_were() {
    let source = "# head\n\n\n# second paragraph\nparam k: int = 2 # two\nrule r weight 1 { # a rule\n  # the guard\n  when fused(here) is unknown # only unknown\n    and true\n  then cell(here) # which cell\n  is empty\n  # end of the body\n} # after\n# tail\n";
    let expected = "\
# head

# second paragraph
param k: int = 2   # two

rule r weight 1 {   # a rule
  # the guard
  when fused(here) is unknown   # only unknown
   and true
  then cell(here)   # which cell
      is empty
  # end of the body
}   # after

# tail
";
    assert_eq!(fmt(source), expected);
}

#[test]
fn parameter_blocks_align_their_comments() {
    let source = "param w_default: weight = 1 # keep\nparam wall_ratio: ratio = 70%\n\
                  override param w_unexplored = 100 in 10..1000 # never guess\n\nparam k: int = 2 # alone\n";
    let expected = "\
param w_default: weight = 1                     # keep
param wall_ratio: ratio = 70%
override param w_unexplored = 100 in 10..1000   # never guess

param k: int = 2   # alone
";
    assert_eq!(fmt(source), expected);
}

#[test]
fn stencil_rows_are_copied_as_written() {
    let source = "stencil   road{\"E  E\"\n      \". #.\"   # not a comment\n\"f\tf\" }";
    let expected = "stencil road {\n  \"E  E\"\n  \". #.\"   # not a comment\n  \"f\tf\"\n}\n";
    assert_eq!(fmt(source), expected);
}

#[test]
fn rules_and_stencils_are_parted_by_blank_lines() {
    let source = "include office\nparam a: int = 1\n\n\n\nparam b: int = 2\n# about s\nstencil s { \"L\" }\nrule r hard { then true }\nrevise occupied weight 3";
    let expected = "\
include office
param a: int = 1

param b: int = 2

# about s
stencil s {
  \"L\"
}

rule r hard {
  then true
}

revise occupied weight 3
";
    assert_eq!(fmt(source), expected);
}

#[test]
fn formatting_is_a_fixpoint_on_awkward_comments() {
    let source = "rule # after rule\n r weight\n # own line in the header\n 1 { then true or # after or\n false }";
    let once = fmt(source);
    assert_eq!(fmt(&once), once);
    assert!(once.contains("# after rule") && once.contains("# own line in the header") && once.contains("# after or"));
}

#[test]
fn empty_and_comment_only_texts() {
    assert_eq!(fmt(""), "");
    assert_eq!(fmt("\n \n\t\n"), "");
    assert_eq!(fmt("\r\n# only a comment   \r\n\r\n"), "# only a comment\n");
}

#[test]
fn a_text_that_does_not_parse_gives_the_syntax_errors_of_check() {
    let source = "rule r weight 1 { then }\nparam k int = 1\n";
    match format_source(source) {
        Err(FmtError::Syntax(errors)) => assert_eq!(errors, crate::parse::syntax_errors(source, 0)),
        other => panic!("{other:?}"),
    }
    assert!(matches!(format_source("param k: int = 99999999999999999999999"), Err(FmtError::Syntax(_))));
}
