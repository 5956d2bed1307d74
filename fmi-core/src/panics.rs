//! Panics inside an FMI call, of either standard's layer: caught, and reported through the FMI
//! logger only. Rust's default hook would print to the host's stderr and, with RUST_BACKTRACE
//! set, capture a backtrace (tens of MB); inside an FMI call this hook only notes where the
//! panic happened.

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, PanicHookInfo, catch_unwind};
use std::sync::{Once, OnceLock};

thread_local! {
    /// How many FMI calls are running on this thread (nesting is not expected, but counted).
    static INSIDE: Cell<u32> = const { Cell::new(0) };
    /// file:line of the last panic inside an FMI call on this thread.
    static LOCATION: RefCell<Option<String>> = const { RefCell::new(None) };
}

static INSTALL: Once = Once::new();

/// A panic hook, as `std::panic::take_hook` returns it.
type Hook = Box<dyn Fn(&PanicHookInfo<'_>) + Sync + Send>;

/// The hook that was there before `install`, for panics outside FMI calls.
static PREVIOUS: OnceLock<Hook> = OnceLock::new();

/// Installs the hook once per process. Panics outside FMI calls (the host's own, when the
/// FMU is linked into a Rust program) still go to the hook that was there before.
///
/// The hook is a plain function and the previous hook sits in a static, not in a closure: the
/// box `set_hook` takes then holds a zero-sized value and allocates nothing. A closure that
/// captured the previous hook was a 16-byte allocation owned by this library's copy of std,
/// lost at every dlclose: a master that loads the FMU once per run leaked it each time.
pub fn install() {
    INSTALL.call_once(|| {
        // The default hook is zero-sized too: taking it allocates nothing either.
        let _ = PREVIOUS.set(std::panic::take_hook());
        std::panic::set_hook(Box::new(hook));
    });
}

fn hook(info: &PanicHookInfo<'_>) {
    if INSIDE.with(Cell::get) > 0 {
        let location = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()));
        LOCATION.with(|slot| *slot.borrow_mut() = location);
    } else if let Some(previous) = PREVIOUS.get() {
        previous(info);
    }
}

/// Runs `f`, catching a panic: `Err` carries the panic's text and location.
pub fn guarded<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    // One thread-local access per call (each costs a call to __tls_get_addr in a cdylib).
    let result = INSIDE.with(|depth| {
        depth.set(depth.get() + 1);
        let result = catch_unwind(AssertUnwindSafe(f));
        depth.set(depth.get().saturating_sub(1));
        result
    });
    result.map_err(|payload| {
        let location = LOCATION.with(|slot| slot.borrow_mut().take());
        match location {
            Some(at) => format!("{} (at {at})", panic_text(payload.as_ref())),
            None => panic_text(payload.as_ref()),
        }
    })
}

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}
