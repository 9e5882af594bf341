//! `gridlore serve [--port P] [--host ADDR] [MAP]`: the playground, a local web page
//! (`gridlore::serve`). The first line on standard output is the page's URL.

use super::memory::MemoryArgs;
use super::outputs::{errln, outln};
use super::solve::{capped_threads, timeout_of};
use gridlore::serve::{self, Options};
use std::net::{IpAddr, Ipv4Addr};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A map to start with (any map format), offered before the shipped examples.
    map: Option<PathBuf>,
    /// The port to listen on; 0 picks a free one (the URL printed says which).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// The address to listen on. The default, the loopback address, lets only this machine in;
    /// anything else lets the network run solves and read maps.
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST), value_name = "ADDR")]
    host: IpAddr,
    /// Maps with more cells than this are refused (uploads and MAP).
    #[arg(long, default_value_t = serve::DEFAULT_MAX_CELLS, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    max_cells: u64,
    /// Each solve stops after this many seconds and keeps the best map found (marked not proven optimal).
    #[arg(long, value_name = "S", default_value_t = serve::DEFAULT_TIMEOUT.as_secs_f64())]
    timeout: f64,
    /// Worker threads of a solve (0: one per core).
    #[arg(long, default_value_t = 0, value_name = "N")]
    threads: usize,
    /// Also answer requests that name this host (e.g. the machine's name, with `--host 0.0.0.0`); by default only
    /// `localhost` and IP addresses are answered, so that no web page can reach the playground under its own name
    /// (DNS rebinding). Repeatable.
    #[arg(long = "allow-host", value_name = "NAME")]
    allow_host: Vec<String>,
    #[command(flatten)]
    memory: MemoryArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    let map = match &args.map {
        Some(path) => Some((path.display().to_string(), super::mapfile::read_any(path)?)),
        None => None,
    };
    if !args.host.is_loopback() {
        errln!(
            "warning: listening on {}, not the loopback address: other machines can reach the playground",
            args.host
        );
    }
    let options = Options {
        host: args.host,
        port: args.port,
        max_cells: args.max_cells,
        timeout: timeout_of("--timeout", Some(args.timeout))?,
        memory_limit: Some(args.memory.limit()),
        threads: capped_threads(args.threads),
        read: super::mapfile::read_options(),
        map,
        allowed_hosts: args.allow_host,
    };
    // A standard output that cannot take the URL (closed) leaves the server running all the same.
    serve::run(options, |addr| {
        let _ = outln!("gridlore playground on {}", serve::url(addr));
    })?;
    Ok(())
}
