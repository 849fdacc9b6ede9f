//! Signals. SIGINT, SIGTERM and SIGHUP end a run without a trace: a thread waits for them,
//! removes what the run's output transactions had staged (`spacewise_export::outputs::
//! interrupt`, which waits for a commit in progress to finish) and ends the process by the same
//! signal, as its default action would. SIGXFSZ (a file size limit, `ulimit -f`) is caught so
//! that the write that crosses the limit fails with an error instead of killing the process.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Installs the handlers; a failure leaves the defaults in place.
pub fn install() {
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let _held = spacewise_export::outputs::interrupt();
                let _ = signal_hook::low_level::emulate_default_handler(sig);
                std::process::exit(128 + sig);
            }
        });
    }
    let _ = signal_hook::flag::register(SIGXFSZ, Arc::new(AtomicBool::new(false)));
}
