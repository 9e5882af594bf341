//! The benchmark harness: Tables 2-4 and the real logs.

mod bk;
mod configs;
mod harness;
mod peers;
mod real;
mod table2;
