//! Diagnostics shared by every stage: source spans and "did you mean" suggestions.

mod span;
pub mod suggest;

pub use span::{Span, Spanned};
