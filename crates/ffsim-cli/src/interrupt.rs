//! Ctrl-C ends a run cleanly: the first SIGINT raises the flag the run
//! watches (it stops at the next integrator step with its rows flushed and
//! `"status": "interrupted"` in `summary.json`); a second one kills the
//! process as usual. POSIX `signal(2)` through the C library std already
//! links; the handler only stores an atomic (async-signal-safe) and re-arms
//! the default action. Elsewhere than on Unix, Ctrl-C keeps its default.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

#[cfg(unix)]
mod posix {
    use std::os::raw::c_int;

    pub const SIGINT: c_int = 2;
    pub const SIG_DFL: usize = 0;

    extern "C" {
        pub fn signal(signum: c_int, handler: usize) -> usize;
    }
}

#[cfg(unix)]
extern "C" fn on_interrupt(_signum: std::os::raw::c_int) {
    if let Some(flag) = FLAG.get() {
        flag.store(true, Ordering::Relaxed);
    }
    // SAFETY: signal(2) is async-signal-safe; SIG_DFL is a valid disposition.
    unsafe {
        posix::signal(posix::SIGINT, posix::SIG_DFL);
    }
}

/// The flag, with the handler installed (once).
pub fn install() -> Arc<AtomicBool> {
    let flag = FLAG.get_or_init(|| Arc::new(AtomicBool::new(false))).clone();
    #[cfg(unix)]
    // SAFETY: the handler has the C signature signal(2) expects and touches
    // only an atomic that lives for the whole program.
    unsafe {
        posix::signal(posix::SIGINT, on_interrupt as extern "C" fn(std::os::raw::c_int) as usize);
    }
    flag
}
