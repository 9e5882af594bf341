//! `gridlore lsp`: the real command driven over its standard input and output
//! with JSON-RPC messages, as an editor drives it.

mod client;
mod session;
