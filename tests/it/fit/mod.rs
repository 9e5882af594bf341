//! `gridlore fit`: learning parameter values from maps with ground truth.

mod cli;
mod recovery;
