//! A stop request from outside (SIGINT or SIGTERM through the command line's handler): the
//! solvers end the run cleanly before their next step, so that the summary, the pictures and the
//! last ParaView frame of the last converged state are written like for any other stop.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Ask the running solver to stop before its next step.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Withdraw a stop request (a library caller that goes on with another run after a stop, such
/// as a run continued from the checkpoint the stopped run wrote).
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether a stop has been requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// The stop reason a run records when it was interrupted.
pub const STOP_REASON: &str =
    "interrupted (SIGINT/SIGTERM): the results up to the last converged step are kept";
