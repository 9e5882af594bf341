//! SIGINT, SIGTERM and SIGHUP (a closed terminal): delete the temporary
//! files of half-written outputs and the scratch folders of benchmarks, then
//! exit with 128 + the signal's number (130, 143, 129), as shells expect.
//! Without this, the kernel would end the process and leave them behind.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

/// Starts a thread that waits for the signals. Failing to install the
/// handlers only loses the clean-up, so it is not an error.
pub fn install() {
    let Ok(mut signals) = Signals::new([SIGINT, SIGTERM, SIGHUP]) else { return };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            // Kept locked until the exit, so no write renames a file after this.
            let _guard = gridlore::format::output::remove_pending();
            std::process::exit(128 + signal);
        }
    });
}
