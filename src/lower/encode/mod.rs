//! Cardinality encodings, one file each: what `AtLeast` nodes lower to.

pub mod card;
pub mod seqcounter;
