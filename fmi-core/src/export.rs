//! The one shape of every exported C entry point of either standard: an `extern "C"` function
//! with the standard's name and signature that hands its arguments to the layer's body, so that
//! each entry point of `export_fmi2!` and `export_fmi3!` is one line.

/// `forward!(fmi2DoStep => body::<M>, (c: Fmi2Component, ...) -> Fmi2Status)`: the entry point
/// `fmi2DoStep` with these arguments, calling `body` with them; `body[allowed]` for a body of the
/// core, which takes the name and the allowed states after the instance. `safe` before the name
/// for the functions without pointer arguments (GetVersion, GetTypesPlatform).
#[doc(hidden)]
#[macro_export]
macro_rules! forward {
    (safe $name:ident => $body:expr, () -> $ret:ty) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name() -> $ret {
            $body()
        }
    };
    // `forward!(fmi2Terminate => terminate::<Fmi2, M>[mask::TERMINATE], (c: C) -> S)`: a body of
    // the core, given the entry point's name for its messages and the states it is allowed in.
    ($name:ident => $body:path [$allowed:expr], ($c:ident: $c_ty:ty $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ty) => {
        /// # Safety
        /// As the FMI standard specifies.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name($c: $c_ty $(, $arg: $ty)*) -> $ret {
            // SAFETY: the importer's arguments, passed on as the standard specifies them.
            unsafe { $body($c, stringify!($name), $allowed $(, $arg)*) }.into()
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
