//! The one shape of every exported C entry point of either standard: an `extern "C"` function
//! with the standard's name and signature that hands its arguments to the layer's body, so that
//! each entry point of `export_fmi2!` and `export_fmi3!` is one line.

/// `forward!(fmi2DoStep => body::<M>, (c: Fmi2Component, ...) -> Fmi2Status)`: the entry point
/// `fmi2DoStep` with these arguments, calling `body` with them. `safe` before the name for the
/// functions without pointer arguments (GetVersion, GetTypesPlatform).
#[doc(hidden)]
#[macro_export]
macro_rules! forward {
    (safe $name:ident => $body:expr, () -> $ret:ty) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name() -> $ret {
            $body()
        }
    };
    ($name:ident => $body:expr, ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?) => {
        /// # Safety
        /// As the FMI standard specifies.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
            // SAFETY: the importer's arguments, passed on as the standard specifies them.
            unsafe { $body($($arg),*) }
        }
    };
}
